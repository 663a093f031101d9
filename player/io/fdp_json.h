// The FDP sidecar: feature points and mesh roles for a mesh file that carries
// none (OBJ, OFF, VRML, or a glTF without fba extras), as a small JSON file.
//
//   {
//     "format": "fba-fdp", "version": 1,          // required
//     "up": "+y", "front": "+z",                   // optional: source axes that become MPEG-4 +Y / +Z
//     "scale": 1.0,                                // optional: model units per source unit (> 0)
//     "flip_textures": false,                      // optional: flip texture images vertically (TGAs
//                                                  //   stored top-down but flagged bottom-up, e.g. Xface's)
//     "cut_openings": [[78, 95, 88], [33, 7, 163]],  // optional: contours (vertex lists of the skin)
//                                                  //   closed by triangles; those triangles are removed
//     "meshes": {                                  // optional: role (and attachment) per mesh
//       "song_head": "skin",
//       "song_eyeblow_upper": {"role": "other", "follows": "skin"}
//     },
//     "feature_points": {                          // FP id -> binding
//       "9.3": 4,                                  // vertex 4 of the first skin mesh
//       "3.5": {"mesh": "song_eyeball_left", "vertex": 0},
//       "7.1": {"position": [0.0, -2.0, -6.5]}     // explicit point, source frame, source units
//     }
//   }
//
// A mesh is named by its name in the file, by a role ("skin", "eye_l", ...:
// the first mesh with that role) or by its 0-based index as a string ("0").
// Unknown keys are errors (typos never pass silently). Xface .fdp files
// (player/io/xface_fdp.h) are read into the same FdpSidecar.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/standard/fapu.h"
#include "fba/standard/feature_points.h"
#include "fba/standard/status.h"

namespace fba::player {

struct FdpBinding {
  FpId id;
  std::string mesh;                    // name, role or index; empty = first skin mesh (else mesh 0)
  long long vertex = -1;               // -1: no vertex (position only)
  std::optional<glm::vec3> position;   // explicit position, source frame and units
};

struct FdpMeshInfo {
  std::string mesh;  // name or index as above (not a role)
  MeshRole role = MeshRole::kOther;
  std::optional<Attachment> follows;
};

struct FdpSidecar {
  std::string up, front;  // empty = not stated
  double scale = 1.0;
  bool flip_textures = false;
  std::vector<std::vector<std::uint32_t>> cut_openings;  // skin vertex contours to open
  std::vector<FdpMeshInfo> meshes;
  std::vector<FdpBinding> points;
  std::optional<Fapu> stated_fapu;  // FAPU0 distances the file states (Xface <fapu>): informative only
};

// Parses sidecar JSON. `source_name` prefixes every message ("song.json:3:
// feature_points: '2.99' is not a feature point"). Errors: kSyntax (bad JSON,
// wrong types, unknown keys, bad FP id or role), kOutOfRange (negative vertex,
// scale <= 0, non-finite numbers). Bounded: input > 16 MiB is rejected.
Status parse_fdp_json(std::string_view text, const std::string& source_name, FdpSidecar* out);

// Reads and parses a file. Errors: kIoError naming the path, then as above.
Status read_fdp_json(const std::string& path, FdpSidecar* out);

// Serialises a sidecar (stable key order, 2-space indent). stated_fapu is not written.
std::string write_fdp_json(const FdpSidecar& sidecar);

// Applies roles and bindings to a face in its source frame (before orientation).
// A binding for an FP bound earlier in the same sidecar replaces it only when
// its mesh has the FP's natural role (tongue for 6.x, eye_l/eye_r for 3.5/3.6,
// skin for the rest) and the earlier one's does not; otherwise it is ignored
// with a warning (Xface files bind 2.1 on both the skin and the lower teeth).
// Explicit positions set FeaturePoint::position (mesh = -1 unless a vertex is
// also given). Errors: kOutOfRange / kInvalidArgument naming the FP and mesh
// ("sidecar: 2.1: vertex 9000 out of range (mesh 'skin' has 468)"; "unknown mesh 'x'").
Status apply_fdp(const FdpSidecar& sidecar, const std::string& source_name, Face* face,
                 std::vector<std::string>* warnings);

// The role whose mesh should carry FP `id` (see apply_fdp).
MeshRole natural_role(FpId id);

}  // namespace fba::player
