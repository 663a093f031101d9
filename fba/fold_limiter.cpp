#include "fba/fold_limiter.h"

#include <algorithm>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

namespace fba {
namespace {

// Each step scales the folding fields by kStep; the last one sets them to 0.
// 0.8^10 ≈ 0.11: eleven steps at most.
constexpr float kStep = 0.8f;
constexpr int kMaxSteps = 11;

// Linear part of a vertex's skinning (Σ w_j · M_j, 3x3).
glm::mat3 vertex_linear(const MeshSkin& sk, const std::array<glm::mat3, kNumJoints>& lin, std::uint32_t v) {
  if (sk.single_joint >= 0) return lin[sk.single_joint];
  const SkinInfluence& in = sk.influences[v];
  if (in.weight[0] == 1.0f) return lin[in.joint[0]];
  glm::mat3 m(0.0f);
  for (int k = 0; k < 4; ++k)
    if (in.weight[k] != 0.0f) m += in.weight[k] * lin[in.joint[k]];
  return m;
}

struct Frame {
  const Rig& rig;
  const FoldLimiter& lim;
  std::array<glm::mat3, kNumJoints> lin;
  std::array<bool, kNumJoints> still;

  std::array<std::array<bool, kNumJoints>, kNumJoints> same;  // M_a == M_b (whole transforms)

  void set_joints(const Pose& pose) {
    const std::array<glm::mat4, kNumJoints> mats = joint_matrices(rig, pose);
    for (int j = 0; j < kNumJoints; ++j) {
      lin[j] = glm::mat3(mats[j]);
      still[j] = lin[j] == glm::mat3(1.0f);
    }
    // Whole transforms: a jaw shifted without turning has head's linear part but
    // still deforms the triangles blended between them.
    for (int a = 0; a < kNumJoints; ++a)
      for (int b = 0; b < kNumJoints; ++b) same[a][b] = mats[a] == mats[b];
  }

  // The neutral normal as the skinning carries it (count_flipped_skinned's N0').
  glm::vec3 carried_normal(const FoldMesh& fm, std::uint32_t t) const {
    const int j = fm.joint[t];
    if (j >= 0) return still[j] ? fm.neutral_normal[t] : lin[j] * fm.neutral_normal[t];
    const int j0 = fm.blend_j0[t];
    if (j0 >= 0) {
      const int j1 = fm.blend_j1[t];
      if (same[j0][j1]) return still[j0] ? fm.neutral_normal[t] : lin[j0] * fm.neutral_normal[t];
      // cross(M a, M b) = cof(M) (a × b), cof(M) = [c1 × c2, c2 × c0, c0 × c1] for M = [c0 c1 c2].
      const glm::mat3 m = lin[j0] + fm.blend_w[t] * (lin[j1] - lin[j0]);
      const glm::vec3 n = fm.neutral_normal[t];
      return n.x * glm::cross(m[1], m[2]) + n.y * glm::cross(m[2], m[0]) + n.z * glm::cross(m[0], m[1]);
    }
    const MeshSkin& sk = rig.skins[fm.mesh];
    const glm::uvec3 tri = fm.triangles[t];
    const glm::mat3 m = (vertex_linear(sk, lin, tri.x) + vertex_linear(sk, lin, tri.y) + vertex_linear(sk, lin, tri.z)) *
                        (1.0f / 3.0f);
    const std::vector<glm::vec3>& p0 = rig.neutral[fm.mesh];
    return glm::cross(m * (p0[tri.y] - p0[tri.x]), m * (p0[tri.z] - p0[tri.x]));
  }

  bool folds(const FoldMesh& fm, const std::vector<glm::vec3>& p, std::uint32_t t) const {
    const glm::uvec3 tri = fm.triangles[t];
    const glm::vec3 a = p[tri.x];
    return glm::dot(carried_normal(fm, t), glm::cross(p[tri.y] - a, p[tri.z] - a)) < 0.0f;
  }

