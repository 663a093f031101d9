#include "fba/rig/fold_limiter.h"

#include <algorithm>
#include <cmath>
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

float frobenius(const glm::mat3& m) {
  float s = 0.0f;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) s += m[c][r] * m[c][r];
  return std::sqrt(s);
}

struct Frame {
  const Rig& rig;
  FoldJoints joints;
  std::array<glm::mat3, kNumJoints> lin;
  // Per skin class 4·j0 + j1: the mean matrix's base M_j0 and step M_j1 − M_j0
  // (linear parts), and whether it blends (the whole transforms differ: a jaw
  // shifted without turning has head's linear part but still deforms the
  // triangles blended between them).
  std::array<glm::mat3, 16> class_base, class_step;
  std::array<bool, 16> class_blend;

  explicit Frame(const Rig& r) : rig(r) {}

  void set_joints(const Pose& pose) {
    const std::array<glm::mat4, kNumJoints> mats = joint_matrices(rig, pose);
    joints = make_fold_joints(mats);
    lin = joint_linear_parts(mats);
    for (int a = 0; a < kNumJoints; ++a)
      for (int b = 0; b < kNumJoints; ++b) {
        const int c = 4 * a + b;
        class_base[c] = lin[a];
        class_step[c] = lin[b] - lin[a];
        class_blend[c] = !(mats[a] == mats[b]);
      }
  }

  // The neutral normal as the skinning carries it (count_flipped_skinned's N0').
  glm::vec3 carried_normal(const FoldMesh& fm, std::uint32_t t) const {
    const std::uint8_t c = fm.skin_class[t];
    const glm::vec3 n = fm.neutral_normal[t];
    if (c < kFoldClassGeneral) {
      if (!class_blend[c]) return class_base[c] * n;
      // cross(M a, M b) = cof(M) (a × b), cof(M) = [c1 × c2, c2 × c0, c0 × c1] for M = [c0 c1 c2].
      const glm::mat3 m = class_base[c] + fm.blend_w[t] * class_step[c];
      return n.x * glm::cross(m[1], m[2]) + n.y * glm::cross(m[2], m[0]) + n.z * glm::cross(m[0], m[1]);
    }
    return skinned_rest_normal(rig, lin, fm.mesh, fm.triangles[t]);
  }

  bool folds(const FoldMesh& fm, const std::vector<glm::vec3>& p, std::uint32_t t) const {
    const glm::uvec3 tri = fm.triangles[t];
    return triangle_folds(carried_normal(fm, t), p[tri.x], p[tri.y], p[tri.z]);
  }

  // Every folded triangle of one mesh, skipping the cells the bound clears
  // (fold_cell_q < kFoldFreeBound).
  void find_folds(const MeshPositions& pos, const std::vector<float>& weights, FoldMesh* mesh, std::uint32_t slot,
                  std::vector<FoldedTriangle>* out) const {
    FoldMesh& fm = *mesh;
    std::vector<glm::vec2>& sum = fm.cell_sum;
    std::fill(sum.begin(), sum.end(), glm::vec2(0.0f));
    const size_t nf = std::min(weights.size(), fm.field_cell_offsets.size() - 1);
    for (size_t f = 0; f < nf; ++f) {
      const float w = std::abs(weights[f]);
      if (w == 0.0f) continue;
      const FoldFieldCell* fc = fm.field_cells.data();
      for (std::uint32_t i = fm.field_cell_offsets[f]; i < fm.field_cell_offsets[f + 1]; ++i)
        sum[fc[i].cell] += w * glm::vec2(fc[i].q, fc[i].m);
    }
    // The triangles of the cells the bound does not clear, bucketed by skin class.
    FoldScratch& sc = fm.scratch;
    std::copy(sc.class_offsets.begin(), sc.class_offsets.end() - 1, sc.class_fill.begin());
    const size_t cells = fm.cells.size();
    for (size_t c = 0; c < cells; ++c) {
      const FoldCell& cell = fm.cells[c];
      // Checking a cell is always safe: the bound only saves work, so it is
      // not evaluated where the field sum alone reaches the threshold.
      if (sum[c].x < kFoldFreeBound) {
        const float q = !cell.blended && !cell.always ? cell.rigid_scale * joints.rigid[cell.ref] * sum[c].x
                                                      : fold_cell_q(cell, joints, sum[c].x, sum[c].y);
        sc.cell_checked[c] = q >= kFoldFreeBound;
        if (q < kFoldFreeBound) continue;
      } else {
        sc.cell_checked[c] = 1;
      }
      for (std::uint32_t t = fm.cell_offsets[c]; t < fm.cell_offsets[c + 1]; ++t) sc.todo[sc.class_fill[fm.class_slot[t]]++] = t;
    }
    test_buckets(pos, fm, slot, out);
  }

