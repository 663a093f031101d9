// The fold test: the one definition of "this triangle of the posed rig has
// folded", used by the fold limiter (fba/rig/fold_limiter.h), the FAP
// calibration's first fold (fba/mapping/fap_mapping.cpp), the muscle field
// shaping (through fba/face/triangle_fold.h), the evaluation
// (fba/eval/fap_fidelity.h, frame_check.h) and the tests.
//
// Triangle t = (a, b, c) of mesh m folds when triangle_folds(N0', a, b, c):
// N1 = (b − a) × (c − a) of the posed positions against N0', the rest normal
// carried by the mean linear part of its vertices' skinning
// (skinned_rest_normal), so rigid head, jaw and eye rotations are not folds,
// folds made by fields or by skin-weight blending are. Tested are only the
// triangles fold_tested(): fold_checked (non-degenerate, longest edge at least
// fold_min_edge = kFoldMinEdgeShare of the median edge: Song has 4 under 0.23
// model units at its mouth corners against a median of 2.35; their orientation
// is invisible) and, on the skin, not closes_opening (a triangle joining the
// two lips or the two lids of an eye must stretch and turn when the opening opens).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "fba/face/triangle_fold.h"
#include "fba/rig/rig.h"

namespace fba {

// Whether skin triangle t joins the upper and the lower lip, or the upper and
// the lower lid of one eye (Rig::regions): it closes an opening of the mesh
// (Song's lip strip, MediaPipe's closed eyes).
bool closes_opening(const Rig& rig, const glm::uvec3& t);

// Whether triangle t of mesh `mesh` is fold-tested: fold_checked(rig.neutral[mesh],
// t, min_edge) and, when mesh is the skin, not closes_opening(rig, t). Pass
// min_edge = fold_min_edge(rig.neutral[mesh], triangles), computed once.
bool fold_tested(const Rig& rig, int mesh, const glm::uvec3& t, double min_edge);

// The linear parts (3x3) of joint_matrices(rig, pose).
std::array<glm::mat3, kNumJoints> joint_linear_parts(const std::array<glm::mat4, kNumJoints>& mats);

// Linear part of vertex v's skinning: Σ_j w_j L_j (lin: joint_linear_parts).
glm::mat3 skinned_linear(const MeshSkin& skin, const std::array<glm::mat3, kNumJoints>& lin, std::uint32_t v);

// N0' of triangle t of mesh `mesh`: (M a1) × (M a2), a_k the rest edges, M the
// mean of its three vertices' skinned_linear (not normalised).
glm::vec3 skinned_rest_normal(const Rig& rig, const std::array<glm::mat3, kNumJoints>& lin, int mesh,
                              const glm::uvec3& t);

// The fold test of one fold-tested triangle t of mesh `mesh` at `positions` (posed).
bool folds_skinned(const Rig& rig, const std::array<glm::mat3, kNumJoints>& lin, int mesh,
                   const std::vector<glm::vec3>& positions, const glm::uvec3& t);

// How many of `triangles` (of mesh `mesh`) are fold_tested and fold at `positions`
// under `pose`.
int count_flipped_skinned(const Rig& rig, const Pose& pose, int mesh, const std::vector<glm::vec3>& positions,
                          const std::vector<glm::uvec3>& triangles, double min_edge);

// The same test without a rig (no skinning: N0' is the rest normal of `before`;
// only degenerate triangles are left out): how many of `triangles` fold from
// `before` to `after`.
int count_flipped_triangles(const std::vector<glm::vec3>& before, const std::vector<glm::vec3>& after,
                            const std::vector<glm::uvec3>& triangles);

}  // namespace fba