  // Every folded triangle, skipping the cells that cannot fold (kFoldFreeBound;
  // cells with blended triangles whose joints differ are always checked).
  void find_folds(const MeshPositions& pos, const std::vector<float>& weights, std::vector<float>* cell_sum_of,
                  std::uint32_t slot, std::vector<FoldedTriangle>* out) const {
    const FoldMesh& fm = lim.meshes[slot];
    std::vector<float>& sum = *cell_sum_of;
    std::fill(sum.begin(), sum.end(), 0.0f);
    const size_t nf = std::min(weights.size(), fm.field_cell_offsets.size() - 1);
    for (size_t f = 0; f < nf; ++f) {
      const float w = std::abs(weights[f]);
      if (w == 0.0f) continue;
      for (std::uint32_t i = fm.field_cell_offsets[f]; i < fm.field_cell_offsets[f + 1]; ++i)
        sum[fm.field_cells[i]] += w * fm.field_cell_q[i];
    }
    std::array<bool, 1 << kNumJoints> mask_still{};
    for (int mask = 0; mask < (1 << kNumJoints); ++mask) {
      int first = -1;
      bool ok = true;
      for (int j = 0; j < kNumJoints; ++j)
        if (mask & (1 << j)) {
          if (first < 0) first = j;
          else ok = ok && same[first][j];
        }
      mask_still[mask] = ok;
    }
    const std::vector<glm::vec3>& p = pos[fm.mesh];
    const size_t cells = fm.cell_offsets.size() - 1;
    for (size_t c = 0; c < cells; ++c) {
      if (sum[c] < kFoldFreeBound && mask_still[fm.cell_blend_joints[c]]) continue;
      for (std::uint32_t i = fm.cell_offsets[c]; i < fm.cell_offsets[c + 1]; ++i) {
        const std::uint32_t t = fm.cell_triangles[i];
        if (folds(fm, p, t)) out->push_back({slot, t});
      }
    }
  }

  // Displacement of vertex v of fm's mesh per unit weight of field f (posed frame), 0 when f does not list v.
  glm::vec3 field_delta(const FoldMesh& fm, std::uint32_t f, std::uint32_t v) const {
    for (std::uint32_t i = fm.vertex_field_offsets[v]; i < fm.vertex_field_offsets[v + 1]; ++i)
      if (fm.vertex_fields[i] == f) {
        const FieldPart& part = rig.fields[f].parts[fm.part[f]];
        return vertex_linear(rig.skins[fm.mesh], lin, v) * part.deltas[fm.vertex_slots[i]];
      }
    return glm::vec3(0.0f);
  }
};

}  // namespace

double fold_min_edge(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles) {
  std::vector<float> edges;
  edges.reserve(3 * triangles.size());
  const size_t n = positions.size();
  for (const glm::uvec3& t : triangles) {
    if (t.x >= n || t.y >= n || t.z >= n) continue;
    edges.push_back(glm::length(positions[t.y] - positions[t.x]));
    edges.push_back(glm::length(positions[t.z] - positions[t.y]));
    edges.push_back(glm::length(positions[t.x] - positions[t.z]));
  }
  if (edges.empty()) return 0.0;
  std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
  return kFoldMinEdgeShare * edges[edges.size() / 2];
}

bool closes_opening(const Rig& rig, const glm::uvec3& t) {
  const std::vector<Region>& label = rig.regions.label;
  if (t.x >= label.size() || t.y >= label.size() || t.z >= label.size()) return false;
  bool has[7] = {};
  for (int k = 0; k < 3; ++k) has[static_cast<int>(label[t[k]])] = true;
  auto both = [&](Region a, Region b) { return has[static_cast<int>(a)] && has[static_cast<int>(b)]; };
  return both(Region::kUpperLip, Region::kLowerLip) || both(Region::kUpperLidL, Region::kLowerLidL) ||
         both(Region::kUpperLidR, Region::kLowerLidR);
}

bool fold_checked(const std::vector<glm::vec3>& p, const glm::uvec3& t, double min_edge) {
  const size_t n = p.size();
  if (t.x >= n || t.y >= n || t.z >= n) return false;
  const glm::vec3 n0 = glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]);
  if (!(glm::dot(n0, n0) > 0.0f)) return false;
  const double longest = std::max({glm::length(p[t.y] - p[t.x]), glm::length(p[t.z] - p[t.y]), glm::length(p[t.x] - p[t.z])});
  return longest >= min_edge;
}