  // The fold test of the triangles in fm's buckets (scratch.todo), appended to *out.
  void test_buckets(const MeshPositions& pos, FoldMesh& fm, std::uint32_t slot, std::vector<FoldedTriangle>* out) const {
    FoldScratch& sc = fm.scratch;
    const glm::vec3* p = pos[fm.mesh].data();
    for (size_t k = 0; k < sc.classes.size(); ++k) {
      const std::uint32_t* todo = sc.todo.data() + sc.class_offsets[k];
      const int n = static_cast<int>(sc.class_fill[k] - sc.class_offsets[k]);
      if (n == 0) continue;
      const std::uint8_t cls = sc.classes[k];
      if (cls >= kFoldClassGeneral) {
        for (int i = 0; i < n; ++i)
          if (folds(fm, pos[fm.mesh], todo[i])) out->push_back({slot, todo[i]});
        continue;
      }
      // Gather (edges, rest normal, blend weight), then the test in plain
      // float arrays (vectorised), in glm's operation order: the same bits.
      float* __restrict ax = sc.e1x.data();
      float* __restrict ay = sc.e1y.data();
      float* __restrict az = sc.e1z.data();
      float* __restrict bx = sc.e2x.data();
      float* __restrict by = sc.e2y.data();
      float* __restrict bz = sc.e2z.data();
      float* __restrict nx = sc.nx.data();
      float* __restrict ny = sc.ny.data();
      float* __restrict nz = sc.nz.data();
      float* __restrict wt = sc.w.data();
      float* __restrict d = sc.d.data();
      for (int i = 0; i < n; ++i) {
        const std::uint32_t t = todo[i];
        const glm::uvec3 tri = fm.triangles[t];
        const glm::vec3 a = p[tri.x], e1 = p[tri.y] - a, e2 = p[tri.z] - a;
        const glm::vec3 n0 = fm.neutral_normal[t];
        ax[i] = e1.x, ay[i] = e1.y, az[i] = e1.z;
        bx[i] = e2.x, by[i] = e2.y, bz[i] = e2.z;
        nx[i] = n0.x, ny[i] = n0.y, nz[i] = n0.z;
        wt[i] = fm.blend_w[t];
      }
      const glm::mat3 b = class_base[cls];
      if (!class_blend[cls]) {
        // carried = B·n0
        const float b00 = b[0][0], b01 = b[0][1], b02 = b[0][2], b10 = b[1][0], b11 = b[1][1], b12 = b[1][2],
                    b20 = b[2][0], b21 = b[2][1], b22 = b[2][2];
        for (int i = 0; i < n; ++i) {
          const float cx = b00 * nx[i] + b10 * ny[i] + b20 * nz[i];
          const float cy = b01 * nx[i] + b11 * ny[i] + b21 * nz[i];
          const float cz = b02 * nx[i] + b12 * ny[i] + b22 * nz[i];
          const float ux = ay[i] * bz[i] - by[i] * az[i], uy = az[i] * bx[i] - bz[i] * ax[i],
                      uz = ax[i] * by[i] - bx[i] * ay[i];
          d[i] = (cx * ux + cy * uy) + cz * uz;
        }
      } else {
        // carried = cof(B + w·S)·n0 = n0.x (m1 × m2) + n0.y (m2 × m0) + n0.z (m0 × m1)
        const glm::mat3 st = class_step[cls];
        const float b00 = b[0][0], b01 = b[0][1], b02 = b[0][2], b10 = b[1][0], b11 = b[1][1], b12 = b[1][2],
                    b20 = b[2][0], b21 = b[2][1], b22 = b[2][2];
        const float s00 = st[0][0], s01 = st[0][1], s02 = st[0][2], s10 = st[1][0], s11 = st[1][1], s12 = st[1][2],
                    s20 = st[2][0], s21 = st[2][1], s22 = st[2][2];
        for (int i = 0; i < n; ++i) {
          const float w = wt[i];
          const float m00 = b00 + w * s00, m01 = b01 + w * s01, m02 = b02 + w * s02;
          const float m10 = b10 + w * s10, m11 = b11 + w * s11, m12 = b12 + w * s12;
          const float m20 = b20 + w * s20, m21 = b21 + w * s21, m22 = b22 + w * s22;
          // m1 × m2, m2 × m0, m0 × m1 (glm::cross order)
          const float k0x = m11 * m22 - m21 * m12, k0y = m12 * m20 - m22 * m10, k0z = m10 * m21 - m20 * m11;
          const float k1x = m21 * m02 - m01 * m22, k1y = m22 * m00 - m02 * m20, k1z = m20 * m01 - m00 * m21;
          const float k2x = m01 * m12 - m11 * m02, k2y = m02 * m10 - m12 * m00, k2z = m00 * m11 - m10 * m01;
          const float cx = (nx[i] * k0x + ny[i] * k1x) + nz[i] * k2x;
          const float cy = (nx[i] * k0y + ny[i] * k1y) + nz[i] * k2y;
          const float cz = (nx[i] * k0z + ny[i] * k1z) + nz[i] * k2z;
          const float ux = ay[i] * bz[i] - by[i] * az[i], uy = az[i] * bx[i] - bz[i] * ax[i],
                      uz = ax[i] * by[i] - bx[i] * ay[i];
          d[i] = (cx * ux + cy * uy) + cz * uz;
        }
      }
      for (int i = 0; i < n; ++i)
        if (d[i] < 0.0f) out->push_back({slot, todo[i]});
    }
  }

