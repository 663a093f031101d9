#include "fba/mapping/animate.h"

#include <algorithm>

namespace fba {

RigFrame make_frame(const Rig& rig) {
  RigFrame f;
  f.pose = make_pose(rig);
  f.positions = make_positions(rig);
  f.solve = make_joint_solve_workspace(rig);
  f.limiter = make_fold_limiter(rig);
  return f;
}

void animate(const Rig& rig, const FapValues& values, RigFrame* frame) {
  fap_to_pose(rig, values, &frame->pose, &frame->solve);
  evaluate(rig, frame->pose, &frame->positions);
  frame->fold = frame->limit_folds ? limit_folds(rig, &frame->limiter, &frame->pose, &frame->positions) : FoldReport{};
}

void animate(const Rig& rig, const FapValues& values, RigFrame* frame, MeshPositions* morphed) {
  fap_to_pose(rig, values, &frame->pose, &frame->solve);
  morph(rig, frame->pose, morphed);
  for (std::size_t m = 0; m < frame->positions.size(); ++m)
    std::copy((*morphed)[m].begin(), (*morphed)[m].end(), frame->positions[m].begin());
  skin_morphed(rig, frame->pose, &frame->positions);
  frame->fold = frame->limit_folds ? limit_folds(rig, &frame->limiter, &frame->pose, &frame->positions) : FoldReport{};
  if (frame->fold.fields_limited > 0) morph(rig, frame->pose, morphed);
}

}  // namespace fba
