// Fold limiter: a frame's field weights never fold the skin.
//
// A FAP frame can ask for more than a face can show: lids closing past each
// other at the eye corners, a lip corner pulled across a sliver triangle, a
// brow pressed into a lid at the range extremes. Then a skin triangle's normal
// turns by more than 90 degrees from its (skinned) neutral normal: the surface
// folds. After evaluate(), limit_folds() finds the folded skin triangles and
// scales back, step by step, the weights of the fields that fold them (those
// whose growth turns the triangle's normal further away), until no triangle
// folds or those fields are at 0. The frame then shows less than the FAPs ask
// in that region only; the pose weights are changed, so every consumer of the
// pose (the player, the glTF exporter) shows the same limited frame.
//
// Fold test (the one of fba/fap_fidelity.h count_flipped_skinned): triangle
// (a, b, c) folds when dot(N0', N1) < 0, N1 = (b − a) × (c − a) of the posed
// positions and N0' the neutral normal carried by the mean linear part of its
// vertices' skinning. Folds the fields cannot undo come from the jaw's skin
// blending (a jaw shifted or thrust far past the upper lip): then the jaw's
// rotation and translation are scaled back the same way. Triangles far below the mesh's
// resolution (longest edge under kFoldMinEdgeShare of the median edge: Song
// has 4, at its mouth corners, under 0.23 model units against a median of
// 2.35) are not checked: their orientation is invisible and they would stop
// whole muscles for nothing; nor are triangles that close an opening
// (closes_opening below).
//
// Based on: issue 6 ("no triangle flips ... at every FAP's range extremes",
// "real streams animate without a flipped triangle"); the limit is a
// saturation, like a real face's: muscles cannot pull skin through itself.
// Cost: one pass per frame over the triangles a field or the jaw blend can
// fold (a triangle every vertex of which no field moves and one joint carries
// rigidly cannot fold: not checked); frames that fold add, per step, an
// incremental update of the limited fields' vertices and a re-check of their
// triangles. No allocation.
#pragma once

#include <cstdint>
#include <vector>

#include "fba/rig.h"

namespace fba {

constexpr double kFoldMinEdgeShare = 0.1;

// kFoldMinEdgeShare x the median edge length of the triangles (model units): a
// triangle whose longest edge is shorter is not checked for folds. Allocates.
double fold_min_edge(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles);

// Whether skin triangle t joins the upper and the lower lip, or the upper and
// the lower lid of one eye (Rig::regions): it closes an opening of the mesh
// (Song's lip strip, MediaPipe's closed eyes) and must stretch and turn when
// the opening opens, so it is not fold-checked either.
bool closes_opening(const Rig& rig, const glm::uvec3& t);

// Whether the fold test applies to triangle t at rest (non-degenerate, longest edge >= min_edge).
bool fold_checked(const std::vector<glm::vec3>& positions, const glm::uvec3& t, double min_edge);

// The checked triangles of one mesh that fields move (the skin, the tongue,
// meshes that follow the skin), with its vertex -> field table.
struct FoldMesh {
  int mesh = -1;
  std::vector<glm::uvec3> triangles;        // checked triangles (fold_checked, not closes_opening)
  std::vector<glm::vec3> neutral_normal;    // (b − a) × (c − a) at rest, model units²
  std::vector<std::int8_t> joint;           // per triangle: the joint all 3 vertices follow with weight 1, or -1
  // Blended triangles (joint -1) with two joints in all: j0, j1 and the mean
  // weight of j1 over the 3 vertices (the mean skinning matrix is then
  // (1 − w)·M_j0 + w·M_j1); blend_j0 = -1 for more joints (general path).
  std::vector<std::int8_t> blend_j0, blend_j1;
  std::vector<float> blend_w;
  std::vector<std::uint32_t> vertex_field_offsets, vertex_fields;  // vertex -> fields with a delta there (CSR)
  std::vector<std::uint32_t> vertex_slots;  // same order: index of the vertex in the field's part on this mesh
  std::vector<int> part;                    // per field: index of its part on this mesh, -1
  std::vector<std::uint32_t> vertex_triangle_offsets, vertex_triangles;  // vertex -> checked triangles (CSR)
  std::vector<std::uint8_t> affected;       // scratch per triangle: re-checked in this step
  // Cells: the triangles grouped by an 8x8x8 grid over their centroids. Per
  // field, the cells it touches and its largest relative deformation there,
  // q = max(|Δ1|, |Δ2|) / h per unit weight (Δ the change of the triangle's two
  // edges from its first vertex, h = |N0| / longest edge). A cell whose
  // Σ |w_f|·q_f stays under kFoldFreeBound cannot fold (limit_folds' header).
  std::vector<std::uint32_t> cell_offsets, cell_triangles;  // cell -> triangles (CSR)
  std::vector<std::uint8_t> cell_blend_joints;              // per cell: bit j set when a blended triangle uses joint j
  std::vector<std::uint32_t> field_cell_offsets, field_cells;  // field -> cells (CSR, size fields + 1)
  std::vector<float> field_cell_q;
  std::vector<float> cell_sum;              // scratch per cell
};

struct FoldedTriangle {
  std::uint32_t slot = 0;      // index into FoldLimiter::meshes
  std::uint32_t triangle = 0;  // index into that FoldMesh's triangles
};

// A triangle moved by fields whose weights w_f give Σ |w_f|·q_f < √2 − 1 cannot
// fold: N·N0 ≥ |N0|²(1 − 2Q − Q²) > 0 (Q that sum, by the triangle inequality
// on the edge changes), and a rigid joint keeps the sign. Used with margin.
constexpr float kFoldFreeBound = 0.35f;

// Per-rig tables plus per-frame scratch. Build with make_fold_limiter(rig);
// then use it only with that rig.
struct FoldLimiter {
  std::vector<FoldMesh> meshes;             // the skin first
  // Scratch (sized once):
  std::vector<float> scale;                 // per field: limit factor of this frame, 1 = untouched
  std::vector<FoldedTriangle> folded;       // folded triangles of the current pass (after limit_folds: those left)
  std::vector<std::uint32_t> limited;       // fields scaled this frame
  std::vector<std::uint8_t> mark;           // per field: in `step` (1) / in `limited` (2)
  std::vector<std::uint32_t> step;          // fields to scale in the current step
  std::vector<FoldedTriangle> recheck;      // triangles the current step's fields move
};

FoldLimiter make_fold_limiter(const Rig& rig);

struct FoldReport {
  int folded = 0;         // triangles (skin, tongue, ...) folded before limiting
  int remaining = 0;      // still folded after (joint-caused folds)
  int fields_limited = 0; // fields whose weight was scaled back
  float min_scale = 1.0f; // smallest factor applied to a field (1: none)
  float jaw_scale = 1.0f; // factor applied to the jaw's rotation and translation (1: none)
};

// Scales back the fields folding the skin in *pose / *positions (which must
// come from evaluate(rig, *pose, positions)) and updates both consistently.
// No allocation.
FoldReport limit_folds(const Rig& rig, FoldLimiter* limiter, Pose* pose, MeshPositions* positions);

}  // namespace fba