namespace {

// The cells of a fold mesh and every field's bound per cell (FoldMesh comment).
void build_cells(const Rig& rig, FoldMesh* out) {
  FoldMesh& fm = *out;
  const std::vector<glm::vec3>& p0 = rig.neutral[fm.mesh];
  const size_t nt = fm.triangles.size(), nf = rig.fields.size();
  constexpr int kGrid = 8;
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  std::vector<glm::vec3> centroid(nt);
  for (size_t t = 0; t < nt; ++t) {
    const glm::uvec3 tri = fm.triangles[t];
    centroid[t] = (p0[tri.x] + p0[tri.y] + p0[tri.z]) / 3.0f;
    lo = glm::min(lo, centroid[t]);
    hi = glm::max(hi, centroid[t]);
  }
  const glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-20f));
  std::vector<int> raw_cell(nt);
  std::vector<int> compact(kGrid * kGrid * kGrid, -1);
  int cells = 0;
  for (size_t t = 0; t < nt; ++t) {
    const glm::ivec3 g = glm::clamp(glm::ivec3((centroid[t] - lo) / extent * float(kGrid)), 0, kGrid - 1);
    const int r = (g.z * kGrid + g.y) * kGrid + g.x;
    if (compact[r] < 0) compact[r] = cells++;
    raw_cell[t] = compact[r];
  }
  fm.cell_offsets.assign(cells + 1, 0);
  fm.cell_blend_joints.assign(cells, 0);
  for (size_t t = 0; t < nt; ++t) ++fm.cell_offsets[raw_cell[t] + 1];
  for (int c = 0; c < cells; ++c) fm.cell_offsets[c + 1] += fm.cell_offsets[c];
  fm.cell_triangles.resize(nt);
  {
    std::vector<std::uint32_t> at(fm.cell_offsets.begin(), fm.cell_offsets.end() - 1);
    for (size_t t = 0; t < nt; ++t) fm.cell_triangles[at[raw_cell[t]]++] = static_cast<std::uint32_t>(t);
  }
  const MeshSkin& sk = rig.skins[fm.mesh];
  for (size_t t = 0; t < nt; ++t) {
    if (fm.joint[t] >= 0) continue;
    std::uint8_t bits = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = fm.triangles[t][k];
      if (sk.single_joint >= 0) {
        bits |= static_cast<std::uint8_t>(1u << sk.single_joint);
        continue;
      }
      const SkinInfluence& in = sk.influences[v];
      for (int q = 0; q < 4; ++q)
        if (in.weight[q] != 0.0f) bits |= static_cast<std::uint8_t>(1u << in.joint[q]);
    }
    fm.cell_blend_joints[raw_cell[t]] |= bits;
  }
  // Per field: q of each triangle it moves, the largest per cell.
  std::vector<float> height(nt);
  for (size_t t = 0; t < nt; ++t) {
    const glm::uvec3 tri = fm.triangles[t];
    const float longest = std::max({glm::length(p0[tri.y] - p0[tri.x]), glm::length(p0[tri.z] - p0[tri.y]),
                                    glm::length(p0[tri.x] - p0[tri.z])});
    height[t] = glm::length(fm.neutral_normal[t]) / longest;
  }
  std::vector<glm::vec3> dense(p0.size(), glm::vec3(0.0f));
  std::vector<std::uint32_t> stamp(nt, 0);
  std::vector<float> cell_q(cells, 0.0f);
  std::vector<std::uint32_t> touched;
  fm.field_cell_offsets.assign(nf + 1, 0);
  for (size_t f = 0; f < nf; ++f) {
    fm.field_cell_offsets[f + 1] = fm.field_cell_offsets[f];
    if (fm.part[f] < 0) continue;
    const FieldPart& part = rig.fields[f].parts[fm.part[f]];
    for (size_t k = 0; k < part.vertices.size(); ++k) dense[part.vertices[k]] = part.deltas[k];
    touched.clear();
    for (std::uint32_t v : part.vertices)
      for (std::uint32_t i = fm.vertex_triangle_offsets[v]; i < fm.vertex_triangle_offsets[v + 1]; ++i) {
        const std::uint32_t t = fm.vertex_triangles[i];
        if (stamp[t] == f + 1) continue;
        stamp[t] = static_cast<std::uint32_t>(f + 1);
        const glm::uvec3 tri = fm.triangles[t];
        const float q = std::max(glm::length(dense[tri.y] - dense[tri.x]), glm::length(dense[tri.z] - dense[tri.x])) /
                        height[t];
        const int c = raw_cell[t];
        if (cell_q[c] == 0.0f) touched.push_back(static_cast<std::uint32_t>(c));
        // Rounding margin: q is a bound, keep it from rounding down to 0.
        cell_q[c] = std::max(cell_q[c], q * 1.001f + 1e-12f);
      }
    for (std::uint32_t c : touched) {
      fm.field_cells.push_back(c);
      fm.field_cell_q.push_back(cell_q[c]);
      cell_q[c] = 0.0f;
    }
    fm.field_cell_offsets[f + 1] = static_cast<std::uint32_t>(fm.field_cells.size());
    for (std::uint32_t v : part.vertices) dense[v] = glm::vec3(0.0f);
  }
  fm.cell_sum.assign(cells, 0.0f);
}

