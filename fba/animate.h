// animate(): FAP values -> deformed positions of every mesh of the face, end to end
// (fap_to_pose then evaluate).
#pragma once

#include "fba/fap_mapping.h"
#include "fba/fap_values.h"
#include "fba/rig.h"

namespace fba {

// Reusable per-frame buffers: the pose and the positions (allocated once).
struct RigFrame {
  Pose pose;
  MeshPositions positions;  // per mesh, like Rig::neutral
};

RigFrame make_frame(const Rig& rig);

// Fills frame->pose from the values and frame->positions from the pose. frame
// must come from make_frame(rig). No allocation.
void animate(const Rig& rig, const FapValues& values, RigFrame* frame);

}  // namespace fba
