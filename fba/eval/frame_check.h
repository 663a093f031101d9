// FrameChecker: is an animated frame sane? No flipped skin triangle (measured
// against the normal its skinning carries, so rigid head, jaw and eye rotations
// are not flips: count_flipped_skinned), no vertex beyond the explosion bound,
// every position finite.
//
// Based on: issue 6/9 ("no triangle flips and no vertex explodes"); the bound
// is fba/eval/fap_fidelity.h explosion_bound(): 2 x the sum of the FAPs' target
// displacements plus a small epsilon. Flips: count_flipped_skinned()
// (fba/eval/fap_fidelity.h), a normal turning by more than 90 degrees from its
// skinned neutral normal. check() does not allocate.
#pragma once

#include <cstdint>
#include "fba/mapping/animate.h"
#include "fba/face/face.h"
#include "fba/standard/fap_values.h"
#include "fba/rig/rig.h"

namespace fba {

struct FrameCheck {
  int flipped = 0;       // skin triangles flipped relative to the neutral face
  double max_move = 0;   // largest vertex displacement (all meshes, head motion included), model units
  double bound = 0;      // explosion bound for this frame's values, model units
  bool finite = true;
  bool ok() const { return finite && flipped == 0 && max_move <= bound; }
};

class FrameChecker {
 public:
  // `face` and `rig` must outlive the checker (rig built from face).
  FrameChecker(const Face& face, const Rig& rig);
  // Checks a frame animated from `values` (animate(rig, values, &frame)).
  FrameCheck check(const FapValues& values, const RigFrame& frame);

 private:
  const Face& face_;
  const Rig& rig_;
  double radius_ = 0;
  double min_edge_ = 0;  // fold_min_edge of the skin (fba/rig/fold_limiter.h)
};

}  // namespace fba
