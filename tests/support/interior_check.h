// InteriorChecker: do the meshes inside the mouth (mouth bag, teeth) stay
// inside the skin when the face moves?
//
// A vertex of a non-skin mesh is covered by the skin when the line through it
// parallel to the head's view axis (the head joint's local Z, +Z towards the
// viewer) crosses a skin triangle in front of it; it is inside the skin when
// it lies on the inner side of the crossing nearest to it (the triangle's
// outward normal, counter-clockwise from outside (fba/face/face.h), points away from
// it). The check works in the head's frame, so head rotations (FAPs 48-50) do
// not change it. Only vertices inside and covered at neutral by more than the
// tolerance are checked (hair outside the skin and vertices whose Z line meets
// no skin are left out, and so are meshes that follow the skin, such as
// lashes; the tongue, which FAPs 43-47 thrust out of the mouth on purpose; and
// the eyeballs: one uncovered by a raised lid lies in front of the lid's inner
// lining, whose deep edge, the eye loop, lags behind the lid's front edge, so
// along Z it cannot be told from an eyeball through a lid).
// A checked vertex shows through the skin in a pose when no skin lies in front
// of it by more than the tolerance and it is not seen through an opening (the
// XY projection of the posed mouth or eye loop, FaceRegions): the skin moved
// behind it, and the screen shows the inner mesh where skin should be.
//
// Based on: issue 6 ("a face that looks wrong is a bug"): in visemes oh and ou
// Song's mouth bag and upper teeth showed through the cheeks beside the mouth
// corners. The nearest crossing along one axis is the ray-parity test of
// point-in-mesh cut to the nearest surface, which tolerates open meshes (the
// mouth, eye and neck openings).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/rig/rig.h"

namespace fba {

struct InteriorReport {
  int checked = 0;           // vertices inside the skin at neutral
  int outside = 0;           // of those, showing through the skin in the pose
  double max_depth = 0.0;    // largest height of a showing vertex above the skin behind it (along Z,
                             // model units; 0 when skin lies in front of it within the tolerance)
  int worst_mesh = -1;       // mesh and vertex of max_depth (-1: none outside)
  int worst_vertex = -1;
  std::vector<int> outside_per_mesh;  // per mesh of the rig (the skin's entry stays 0)
};

class InteriorChecker {
 public:
  // tolerance: model units. A vertex counts as covered only when skin lies in
  // front of it by more than this (closer skin z-fights with it on screen), and
  // only vertices inside and covered by more than this at neutral are checked.
  // rig (built from face) must outlive the checker; face is read here only
  // (mesh roles).
  InteriorChecker(const Face& face, const Rig& rig, double tolerance);

  // Checks posed positions (from evaluate()/animate() with `pose`). Non-finite
  // vertices are not counted (FrameChecker reports them), nor are skin
  // triangles with a non-finite corner. Allocates only when a pose's triangles
  // cover more grid cells than any earlier one did (the list starts with room
  // for twice the neutral's).
  const InteriorReport& check(const Pose& pose, const MeshPositions& positions);

 private:
  // The skin crossings on the Z line through p (head frame, model units).
  struct ZLine {
    bool hit = false;
    double depth = 0.0;  // signed depth inside the nearest crossing (> 0: on its inner side)
    double front = -std::numeric_limits<double>::infinity();  // farthest crossing in front of p (> 0)
    double behind = std::numeric_limits<double>::infinity();  // nearest crossing behind p (> 0)
  };
  ZLine z_line(const glm::vec3& p) const;
  bool in_opening(const glm::vec3& p) const;  // inside the XY projection of a posed opening loop
  void build_grid();  // grid of skin_'s triangles

  const Rig& rig_;
  double tolerance_;
  std::vector<std::vector<std::uint32_t>> checked_;  // per mesh: vertices inside at neutral
  // Skin in the head frame and a uniform XY grid of its triangles (CSR).
  std::vector<glm::vec3> skin_;
  int grid_n_ = 0;
  glm::vec3 lo_{0.0f}, cell_{1.0f};
  std::vector<std::uint32_t> cell_start_, cell_tris_;
  InteriorReport report_;
};

}  // namespace fba
