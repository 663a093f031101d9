// Joint calibration of overlapping FAPs, frame side (the build side is
// build_fap_groups in fba/mapping/fap_mapping.cpp; the groups are Rig::fap_groups).
//
// For a group with two or more non-zero FAPs: over the FPs of those FAPs (rows:
// x, y, z of each, in the world frame the skinning gives each FP), unknowns are
// each non-zero FAP's effective value u_j (FAPU counts, the response column of
// the side of u_j) and the corrector deformer weight of every row no non-zero
// FAP targets; targets are v_i·FAPU along FAP i's axis (a lip corner drawn in
// also forward, FapGroup::forward) and 0 on the other rows.
// Solved as regularised least squares with sign constraints (the solver
// header comment in fap_joint_solve.cpp gives the method and λ). Then, the FAPs
// fixed, the correctors of the FAPs' own rows fit what the FAPs leave of their
// targets, each moving its row by at most 20% of the row's target
// (fit_remainder_with_correctors). A group with fewer than two non-zero FAPs is
// left as given.
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fba/rig/rig.h"

namespace fba {

constexpr int kMaxJointUnknowns = kMaxFapGroup + kMaxGroupRows;  // FAPs + correctors of one group

// Scratch of one group solve (internal to fap_joint_solve.cpp; fixed size,
// ~240 KB). Row-major A (at[r][a]: row r of unknown a's column), AᵀA by
// unknown (kept across the active-set passes), the compacted normal matrix /
// Cholesky factor, a non-zero index list and the FAP block kept across passes.
struct JointSolveScratch {
  std::array<std::array<double, kMaxJointUnknowns>, kMaxGroupRows> at;
  std::array<std::array<double, kMaxJointUnknowns>, kMaxJointUnknowns> gram;
  std::array<double, kMaxJointUnknowns * kMaxJointUnknowns> m;
  std::array<std::uint8_t, kMaxJointUnknowns> nz;
  std::array<double, kMaxFapGroup * kMaxFapGroup> schur;  // FAP block after the correctors' elimination (stride kMaxFapGroup)
  std::array<double, kMaxJointUnknowns> schur_y;          // the forward solve at that point
};

// Caller-owned state of the group solves: the scratch on the heap (one per
// animation; not shared between threads). Without one (nullptr, or a
// default-constructed workspace) the scratch lives on the solver's stack.
struct JointSolveWorkspace {
  std::vector<JointSolveScratch> scratch;  // 1 when the rig has groups
};

// A workspace for the rig (allocates once).
JointSolveWorkspace make_joint_solve_workspace(const Rig& rig);

// Solves every group of rig.fap_groups for the current pose's joint transforms:
// rewrites (*eff)[n-1] (FAPU counts) of the FAPs of every group with two or
// more non-zero values, and adds the corrector deformer weights to
// weights[0, num_weights). No allocation. workspace may be nullptr (then
// ~240 KB of stack).
void solve_fap_groups(const Rig& rig, const Pose& pose, std::array<double, kNumFaps>* eff, float* weights,
                      std::size_t num_weights, JointSolveWorkspace* workspace);

}  // namespace fba
