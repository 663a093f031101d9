// animate(): FAP values -> deformed positions of every mesh of the face, end to end
// (fap_to_pose then evaluate).
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include "fba/mapping/fap_mapping.h"
#include "fba/standard/fap_values.h"
#include "fba/rig/fold_limiter.h"
#include "fba/rig/rig.h"

namespace fba {

// Reusable per-frame buffers: the pose and the positions (allocated once).
struct RigFrame {
  Pose pose;
  MeshPositions positions;  // per mesh, like Rig::neutral
  JointSolveWorkspace solve;  // scratch of fap_to_pose's joint FAP solve (fba/mapping/fap_joint_solve.h)
  // Fold limiting (fba/rig/fold_limiter.h), on by default: the pose's field weights
  // are scaled back where they would fold the skin. `fold` is what the last
  // animate() did.
  bool limit_folds = true;
  FoldLimiter limiter;
  FoldReport fold;
};

RigFrame make_frame(const Rig& rig);

// Fills frame->pose from the values and frame->positions from the pose, then
// limits folds (when frame->limit_folds). frame must come from make_frame(rig).
// No allocation.
void animate(const Rig& rig, const FapValues& values, RigFrame* frame);

// The same, and *morphed gets the morph of the final (limited) weights with
// every face joint at rest (fba/rig/rig.h morph: what a body skins on its own
// skeleton, fba/body/body_face_rig.h). The morph is computed once: the frame's
// positions are its skin (skin_morphed); only a frame whose weights the
// limiter scaled back is morphed again. frame->positions are bit for bit what
// animate() gives. morphed from make_positions(rig). No allocation.
void animate(const Rig& rig, const FapValues& values, RigFrame* frame, MeshPositions* morphed);

}  // namespace fba