FoldMesh make_fold_mesh(const Rig& rig, int mesh) {
  FoldMesh fm;
  fm.mesh = mesh;
  const size_t nf = rig.fields.size();
  fm.part.assign(nf, -1);
  const std::vector<glm::vec3>& p0 = rig.neutral[mesh];
  const MeshSkin& sk = rig.skins[mesh];
  auto single = [&](std::uint32_t v) -> int {  // the joint carrying v alone, or -1
    if (sk.single_joint >= 0) return sk.single_joint;
    const SkinInfluence& in = sk.influences[v];
    for (int k = 0; k < 4; ++k)
      if (in.weight[k] == 1.0f) return in.joint[k];
    return -1;
  };
  const std::vector<glm::uvec3>& tris = rig.triangles[mesh];
  const double min_edge = fold_min_edge(p0, tris);
  std::vector<char> field_vertex(p0.size(), 0);
  for (const DisplacementField& f : rig.fields)
    for (const FieldPart& part : f.parts)
      if (part.mesh == mesh)
        for (std::uint32_t v : part.vertices)
          if (v < field_vertex.size()) field_vertex[v] = 1;
  for (const glm::uvec3& t : tris) {
    if (!fold_checked(p0, t, min_edge) || (mesh == rig.skin_mesh && closes_opening(rig, t))) continue;
    const int a0 = single(t.x);
    const bool rigid = a0 >= 0 && a0 == single(t.y) && a0 == single(t.z);
    if (rigid && !field_vertex[t.x] && !field_vertex[t.y] && !field_vertex[t.z]) continue;  // cannot fold
    fm.triangles.push_back(t);
    fm.neutral_normal.push_back(glm::cross(p0[t.y] - p0[t.x], p0[t.z] - p0[t.x]));
    const int a = single(t.x), b = single(t.y), c = single(t.z);
    const bool one = a >= 0 && a == b && a == c;
    fm.joint.push_back(static_cast<std::int8_t>(one ? a : -1));
    // Mean weight per joint over the three vertices; two joints at most -> the blend path.
    std::array<float, kNumJoints> mean{};
    for (int k = 0; k < 3; ++k) {
      if (sk.single_joint >= 0) {
        mean[sk.single_joint] += 1.0f / 3.0f;
        continue;
      }
      const SkinInfluence& in = sk.influences[t[k]];
      for (int q = 0; q < 4; ++q)
        if (in.weight[q] != 0.0f) mean[in.joint[q]] += in.weight[q] / 3.0f;
    }
    int j0 = -1, j1 = -1, used = 0;
    for (int q = 0; q < kNumJoints; ++q)
      if (mean[q] != 0.0f) {
        (j0 < 0 ? j0 : j1) = q;
        ++used;
      }
    if (one || used > 2 || j0 < 0) j0 = j1 = -1;
    if (j0 >= 0 && j1 < 0) j1 = j0;
    fm.blend_j0.push_back(static_cast<std::int8_t>(j0));
    fm.blend_j1.push_back(static_cast<std::int8_t>(j1));
    fm.blend_w.push_back(j1 >= 0 && j1 != j0 ? mean[j1] / (mean[j0] + mean[j1]) : 0.0f);
  }
  // Vertex -> checked triangles, CSR.
  const size_t nv = p0.size();
  fm.vertex_triangle_offsets.assign(nv + 1, 0);
  for (const glm::uvec3& t : fm.triangles)
    for (int k = 0; k < 3; ++k) ++fm.vertex_triangle_offsets[t[k] + 1];
  for (size_t v = 0; v < nv; ++v) fm.vertex_triangle_offsets[v + 1] += fm.vertex_triangle_offsets[v];
  fm.vertex_triangles.resize(fm.vertex_triangle_offsets[nv]);
  {
    std::vector<std::uint32_t> at(fm.vertex_triangle_offsets.begin(), fm.vertex_triangle_offsets.end() - 1);
    for (std::uint32_t i = 0; i < fm.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) fm.vertex_triangles[at[fm.triangles[i][k]]++] = i;
  }
  fm.affected.assign(fm.triangles.size(), 0);
  // Vertex -> (field, slot), CSR.
  fm.vertex_field_offsets.assign(nv + 1, 0);
  for (size_t f = 0; f < nf; ++f) {
    const auto& parts = rig.fields[f].parts;
    for (size_t p = 0; p < parts.size(); ++p) {
      if (parts[p].mesh != mesh) continue;
      fm.part[f] = static_cast<int>(p);
      for (std::uint32_t v : parts[p].vertices)
        if (v < nv) ++fm.vertex_field_offsets[v + 1];
      break;
    }
  }
  for (size_t v = 0; v < nv; ++v) fm.vertex_field_offsets[v + 1] += fm.vertex_field_offsets[v];
  fm.vertex_fields.resize(fm.vertex_field_offsets[nv]);
  fm.vertex_slots.resize(fm.vertex_field_offsets[nv]);
  std::vector<std::uint32_t> fill(fm.vertex_field_offsets.begin(), fm.vertex_field_offsets.end() - 1);
  for (size_t f = 0; f < nf; ++f) {
    if (fm.part[f] < 0) continue;
    const FieldPart& part = rig.fields[f].parts[fm.part[f]];
    for (size_t k = 0; k < part.vertices.size(); ++k) {
      const std::uint32_t v = part.vertices[k];
      if (v >= nv) continue;
      fm.vertex_fields[fill[v]] = static_cast<std::uint32_t>(f);
      fm.vertex_slots[fill[v]] = static_cast<std::uint32_t>(k);
      ++fill[v];
    }
  }
  build_cells(rig, &fm);
  return fm;
}

}  // namespace