  // Displacement of vertex v of fm's mesh per unit weight of field f (posed frame), 0 when f does not list v.
  glm::vec3 field_delta(const FoldMesh& fm, std::uint32_t f, std::uint32_t v) const {
    for (std::uint32_t i = fm.vertex_field_offsets[v]; i < fm.vertex_field_offsets[v + 1]; ++i)
      if (fm.vertex_fields[i] == f) {
        const FieldPart& part = rig.fields[f].parts[fm.part[f]];
        return skinned_linear(rig.skins[fm.mesh], lin, v) * part.deltas[fm.vertex_slots[i]];
      }
    return glm::vec3(0.0f);
  }
};

}  // namespace

namespace {

// Rounding margin of the build-time factors: they are bounds, keep them from rounding down.
float up(float x) { return x * 1.001f + 1e-12f; }

}  // namespace

FoldCell make_fold_cell(const FoldTriangleSkin* tris, std::size_t n) {
  FoldCell cell;
  if (n == 0) {
    cell.always = true;
    return cell;
  }
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (size_t t = 0; t < n; ++t)
    for (const glm::vec3& p : tris[t].p) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  cell.centre = 0.5f * (lo + hi);
  cell.sum_lo = std::numeric_limits<float>::max();
  cell.sum_hi = 0.0f;
  for (size_t t = 0; t < n; ++t) {
    const FoldTriangleSkin& tr = tris[t];
    for (const glm::vec3& p : tr.p) cell.radius = std::max(cell.radius, up(glm::length(p - cell.centre)));
    const glm::vec3 n0 = glm::cross(tr.p[1] - tr.p[0], tr.p[2] - tr.p[0]);
    const float longest = std::max({glm::length(tr.p[1] - tr.p[0]), glm::length(tr.p[2] - tr.p[1]),
                                    glm::length(tr.p[0] - tr.p[2])});
    const float h = glm::length(n0) / longest;
    if (!(h > 0.0f) || !std::isfinite(h)) {
      cell.always = true;
      continue;
    }
    // Weight sums and means in double: weights of exactly one joint give s̄ = 1 exactly.
    std::array<double, 3> s{};
    std::array<double, kNumJoints> mean{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < kNumJoints; ++j) {
        const float w = tr.w[i][j];
        if (!(w >= 0.0f)) cell.always = true;
        s[i] += w;
        mean[j] += w;
      }
    double sbar = 0.0;
    for (int j = 0; j < kNumJoints; ++j) sbar += (mean[j] /= 3.0);
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(s[i] - 1.0) <= 1e-3)) cell.always = true;
    const float sf = static_cast<float>(sbar);
    cell.sum_lo = std::min(cell.sum_lo, sbar == 1.0 ? 1.0f : sf / 1.001f);
    cell.sum_hi = std::max(cell.sum_hi, sbar == 1.0 ? 1.0f : up(sf));
    double dev = 0.0;
    for (int i = 0; i < 3; ++i) dev = std::max(dev, std::abs(s[i] - sbar));
    if (dev > 0.0) cell.sum_dev = std::max(cell.sum_dev, up(static_cast<float>(dev) / h));
    for (int j = 0; j < kNumJoints; ++j) {
      const float g = std::max(std::abs(tr.w[1][j] - tr.w[0][j]), std::abs(tr.w[2][j] - tr.w[0][j]));
      const float b = static_cast<float>(std::abs(tr.w[0][j] - mean[j]));
      if (g > 0.0f) cell.grad[j] = std::max(cell.grad[j], up(g / h));
      if (b > 0.0f) {
        cell.base[j] = std::max(cell.base[j], up(b));
        cell.base_aspect[j] = std::max(cell.base_aspect[j], up(b * longest / h));
      }
      if (mean[j] > 0.0) cell.mean[j] = std::max(cell.mean[j], up(static_cast<float>(mean[j])));
    }
  }
  if (cell.sum_lo > cell.sum_hi) cell.sum_lo = cell.sum_hi = 1.0f;  // every triangle degenerate (always)
  cell.rigid_scale = cell.sum_hi / cell.sum_lo;
  cell.rigid_scale *= cell.rigid_scale;
  cell.centre_norm = up(glm::length(cell.centre));
  int ref = 0;
  for (int j = 1; j < kNumJoints; ++j)
    if (cell.mean[j] > cell.mean[ref]) ref = j;
  cell.ref = static_cast<std::int8_t>(ref);
  cell.blended = cell.sum_dev > 0.0f;
  int others = 0;
  for (int j = 0; j < kNumJoints; ++j)
    if (j != ref && (cell.grad[j] > 0.0f || cell.base[j] > 0.0f || cell.mean[j] > 0.0f)) {
      cell.blended = true;
      cell.other = static_cast<std::int8_t>(j);
      ++others;
    }
  if (others != 1) cell.other = -1;
  return cell;
}

