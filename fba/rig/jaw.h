// The jaw: which skin vertices rotate with it (paper §4.3.1) and the rotation
// that opens it (§4.3.2, eq. 3).
//
// Based on: Bouzid et al. §4.3. Detection: project the skin on the profile plane
// through the midpoint of 10.7-10.8 with normal towards 10.8; the chin is the set
// of vertices whose projections fall inside the angular sector (p1, p2, p3) =
// projections of (2.14, 10.8, 8.3), apex p2; the lower lip likewise with the
// sector (2.14, 10.8, 2.3)... bounded above by the mouth line (the lower-lip
// region of fba/muscles/influence_zone.h); the inner lower-lip contour is the boundary
// loop nearest 2.3 walked to the vertices nearest the inner corners 2.4/2.5 (the
// paper's 8.3/8.4 when those are missing).
// Meshes without a mouth opening (no boundary loop near 2.3) use the mouth line
// alone (JawDetection::contour_source says which); faces loaded through
// player::load_face have a closed mouth cut open first (fba/face/mouth_cut.h), so
// they all get the walk.
// Our additions: the sector is restricted to the front of the face (in front of
// the pivot) and below the mouth line; weights fade smoothly (raised cosine) over
// the last 15% of the sector angle and towards the lip corners (within 0.3·MW0
// of 8.3/8.4, down to 0.5 at the corner), so corners do not tear when the jaw
// opens; the jaw/head transition is smoothed over the mesh to a width of at
// least 0.2·MW0 whatever the mesh's resolution (a subdivided face gets the
// same weights, not a sharper step that folds when the jaw shifts).
// Rotation: about the line through 10.8 parallel to X; positive angle opens (the
// chin moves down). jaw_open_angle() is the closed form for "2.1 drops by d".
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/standard/fapu.h"
#include "fba/face/face_regions.h"
#include "fba/face/mesh_topology.h"
#include "fba/standard/status.h"

namespace fba {

enum class ContourSource : std::uint8_t {
  kBoundaryWalk,  // the paper's walk along the boundary loop at the mouth
  kMouthLine,     // closed mouth: the FP mouth line of the regions
};

struct JawDetection {
  std::vector<float> weight;  // per skin vertex, 0..1 (1 = moves rigidly with the jaw)
  std::vector<std::uint32_t> chin;             // vertices inside the chin sector (paper)
  std::vector<std::uint32_t> lower_lip;        // lower-lip vertices (sector + mouth line)
  std::vector<std::uint32_t> inner_lower_lip;  // the walked contour (canonical ids), empty for kMouthLine
  ContourSource contour_source = ContourSource::kMouthLine;
  glm::vec3 pivot{0.0f};  // a point of the rotation axis (10.8; model units)
};

// Detects the jaw on face.meshes[skin]. Needs FPs 2.1, 2.14 (or 2.13 mirrored),
// 8.3, 10.8 (or 10.7 mirrored; else estimated from 2.14 and say so in *note).
// Errors: kMissingFeaturePoint naming the points.
Status detect_jaw(const Face& face, int skin, const MeshTopology& topo, const FaceRegions& regions,
                  const Fapu& fapu, JawDetection* out, std::string* note);

// Angle (radians, >= 0) of the rotation about X through `pivot` that lowers the
// point `chin` by `drop` model units (>= 0), following eq. 3. `chin_yz` is chin −
// pivot in (y, z). Drops beyond reach clamp to the lowest point of the circle.
double jaw_open_angle(glm::vec2 chin_yz, double drop);

}  // namespace fba