FoldLimiter make_fold_limiter(const Rig& rig) {
  FoldLimiter lim;
  const size_t nf = rig.fields.size();
  lim.scale.assign(nf, 1.0f);
  lim.mark.assign(nf, 0);
  lim.limited.reserve(nf);
  lim.step.reserve(nf);
  if (rig.triangles.size() != rig.neutral.size()) return lim;
  // The skin first, then every other mesh some field moves.
  std::vector<char> moved(rig.neutral.size(), 0);
  for (const DisplacementField& f : rig.fields)
    for (const FieldPart& p : f.parts)
      if (p.mesh >= 0 && static_cast<size_t>(p.mesh) < moved.size()) moved[p.mesh] = 1;
  if (rig.skin_mesh >= 0) moved[rig.skin_mesh] = 2;
  size_t total = 0;
  for (int pass : {2, 1})
    for (size_t m = 0; m < moved.size(); ++m)
      if (moved[m] == pass) {
        lim.meshes.push_back(make_fold_mesh(rig, static_cast<int>(m)));
        total += lim.meshes.back().triangles.size();
      }
  lim.folded.reserve(total);
  lim.recheck.reserve(total);
  return lim;
}

// Based on: the fold test of count_flipped_skinned (fba/fap_fidelity.h); the
// blame of a field is the sign of d(N0'·N1)/dW at the folded triangle (W its
// applied weight): it folds the triangle when W · d(N0'·N1)/dW < 0.
namespace {
void find_all_folds(const Frame& fr, FoldLimiter& lim, const MeshPositions& pos, const std::vector<float>& weights) {
  lim.folded.clear();
  for (std::uint32_t slot = 0; slot < lim.meshes.size(); ++slot)
    fr.find_folds(pos, weights, &lim.meshes[slot].cell_sum, slot, &lim.folded);
}
}  // namespace