FoldJoints make_fold_joints(const std::array<glm::mat4, kNumJoints>& m) {
  FoldJoints fj;
  fj.m = m;
  std::array<glm::mat3, kNumJoints> lin;
  fj.sigma = 1.0f;
  for (int j = 0; j < kNumJoints; ++j) {
    lin[j] = glm::mat3(m[j]);
    fj.eps[j] = frobenius(glm::transpose(lin[j]) * lin[j] - glm::mat3(1.0f));
    if (fj.eps[j] > 0.0f) fj.eps[j] = up(fj.eps[j]);
    fj.sigma_lo[j] = fj.eps[j] < 1.0f ? std::sqrt(1.0f - fj.eps[j]) : 0.0f;
    fj.sigma = std::max(fj.sigma, fj.eps[j] > 0.0f ? up(std::sqrt(1.0f + fj.eps[j])) : 1.0f);
    fj.shift[j] = glm::length(glm::vec3(m[j][3]));
    if (fj.shift[j] > 0.0f) fj.shift[j] = up(fj.shift[j]);
  }
  for (int k = 0; k < kNumJoints; ++k) {
    const float r = fj.sigma_lo[k] > 0.0f ? fj.sigma / fj.sigma_lo[k] : std::numeric_limits<float>::infinity();
    fj.rigid[k] = r == 1.0f ? 1.0f : up(r * r);
    for (int j = 0; j < kNumJoints; ++j) {
      const float l = j == k ? 0.0f : frobenius(lin[j] - lin[k]);
      fj.lambda[j][k] = l > 0.0f ? up(l) : 0.0f;
      fj.apart_m[j][k] = m[j] - m[k];
      if (j != k && !(m[j] == m[k])) fj.apart[k] = true;
    }
  }
  return fj;
}

