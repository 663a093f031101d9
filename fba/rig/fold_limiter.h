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
// Fold test: fba/rig/fold_test.h (folds_skinned, with its exclusions: slivers
// far below the mesh's resolution and triangles that close an opening are not
// checked). Folds the fields cannot undo come from the jaw's skin blending (a
// jaw shifted or thrust far past the upper lip): then the jaw's rotation and
// translation are scaled back the same way.
//
// Based on: issue 6 ("no triangle flips ... at every FAP's range extremes",
// "real streams animate without a flipped triangle"); the limit is a
// saturation, like a real face's: muscles cannot pull skin through itself.
// Cost: per frame, the bound of every cell (below; a few flops per field and
// cell it touches), then the fold test of the triangles of the cells the bound
// cannot clear (a triangle every vertex of which no field moves and one joint
// carries rigidly cannot fold: never checked); frames that fold add, per step,
// an incremental update of the limited fields' vertices and a re-check of
// their triangles. No allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>

#include "fba/rig/fold_test.h"
#include "fba/rig/rig.h"

namespace fba {

// Cells that cannot fold: the bound Q of a cell (fold_cell_q) bounds, for
// every triangle in it, the relative perturbation of its edges by the fields
// and the skin blending; a cell with Q < kFoldFreeBound (< √2 − 1) holds no
// folded triangle and is not tested. Based on: the derivation in
// docs/fold_limiter.md (tested by tests/test_fold_limiter.cpp on random
// triangles, skins and joints, and on random Song poses). The fields below are
// its per-cell factors, named as there.
struct FoldCell {
  glm::vec3 centre{0.0f};   // c: centre of the bounding box of the cell's vertices (model units)
  float radius = 0.0f;      // r: largest |p_i − c| (model units)
  std::int8_t ref = 0;      // K: the joint of the largest mean weight
  std::int8_t other = -1;   // the one other joint with a weight in the cell, -1 (none or several)
  bool always = false;      // a negative weight or weights far from summing to 1: always checked
  bool blended = false;     // some triangle has weights on more than one joint, or U > 0
  float sum_lo = 1.0f, sum_hi = 1.0f;           // smallest / largest s̄
  float rigid_scale = 1.0f;                     // (sum_hi / sum_lo)²
  float centre_norm = 0.0f;                     // |c| (model units)
  float sum_dev = 0.0f;                         // U, 1 / model units
  std::array<float, kNumJoints> grad{};         // G_j, 1 / model units
  std::array<float, kNumJoints> base{};         // B_j
  std::array<float, kNumJoints> base_aspect{};  // BL_j
  std::array<float, kNumJoints> mean{};         // largest ω̄_j
};

// One triangle as the bound sees it: rest positions and per-vertex joint weights.
struct FoldTriangleSkin {
  std::array<glm::vec3, 3> p{};
  std::array<std::array<float, kNumJoints>, 3> w{};
};

// The cell factors of n ≥ 1 triangles (each with |n0| > 0).
FoldCell make_fold_cell(const FoldTriangleSkin* triangles, std::size_t n);

// Per-frame joint quantities of the bound.
struct FoldJoints {
  std::array<glm::mat4, kNumJoints> m{};                           // M_j (joint_matrices)
  std::array<float, kNumJoints> eps{};                             // ε_j
  std::array<float, kNumJoints> sigma_lo{};                        // √(1 − ε_j), 0 when ε_j ≥ 1
  float sigma = 1.0f;                                              // σ̂
  std::array<std::array<float, kNumJoints>, kNumJoints> lambda{};  // ‖L_j − L_k‖_F
  std::array<float, kNumJoints> rigid{};    // (σ̂ / √(1 − ε_K))² (+inf when ε_K ≥ 1): Q / S_q of a one-joint cell
  std::array<float, kNumJoints> shift{};    // |t_j| (model units)
  std::array<bool, kNumJoints> apart{};     // some other joint's M_j differs from M_K
  std::array<std::array<glm::mat4, kNumJoints>, kNumJoints> apart_m{};  // M_j − M_k
};
FoldJoints make_fold_joints(const std::array<glm::mat4, kNumJoints>& m);

// Q of a cell for the field sums s_q = Σ_f |w_f| q_f and s_m = Σ_f |w_f| m_f
// (q_f, m_f the cell's largest); +infinity when the bound does not apply
// (cell.always, σ⁻ ≤ 0). Q < kFoldFreeBound: no triangle of the cell folds.
float fold_cell_q(const FoldCell& cell, const FoldJoints& joints, float s_q, float s_m);

// A field's factors on one cell (FoldMesh::field_cells).
struct FoldFieldCell {
  std::uint32_t cell = 0;
  float q = 0.0f;  // largest q_f over the cell's triangles
  float m = 0.0f;  // largest m_f, model units per unit weight
};

// The skip threshold of the bound above (< √2 − 1 ≈ 0.414, with margin).
constexpr float kFoldFreeBound = 0.35f;

// Largest number of cells per axis of the grid the checked triangles of a mesh are grouped in.
constexpr int kFoldGrid = 12;

// Skin class of a triangle whose vertices use more than two joints (mean of the vertex matrices).
constexpr std::uint8_t kFoldClassGeneral = 16;

// Per-frame scratch of a FoldMesh's fold test (sized once): the triangles to
// test, bucketed by skin class, and their data gathered into float arrays.
struct FoldScratch {
  std::vector<std::uint8_t> classes;         // the skin classes of the mesh's triangles
  std::vector<std::uint32_t> class_offsets;  // bucket of classes[k]: todo[class_offsets[k], class_fill[k])
  std::vector<std::uint32_t> class_fill;
  std::vector<std::uint32_t> todo;
  std::vector<std::uint8_t> cell_checked;    // per cell: not cleared by the bound in the last pass
  std::vector<float> e1x, e1y, e1z, e2x, e2y, e2z, nx, ny, nz, w, d;
};

// The checked triangles of one mesh that fields move (the skin, the tongue,
// meshes that follow the skin, a mouth bag bound to the lips), with its vertex
// -> field table.
struct FoldMesh {
  int mesh = -1;
  // Checked triangles (fold_checked, not closes_opening), ordered by cell (a
  // grid of at most kFoldGrid³ over their rest centroids), then by skin class.
  std::vector<glm::uvec3> triangles;
  std::vector<glm::vec3> neutral_normal;    // (b − a) × (c − a) at rest, model units²
  // Skin class per triangle: 4·j0 + j1 when its vertices use joints j0 ≤ j1
  // only (j0 = j1: that joint carries it rigidly), the mean skinning matrix
  // then being (1 − w)·M_j0 + w·M_j1 (w = blend_w); else kFoldClassGeneral.
  std::vector<std::uint8_t> skin_class;
  std::vector<float> blend_w;
  std::vector<std::uint8_t> class_slot;     // per triangle: index of its class in scratch.classes
  std::vector<std::uint32_t> triangle_cell; // per triangle: its cell
  std::vector<std::uint32_t> vertex_field_offsets, vertex_fields;  // vertex -> fields with a delta there (CSR)
  std::vector<std::uint32_t> vertex_slots;  // same order: index of the vertex in the field's part on this mesh
  std::vector<int> part;                    // per field: index of its part on this mesh, -1
  std::vector<std::uint32_t> vertex_triangle_offsets, vertex_triangles;  // vertex -> checked triangles (CSR)
  std::vector<std::uint8_t> affected;       // scratch per triangle: re-checked in this step
  std::vector<std::uint32_t> cell_offsets;  // cell c: triangles [cell_offsets[c], cell_offsets[c + 1])
  std::vector<FoldCell> cells;
  std::vector<std::uint32_t> field_cell_offsets;  // field -> field_cells (CSR, size fields + 1)
  std::vector<FoldFieldCell> field_cells;
  std::vector<std::uint32_t> field_triangle_offsets, field_triangles;  // field -> checked triangles it moves (CSR)
  std::vector<glm::vec2> cell_sum;          // scratch per cell: (S_q, S_m)
  FoldScratch scratch;
};

struct FoldedTriangle {
  std::uint32_t slot = 0;      // index into FoldLimiter::meshes
  std::uint32_t triangle = 0;  // index into that FoldMesh's triangles
};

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
