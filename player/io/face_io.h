// Loading a face from a file: glTF/GLB (native), Wavefront OBJ, OFF, VRML 2.0,
// with an optional sidecar FDP (our JSON, or Xface .fdp XML).
//
// The loaded face is in the MPEG-4 neutral frame (+X the face's left, +Y up,
// +Z towards the viewer; DESIGN.md). Files in another frame say so with
// `up`/`front` (options, or the sidecar JSON); the loader rotates them. A face
// whose feature points contradict the frame (left eye on -X, ...) is rejected
// by check_face() (fba/face/face_check.h), which load_face() runs last.
#pragma once

#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

struct FaceLoadOptions {
  // Sidecar FDP: "*.json" (fba FDP JSON, player/io/fdp_json.h) or "*.fdp" (Xface
  // XML, player/io/xface_fdp.h). Empty: none. Bindings in the sidecar replace
  // bindings of the same FP from the file itself.
  std::string fdp_path;
  // Source axes that become MPEG-4 +Y (up) and +Z (front), e.g. "+y", "-x".
  // Empty: the sidecar's values, else "+y"/"+z" (glTF's convention, no change).
  std::string up;
  std::string front;
  // Uniform scale applied after the rotation (model units per source unit).
  double scale = 1.0;
  // Flip every texture image vertically after loading (also set by the
  // sidecar's "flip_textures"): for TGAs stored top-down but flagged bottom-up.
  bool flip_textures = false;
  // Run check_face() (plausibility) after loading. Off only for tools that
  // want to inspect or repair a broken face (e.g. `fbaplayer face --no-check`).
  bool check = true;
  // Require the FPs compute_fapu() needs (implies a FAPU can be computed).
  bool require_fapu = true;
};

// Loads `path` (dispatch on the lower-cased extension: .gltf .glb .obj .off
// .wrl .vrml). Fills `face` only on success.
// The loaded face is not the file's geometry as is: the loader edits it, in
// this order, and says so in `warnings`: the sidecar's cut_openings remove skin
// triangles; textures are flipped (flip_textures); the face is rotated and
// scaled (orient_face); inside-out skin and eyeball meshes are rewound
// (fix_inside_out); a closed mouth is opened (open_closed_mouth,
// fba/face/mouth_cut.h: triangles bridging the lips are removed, or the skin is
// cut along the mouth line, which adds vertices, moves lower-lip FPs onto them
// and pulls mouth-line vertices onto the FP mouth line); missing normals are
// computed. Non-fatal findings (ignored
// duplicate FP bindings, skipped VRML nodes, textures not found) go to
// `warnings` when given. Errors: kIoError (missing/unreadable file, naming
// it), kSyntax (malformed file, "file:line: what" or "file: what"),
// kUnsupported (unknown extension), kInvalidMesh / kMissingFeaturePoint /
// kOutOfRange (from the sidecar and check_face, naming the point or mesh).
Status load_face(const std::string& path, const FaceLoadOptions& options, Face* face,
                 std::vector<std::string>* warnings = nullptr);

// Rotates (signed axis permutation) and scales a face so that source axis `up`
// becomes +Y and `front` becomes +Z; positions, normals and explicit FP
// positions. Errors: kInvalidArgument for a malformed axis ("up axis 'q'"),
// for up/front on the same axis.
Status orient_face(const std::string& up, const std::string& front, double scale, Face* face);

// Flips the triangles of skin and eyeball meshes whose winding is inside out
// (negative signed volume about their centroid: the OFF head is wound that
// way), so their front faces point outwards; clears their normals. Adds a
// warning per flipped mesh.
Status fix_inside_out(Face* face, std::vector<std::string>* warnings);

// Sets FeaturePoint::position of every vertex-bound FP from its vertex.
// Errors: kOutOfRange naming the FP when its mesh or vertex index is out of range.
Status resolve_fp_positions(Face* face);

}  // namespace fba::player