float fold_cell_q(const FoldCell& cell, const FoldJoints& joints, float s_q, float s_m) {
  constexpr float kUnbounded = std::numeric_limits<float>::infinity();
  if (cell.always) return kUnbounded;
  const int k = cell.ref;
  if (!cell.blended) return cell.rigid_scale * joints.rigid[k] * s_q;  // κ σ⁺ S_q, one joint K
  const float sigma_plus = cell.sum_hi * joints.sigma;
  float sigma_minus = cell.sum_lo * joints.sigma_lo[k];
  const bool apart = joints.apart[k];
  // One other joint (the head/jaw blend): its term alone; else every joint's.
  const int j_lo = cell.other >= 0 ? cell.other : 0, j_hi = cell.other >= 0 ? cell.other + 1 : kNumJoints;
  if (apart)
    for (int j = j_lo; j < j_hi; ++j)
      if (j != k) sigma_minus -= cell.mean[j] * joints.lambda[j][k];
  if (!(sigma_minus > 0.0f)) return kUnbounded;
  const float reach = cell.radius + s_m;
  float q = sigma_plus * s_q;
  if (apart) {
    for (int j = j_lo; j < j_hi; ++j) {
      if (j == k || (cell.grad[j] == 0.0f && cell.base[j] == 0.0f)) continue;
      const float lambda = joints.lambda[j][k];
      float alpha = 0.0f;  // |A_j c| = |(M_j − M_K) c|
      if (cell.grad[j] > 0.0f) {
        const glm::mat4& d = joints.apart_m[j][k];
        alpha = up(glm::length(glm::vec3(d[0]) * cell.centre.x + glm::vec3(d[1]) * cell.centre.y +
                               glm::vec3(d[2]) * cell.centre.z + glm::vec3(d[3])));
      }
      q += lambda * (cell.grad[j] * reach + cell.base_aspect[j] + cell.base[j] * s_q) + cell.grad[j] * alpha;
    }
  }
  // |M_K c| ≤ σ̂ |c| + |t_K|.
  if (cell.sum_dev > 0.0f)
    q += 2.0f * cell.sum_dev * (joints.sigma * (reach + cell.centre_norm) + joints.shift[k]);
  return sigma_plus * q / (sigma_minus * sigma_minus);
}

