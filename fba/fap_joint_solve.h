// Joint calibration of overlapping FAPs, frame side (the build side is
// build_fap_groups in fba/fap_mapping.cpp; the groups are Rig::fap_groups).
//
// For a group with two or more non-zero FAPs: over the FPs of those FAPs (rows:
// x, y, z of each, in the world frame the skinning gives each FP), unknowns are
// each non-zero FAP's effective value u_j (FAPU counts, the response column of
// the side of u_j) and the corrector deformer weight of every row no non-zero
// FAP targets; targets are v_i·FAPU along FAP i's axis and 0 on the other rows.
// Solved as regularised least squares with sign constraints (the solver
// header comment in fap_joint_solve.cpp gives the method and λ). A group with
// fewer than two non-zero FAPs is left as given.
#pragma once

#include <array>
#include <cstddef>

#include "fba/rig.h"

namespace fba {

// Caller-owned state of the group solves (one per animation; not shared
// between threads). nullptr where a workspace is asked for means "none".
struct JointSolveWorkspace {};

// A workspace sized for the rig's groups (allocates once).
JointSolveWorkspace make_joint_solve_workspace(const Rig& rig);

// Solves every group of rig.fap_groups for the current pose's joint transforms:
// rewrites (*eff)[n-1] (FAPU counts) of the FAPs of every group with two or
// more non-zero values, and adds the corrector deformer weights to
// weights[0, num_weights). No allocation. workspace may be nullptr.
void solve_fap_groups(const Rig& rig, const Pose& pose, std::array<double, kNumFaps>* eff, float* weights,
                      std::size_t num_weights, JointSolveWorkspace* workspace);

}  // namespace fba