FoldReport limit_folds(const Rig& rig, FoldLimiter* limiter, Pose* pose, MeshPositions* positions) {
  FoldReport report;
  FoldLimiter& lim = *limiter;
  if (lim.meshes.empty()) return report;
  Frame fr{rig, lim, {}, {}, {}};  // lim.meshes' scratch is written through `limiter` only
  fr.set_joints(*pose);
  find_all_folds(fr, lim, *positions, pose->weights);
  report.folded = static_cast<int>(lim.folded.size());
  if (lim.folded.empty()) return report;

  const float* w = pose->weights.data();
  const size_t nw = std::min(pose->weights.size(), rig.fields.size());
  for (int step = 0; step < kMaxSteps && !lim.folded.empty(); ++step) {
    // Blame: the fields whose growth folds a folded triangle further.
    lim.step.clear();
    for (const FoldedTriangle& ft : lim.folded) {
      const FoldMesh& fm = lim.meshes[ft.slot];
      const std::vector<glm::vec3>& p = (*positions)[fm.mesh];
      const glm::uvec3 tri = fm.triangles[ft.triangle];
      const glm::vec3 n0 = fr.carried_normal(fm, ft.triangle);
      const glm::vec3 e1 = p[tri.y] - p[tri.x], e2 = p[tri.z] - p[tri.x];
      for (std::uint32_t u : {tri.x, tri.y, tri.z})
        for (std::uint32_t i = fm.vertex_field_offsets[u]; i < fm.vertex_field_offsets[u + 1]; ++i) {
          const std::uint32_t f = fm.vertex_fields[i];
          if (f >= nw || (lim.mark[f] & 1)) continue;
          const float applied = w[f] * lim.scale[f];
          if (applied == 0.0f) continue;
          const glm::vec3 da = fr.field_delta(fm, f, tri.x), db = fr.field_delta(fm, f, tri.y),
                          dc = fr.field_delta(fm, f, tri.z);
          const glm::vec3 dn = glm::cross(db - da, e2) + glm::cross(e1, dc - da);
          if (applied * glm::dot(n0, dn) < 0.0f) {
            lim.mark[f] |= 1;
            lim.step.push_back(f);
          }
        }
    }
    if (lim.step.empty()) break;  // the joints fold it, not the fields
    // Scale the blamed fields back and update every mesh they move.
    for (std::uint32_t f : lim.step) {
      lim.mark[f] &= static_cast<std::uint8_t>(~1u);
      const float next = step == kMaxSteps - 1 ? 0.0f : lim.scale[f] * kStep;
      const float dw = w[f] * (next - lim.scale[f]);
      lim.scale[f] = next;
      if (!(lim.mark[f] & 2)) {
        lim.mark[f] |= 2;
        lim.limited.push_back(f);
      }
      for (const FieldPart& part : rig.fields[f].parts) {
        const MeshSkin& sk = rig.skins[part.mesh];
        std::vector<glm::vec3>& pm = (*positions)[part.mesh];
        for (size_t k = 0; k < part.vertices.size(); ++k) {
          const std::uint32_t v = part.vertices[k];
          pm[v] += dw * (vertex_linear(sk, fr.lin, v) * part.deltas[k]);
        }
      }
    }
    // Re-check only the triangles the scaled fields move; the others keep their state.
    lim.recheck.clear();
    for (std::uint32_t f : lim.step)
      for (std::uint32_t slot = 0; slot < lim.meshes.size(); ++slot) {
        FoldMesh& fm = lim.meshes[slot];
        if (fm.part[f] < 0) continue;
        for (std::uint32_t v : rig.fields[f].parts[fm.part[f]].vertices)
          for (std::uint32_t i = fm.vertex_triangle_offsets[v]; i < fm.vertex_triangle_offsets[v + 1]; ++i) {
            const std::uint32_t t = fm.vertex_triangles[i];
            if (fm.affected[t]) continue;
            fm.affected[t] = 1;
            lim.recheck.push_back({slot, t});
          }
      }
    size_t kept = 0;
    for (const FoldedTriangle& ft : lim.folded)
      if (!lim.meshes[ft.slot].affected[ft.triangle]) lim.folded[kept++] = ft;
    lim.folded.resize(kept);
    for (const FoldedTriangle& ft : lim.recheck) {
      FoldMesh& fm = lim.meshes[ft.slot];
      fm.affected[ft.triangle] = 0;
      if (fr.folds(fm, (*positions)[fm.mesh], ft.triangle)) lim.folded.push_back(ft);
    }
  }
  report.fields_limited = static_cast<int>(lim.limited.size());
  for (std::uint32_t f : lim.limited) {
    report.min_scale = std::min(report.min_scale, lim.scale[f]);
    pose->weights[f] *= lim.scale[f];
    lim.scale[f] = 1.0f;
    lim.mark[f] = 0;
  }
  lim.limited.clear();
  // What the fields cannot undo, the jaw's skin blending folds (a jaw shifted
  // or thrust far past the upper lip): scale the jaw's motion back likewise.
  const JointPose jaw = pose->joints[kJointJaw];
  const bool jaw_moves = jaw.translation != glm::vec3(0.0f) || jaw.rotation != glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  for (int step = 0; step < kMaxSteps && !lim.folded.empty() && jaw_moves; ++step) {
    report.jaw_scale = step == kMaxSteps - 1 ? 0.0f : report.jaw_scale * kStep;
    pose->joints[kJointJaw].rotation = glm::slerp(glm::quat(1.0f, 0.0f, 0.0f, 0.0f), jaw.rotation, report.jaw_scale);
    pose->joints[kJointJaw].translation = jaw.translation * report.jaw_scale;
    evaluate(rig, *pose, positions);
    fr.set_joints(*pose);
    find_all_folds(fr, lim, *positions, pose->weights);
  }
  report.remaining = static_cast<int>(lim.folded.size());
  return report;
}

}  // namespace fba