namespace {

// Joint weights of vertex v (dense, per joint).
std::array<float, kNumJoints> vertex_weights(const MeshSkin& sk, std::uint32_t v) {
  std::array<float, kNumJoints> w{};
  if (sk.single_joint >= 0) {
    w[sk.single_joint] = 1.0f;
    return w;
  }
  const SkinInfluence& in = sk.influences[v];
  for (int q = 0; q < 4; ++q)
    if (in.weight[q] != 0.0f) w[in.joint[q]] += in.weight[q];
  return w;
}

// The cells of a fold mesh (its triangles already ordered by cell) and every
// field's factors per cell (the bound in the header).
void build_cells(const Rig& rig, const std::vector<int>& triangle_cell, FoldMesh* out) {
  FoldMesh& fm = *out;
  const std::vector<glm::vec3>& p0 = rig.neutral[fm.mesh];
  const MeshSkin& sk = rig.skins[fm.mesh];
  const size_t nt = fm.triangles.size(), nf = rig.fields.size();
  const int cells = static_cast<int>(fm.cell_offsets.size()) - 1;
  std::vector<FoldTriangleSkin> skin(nt);
  for (size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i) {
      skin[t].p[i] = p0[fm.triangles[t][i]];
      skin[t].w[i] = vertex_weights(sk, fm.triangles[t][i]);
    }
  fm.cells.resize(cells);
  for (int c = 0; c < cells; ++c)
    fm.cells[c] = make_fold_cell(skin.data() + fm.cell_offsets[c], fm.cell_offsets[c + 1] - fm.cell_offsets[c]);
  // Per field: q_f and m_f of each triangle it moves, the largest per cell.
  std::vector<float> height(nt);
  for (size_t t = 0; t < nt; ++t) {
    const glm::uvec3 tri = fm.triangles[t];
    const float longest = std::max({glm::length(p0[tri.y] - p0[tri.x]), glm::length(p0[tri.z] - p0[tri.y]),
                                    glm::length(p0[tri.x] - p0[tri.z])});
    height[t] = glm::length(fm.neutral_normal[t]) / longest;
  }
  std::vector<glm::vec3> dense(p0.size(), glm::vec3(0.0f));
  std::vector<std::uint32_t> stamp(nt, 0);
  std::vector<glm::vec2> cell_qm(cells, glm::vec2(0.0f));
  std::vector<std::uint32_t> touched;
  fm.field_cell_offsets.assign(nf + 1, 0);
  fm.field_triangle_offsets.assign(nf + 1, 0);
  for (size_t f = 0; f < nf; ++f) {
    fm.field_cell_offsets[f + 1] = fm.field_cell_offsets[f];
    fm.field_triangle_offsets[f + 1] = fm.field_triangle_offsets[f];
    if (fm.part[f] < 0) continue;
    const FieldPart& part = rig.fields[f].parts[fm.part[f]];
    for (size_t k = 0; k < part.vertices.size(); ++k) dense[part.vertices[k]] = part.deltas[k];
    touched.clear();
    for (std::uint32_t v : part.vertices)
      for (std::uint32_t i = fm.vertex_triangle_offsets[v]; i < fm.vertex_triangle_offsets[v + 1]; ++i) {
        const std::uint32_t t = fm.vertex_triangles[i];
        if (stamp[t] == f + 1) continue;
        stamp[t] = static_cast<std::uint32_t>(f + 1);
        fm.field_triangles.push_back(t);
        const glm::uvec3 tri = fm.triangles[t];
        const float q = std::max(glm::length(dense[tri.y] - dense[tri.x]), glm::length(dense[tri.z] - dense[tri.x])) /
                        height[t];
        const float m = std::max({glm::length(dense[tri.x]), glm::length(dense[tri.y]), glm::length(dense[tri.z])});
        const int c = triangle_cell[t];
        if (cell_qm[c] == glm::vec2(0.0f)) touched.push_back(static_cast<std::uint32_t>(c));
        cell_qm[c] = glm::max(cell_qm[c], glm::vec2(up(q), up(m)));
      }
    std::sort(touched.begin(), touched.end());
    for (std::uint32_t c : touched) {
      fm.field_cells.push_back({c, cell_qm[c].x, cell_qm[c].y});
      cell_qm[c] = glm::vec2(0.0f);
    }
    fm.field_cell_offsets[f + 1] = static_cast<std::uint32_t>(fm.field_cells.size());
    fm.field_triangle_offsets[f + 1] = static_cast<std::uint32_t>(fm.field_triangles.size());
    for (std::uint32_t v : part.vertices) dense[v] = glm::vec3(0.0f);
  }
  fm.cell_sum.assign(cells, glm::vec2(0.0f));
  // Fold-test scratch: one bucket per skin class present.
  FoldScratch& sc = fm.scratch;
  fm.class_slot.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    auto it = std::find(sc.classes.begin(), sc.classes.end(), fm.skin_class[t]);
    if (it == sc.classes.end()) it = sc.classes.insert(sc.classes.end(), fm.skin_class[t]);
    fm.class_slot[t] = static_cast<std::uint8_t>(it - sc.classes.begin());
  }
  sc.class_offsets.assign(sc.classes.size() + 1, 0);
  for (size_t t = 0; t < nt; ++t) ++sc.class_offsets[fm.class_slot[t] + 1];
  for (size_t k = 0; k < sc.classes.size(); ++k) sc.class_offsets[k + 1] += sc.class_offsets[k];
  sc.class_fill.assign(sc.classes.size(), 0);
  sc.cell_checked.assign(cells, 1);
  fm.triangle_cell.assign(triangle_cell.begin(), triangle_cell.end());
  sc.todo.assign(nt, 0);
  for (std::vector<float>* v : {&sc.e1x, &sc.e1y, &sc.e1z, &sc.e2x, &sc.e2y, &sc.e2z, &sc.nx, &sc.ny, &sc.nz, &sc.w, &sc.d})
    v->assign(nt, 0.0f);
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
  std::vector<glm::uvec3> checked;
  std::vector<std::uint8_t> skin_class;
  std::vector<float> blend_w;
  for (const glm::uvec3& t : tris) {
    if (!fold_tested(rig, mesh, t, min_edge)) continue;
    const int a = single(t.x), b = single(t.y), c = single(t.z);
    const bool one = a >= 0 && a == b && a == c;
    if (one && !field_vertex[t.x] && !field_vertex[t.y] && !field_vertex[t.z]) continue;  // cannot fold
    checked.push_back(t);
    // Mean weight per joint over the three vertices; two joints at most -> a blend class.
    std::array<float, kNumJoints> mean{};
    for (int k = 0; k < 3; ++k) {
      const std::array<float, kNumJoints> w = vertex_weights(sk, t[k]);
      for (int q = 0; q < kNumJoints; ++q) mean[q] += w[q] / 3.0f;
    }
    int j0 = -1, j1 = -1, used = 0;
    for (int q = 0; q < kNumJoints; ++q)
      if (mean[q] != 0.0f) {
        (j0 < 0 ? j0 : j1) = q;
        ++used;
      }
    if (one) {
      skin_class.push_back(static_cast<std::uint8_t>(4 * a + a));
      blend_w.push_back(0.0f);
    } else if (used > 2 || j0 < 0) {
      skin_class.push_back(kFoldClassGeneral);
      blend_w.push_back(0.0f);
    } else {
      if (j1 < 0) j1 = j0;
      skin_class.push_back(static_cast<std::uint8_t>(4 * j0 + j1));
      blend_w.push_back(j1 != j0 ? mean[j1] / (mean[j0] + mean[j1]) : 0.0f);
    }
  }
  // Cells: a g³ grid over the rest centroids, g = √(triangles / 35) (at most
  // kFoldGrid; Song's skin: 12, ~12 triangles per cell: a surface fills ~g²
  // cells; 8 to 24 measured within 3% of each other in instructions per
  // frame, 10-12 the fewest); triangles ordered by (cell, skin class) so a cell is one range and
  // its classes are runs.
  const size_t nt = checked.size();
  const int grid = std::clamp(static_cast<int>(std::lround(std::sqrt(static_cast<double>(nt) / 35.0))), 1, kFoldGrid);
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  std::vector<glm::vec3> centroid(nt);
  for (size_t t = 0; t < nt; ++t) {
    const glm::uvec3 tri = checked[t];
    centroid[t] = (p0[tri.x] + p0[tri.y] + p0[tri.z]) / 3.0f;
    lo = glm::min(lo, centroid[t]);
    hi = glm::max(hi, centroid[t]);
  }
  const glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-20f));
  std::vector<int> raw_cell(nt), compact(grid * grid * grid, -1);
  int cells = 0;
  for (size_t t = 0; t < nt; ++t) {
    const glm::ivec3 g = glm::clamp(glm::ivec3((centroid[t] - lo) / extent * float(grid)), 0, grid - 1);
    const int r = (g.z * grid + g.y) * grid + g.x;
    if (compact[r] < 0) compact[r] = cells++;
    raw_cell[t] = compact[r];
  }
  std::vector<std::uint32_t> order(nt);
  for (size_t t = 0; t < nt; ++t) order[t] = static_cast<std::uint32_t>(t);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    return raw_cell[x] != raw_cell[y] ? raw_cell[x] < raw_cell[y] : skin_class[x] < skin_class[y];
  });
  std::vector<int> triangle_cell(nt);
  fm.cell_offsets.assign(cells + 1, 0);
  for (size_t i = 0; i < nt; ++i) {
    const std::uint32_t t = order[i];
    fm.triangles.push_back(checked[t]);
    fm.neutral_normal.push_back(glm::cross(p0[checked[t].y] - p0[checked[t].x], p0[checked[t].z] - p0[checked[t].x]));
    fm.skin_class.push_back(skin_class[t]);
    fm.blend_w.push_back(blend_w[t]);
    triangle_cell[i] = raw_cell[t];
    ++fm.cell_offsets[raw_cell[t] + 1];
  }
  for (int c = 0; c < cells; ++c) fm.cell_offsets[c + 1] += fm.cell_offsets[c];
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
  build_cells(rig, triangle_cell, &fm);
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
  return lim;
}

