// Face regions: which skin vertices belong to the upper or lower lip and to
// each eyelid, and where the mouth and eye openings are. Every layer above the
// face (muscle zones, the jaw, skin bindings, the mouth cut) reads them.
//
// Based on: the mouth and eye lines of Bouzid et al. §4.2 cut by the openings
// (DESIGN.md prototype findings): every skin vertex near the mouth is labelled
// upper or lower lip by the mouth line, the piecewise-linear curve through the
// inner-lip FPs (2.5, ½(2.7+2.9), ½(2.2+2.3), ½(2.6+2.8), 2.4), between the
// lip corners; vertices near an eye are labelled upper or lower lid by the eye
// line (outer corner, ½(3.1+3.3), inner corner) within a band that stops below
// the eyebrow and above the cheek. When the mesh has a boundary loop at the
// mouth or an eye (mesh_topology), that loop is recorded and its vertices are
// labelled by the same lines; closed mouths/eyes (MediaPipe, cgal-head) are cut
// by the lines alone, so they need no opening.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "fba/face/face.h"
#include "fba/face/mesh_topology.h"
#include "fba/standard/fapu.h"
#include "fba/standard/status.h"

namespace fba {

enum class Region : std::uint8_t {
  kNone = 0,
  kUpperLip,
  kLowerLip,
  kUpperLidL,
  kLowerLidL,
  kUpperLidR,
  kLowerLidR,
};

const char* to_string(Region r);

// An upper or lower lid of either eye.
inline bool is_lid(Region r) {
  return r == Region::kUpperLidL || r == Region::kLowerLidL || r == Region::kUpperLidR || r == Region::kLowerLidR;
}

struct FaceRegions {
  std::vector<Region> label;  // per vertex of the skin mesh
  // Boundary loops (indices into MeshTopology::boundary_loops) found at the
  // openings, -1 when the opening is closed in the mesh (then the FP lines cut).
  int mouth_loop = -1;
  int eye_loop_l = -1;
  int eye_loop_r = -1;
  bool has_mouth = false;  // the inner-lip FPs needed for the mouth line exist
  // The line that tells the lips apart, (x, y) model units, ascending x: midway
  // between the loop's two lips when the mesh has a mouth opening, else through
  // 2.4, 2.5 and the inner-lip FP pairs; empty without has_mouth.
  std::vector<glm::dvec2> mouth_line;
  bool has_eye_l = false;  // 3.7, 3.11 (+ 3.1/3.3 when present)
  bool has_eye_r = false;  // 3.12, 3.8 (+ 3.2/3.4)
};

// Height of the mouth line at x (model units; flat beyond its ends, 0 when empty).
double mouth_line_y(const FaceRegions& regions, double x);

// Labels the vertices of face.meshes[skin]. Needs FAPU (for band sizes). Never
// fails for a face with a skin mesh: regions whose FPs are missing are left
// unlabelled (has_mouth/has_eye_* false). Errors: kInvalidArgument for a bad
// mesh index.
Status compute_face_regions(const Face& face, int skin, const MeshTopology& topo, const Fapu& fapu,
                            FaceRegions* out);

}  // namespace fba