// Based on: the fold test of fba/rig/fold_test.h (folds_skinned); the
// blame of a field is the sign of d(N0'·N1)/dW at the folded triangle (W its
// applied weight): it folds the triangle when W · d(N0'·N1)/dW < 0.
namespace {
void find_all_folds(const Frame& fr, FoldLimiter& lim, const MeshPositions& pos, const std::vector<float>& weights) {
  lim.folded.clear();
  for (std::uint32_t slot = 0; slot < lim.meshes.size(); ++slot)
    fr.find_folds(pos, weights, &lim.meshes[slot], slot, &lim.folded);
}
}  // namespace

FoldReport limit_folds(const Rig& rig, FoldLimiter* limiter, Pose* pose, MeshPositions* positions) {
  FoldReport report;
  FoldLimiter& lim = *limiter;
  if (lim.meshes.empty()) return report;
  Frame fr(rig);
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
    // In field order: the result does not depend on the order the folds were found in.
    std::sort(lim.step.begin(), lim.step.end());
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
          pm[v] += dw * (skinned_linear(sk, fr.lin, v) * part.deltas[k]);
        }
      }
    }
    // Re-check only the triangles the scaled fields move; the others keep their
    // state. Scaling weights back only lowers a cell's bound (S_q, S_m shrink,
    // the joints stay): cells it cleared this frame stay cleared.
    // The re-checked triangles go into the meshes' class buckets (fold test of find_folds).
    for (FoldMesh& fm : lim.meshes)
      std::copy(fm.scratch.class_offsets.begin(), fm.scratch.class_offsets.end() - 1, fm.scratch.class_fill.begin());
    for (std::uint32_t f : lim.step)
      for (std::uint32_t slot = 0; slot < lim.meshes.size(); ++slot) {
        FoldMesh& fm = lim.meshes[slot];
        if (fm.part[f] < 0) continue;
        FoldScratch& sc = fm.scratch;
        for (std::uint32_t i = fm.field_triangle_offsets[f]; i < fm.field_triangle_offsets[f + 1]; ++i) {
          const std::uint32_t t = fm.field_triangles[i];
          if (fm.affected[t] || !sc.cell_checked[fm.triangle_cell[t]]) continue;
          fm.affected[t] = 1;
          sc.todo[sc.class_fill[fm.class_slot[t]]++] = t;
        }
      }
    size_t kept = 0;
    for (const FoldedTriangle& ft : lim.folded)
      if (!lim.meshes[ft.slot].affected[ft.triangle]) lim.folded[kept++] = ft;
    lim.folded.resize(kept);
    for (std::uint32_t slot = 0; slot < lim.meshes.size(); ++slot) {
      FoldMesh& fm = lim.meshes[slot];
      FoldScratch& sc = fm.scratch;
      for (size_t k = 0; k < sc.classes.size(); ++k)
        for (std::uint32_t i = sc.class_offsets[k]; i < sc.class_fill[k]; ++i) fm.affected[sc.todo[i]] = 0;
      fr.test_buckets(*positions, fm, slot, &lim.folded);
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
