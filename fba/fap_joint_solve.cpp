#include "fba/fap_joint_solve.h"

#include <algorithm>
#include <cmath>

#include <glm/mat3x3.hpp>

namespace fba {
namespace {

// Joint calibration, frame side. Over the FPs of the group's non-zero FAPs
// (rows: x, y, z of each), unknowns: each non-zero FAP's effective value u_j
// (its response column of the side of u_j) and the corrector deformer of every
// row that no non-zero FAP targets; targets: v_i·FAPU along FAP i's axis, 0 on
// the other rows. Solved as regularised least squares (AᵀA + λI)x = Aᵀt
// (Cholesky, fixed-size arrays, no allocation). When u_j comes out against the
// side its column assumed, the column switches to the other side once; a
// second disagreement fixes u_j at 0 (active set) and the rest is re-solved.
// Based on: Lawson & Hanson, "Solving Least Squares Problems" (1974), ch. 23
// (active-set least squares with sign constraints); Tikhonov regularisation.
// λ: rows and FAP columns are in FAPU-sized units (a FAP moves its own row by
// ~1 per count), so λ = 0.003 damps directions the FPs cannot tell apart
// (singular values below ~0.05: Song's inner and outer mid lower lip, 2.3 and
// 8.2, under overlapping widened deformers) and shrinks the others by < 0.3%.
// Measured on the sample faces (tests/test_fap_joint.cpp): 1e-4 lets Song's
// lower lip FAPs reach ±2000 counts against each other; 0.03 leaves more FPs
// off their targets.
constexpr double kJointRegularisation = 0.003;
constexpr double kMaxEffectiveGain = 4.0;  // |u_j| <= this · |v_j| (ill-conditioned systems)

void solve_group(const Rig& rig, const FapGroup& g, const std::array<glm::mat4, kNumJoints>& mats,
                 std::array<double, kNumFaps>* eff, float* w, size_t nw) {
  constexpr int kMaxUnknowns = kMaxFapGroup + kMaxGroupRows;
  int nf = 0;
  std::array<int, kMaxFapGroup> fj{};  // group slots of the non-zero FAPs
  std::array<double, kMaxFapGroup> v{};
  std::array<char, kMaxGroupFps> fp_on{};
  std::array<char, kMaxGroupRows> row_targeted{};
  for (int k = 0; k < g.size; ++k) {
    const double x = (*eff)[g.fap[k] - 1];
    if (x == 0.0) continue;
    fj[nf] = k;
    v[nf] = x;
    ++nf;
    fp_on[g.row[k] / 3] = 1;
    row_targeted[g.row[k]] = 1;
  }
  if (nf < 2) return;
  // Rows and targets.
  std::array<int, kMaxGroupRows> rows{};
  std::array<double, kMaxGroupRows> t{};
  int nr = 0;
  for (int f = 0; f < g.num_fps; ++f)
    if (fp_on[f])
      for (int a = 0; a < 3; ++a) rows[nr++] = 3 * f + a;
  // Each FP's field displacement reaches the world through its skinning's
  // linear part (the lips ride on the jaw): L_f = Σ_j weight_j · M_j.
  std::array<glm::dmat3, kMaxGroupFps> frame{};
  for (int r = 0; r < nr; r += 3) {
    const int f = rows[r] / 3;
    const MeshSkin& skin = rig.skins[g.fp_mesh[f]];
    glm::dmat3 l(0.0);
    if (skin.single_joint >= 0) {
      l = glm::dmat3(glm::mat3(mats[skin.single_joint]));
    } else {
      const SkinInfluence& inf = skin.influences[g.fp_vertex[f]];
      for (int k = 0; k < 4; ++k)
        if (inf.weight[k] != 0.0f) l += static_cast<double>(inf.weight[k]) * glm::dmat3(glm::mat3(mats[inf.joint[k]]));
    }
    frame[f] = l;
  }
  for (int r = 0; r < nr; ++r) {
    t[r] = 0.0;
    for (int a = 0; a < nf; ++a)
      if (g.row[fj[a]] == rows[r]) t[r] += g.target[fj[a]] * v[a];
  }
  // Unknowns: nf FAPs, then the correctors of the rows (on for the rows no
  // FAP targets; a targeted row's corrector stands in when its FAP drops out).
  std::array<int, kMaxGroupRows> corr{};
  int nc = 0;
  for (int r = 0; r < nr; ++r)
    if (g.corrector[rows[r]] >= 0) corr[nc++] = rows[r];
  const int n = nf + nc;
  std::array<int, kMaxFapGroup> side{}, switched{};
  std::array<char, kMaxUnknowns> on{};
  for (int a = 0; a < nf; ++a) side[a] = v[a] > 0 ? 0 : 1;
  for (int a = 0; a < n; ++a) on[a] = a < nf || !row_targeted[corr[a - nf]];
  std::array<double, kMaxUnknowns * kMaxUnknowns> m;  // entries [0, n)² are set each pass
  std::array<double, kMaxUnknowns> rhs{}, x{};
  std::array<std::array<double, kMaxGroupRows>, kMaxUnknowns> cols;  // A's active columns (rows[0..nr))
  auto column = [&](int a, std::array<double, kMaxGroupRows>* col) {
    const float* resp = a < nf ? g.fap_response[side[a]][fj[a]].data() : g.corrector_response[corr[a - nf]].data();
    for (int r = 0; r < nr; r += 3) {
      const glm::dvec3 d = frame[rows[r] / 3] * glm::dvec3(resp[rows[r]], resp[rows[r] + 1], resp[rows[r] + 2]);
      for (int k = 0; k < 3; ++k) (*col)[r + k] = d[k];
    }
  };
  for (int a = 0; a < n; ++a) column(a, &cols[a]);
  for (int pass = 0; pass < 2 * nf + 1; ++pass) {
    // Normal equations over the active unknowns, compacted to k x k.
    std::array<int, kMaxUnknowns> act;
    int k = 0;
    for (int a = 0; a < n; ++a)
      if (on[a]) act[k++] = a;
    for (int p = 0; p < k; ++p) {
      const std::array<double, kMaxGroupRows>& cp = cols[act[p]];
      double b = 0.0;
      for (int r = 0; r < nr; ++r) b += cp[r] * t[r];
      rhs[p] = b;
      for (int q = 0; q <= p; ++q) {
        const std::array<double, kMaxGroupRows>& cq = cols[act[q]];
        double sum = 0.0;
        for (int r = 0; r < nr; ++r) sum += cp[r] * cq[r];
        m[p * kMaxUnknowns + q] = sum;
      }
      m[p * kMaxUnknowns + p] += kJointRegularisation;
    }
    // Cholesky (lower triangle in place), then the two triangular solves.
    for (int p = 0; p < k; ++p)
      for (int q = 0; q <= p; ++q) {
        double sum = m[p * kMaxUnknowns + q];
        for (int i = 0; i < q; ++i) sum -= m[p * kMaxUnknowns + i] * m[q * kMaxUnknowns + i];
        if (p == q) {
          if (!(sum > 0.0)) return;  // cannot happen with λ > 0; keep the values as given
          m[p * kMaxUnknowns + p] = std::sqrt(sum);
        } else {
          m[p * kMaxUnknowns + q] = sum / m[q * kMaxUnknowns + q];
        }
      }
    std::array<double, kMaxUnknowns> y;
    for (int p = 0; p < k; ++p) {
      double sum = rhs[p];
      for (int i = 0; i < p; ++i) sum -= m[p * kMaxUnknowns + i] * y[i];
      y[p] = sum / m[p * kMaxUnknowns + p];
    }
    for (int p = k - 1; p >= 0; --p) {
      double sum = y[p];
      for (int i = p + 1; i < k; ++i) sum -= m[i * kMaxUnknowns + p] * y[i];
      y[p] = sum / m[p * kMaxUnknowns + p];
    }
    for (int a = 0; a < n; ++a) x[a] = 0.0;
    for (int p = 0; p < k; ++p) x[act[p]] = y[p];
    bool changed = false;
    for (int a = 0; a < nf; ++a) {
      if (!on[a]) continue;
      const bool against = side[a] == 0 ? x[a] < 0.0 : x[a] > 0.0;
      if (!against) continue;
      changed = true;
      if (!switched[a]) {
        switched[a] = 1;
        side[a] = 1 - side[a];
        column(a, &cols[a]);
      } else {
        on[a] = 0;
        x[a] = 0.0;
        for (int c = 0; c < nc; ++c)
          if (corr[c] == g.row[fj[a]]) on[nf + c] = 1;
      }
    }
    if (!changed) break;
  }
  double vmax = 0.0;
  for (int a = 0; a < nf; ++a) {
    const double cap = kMaxEffectiveGain * std::abs(v[a]);
    vmax = std::max(vmax, cap);
    (*eff)[g.fap[fj[a]] - 1] = on[a] ? std::clamp(x[a], -cap, cap) : 0.0;
  }
  for (int c = 0; c < nc; ++c) {
    if (!on[nf + c]) continue;
    const int field = g.corrector[corr[c]];
    // Row units are g.scale model units; the corrector responds per unit weight in model units.
    const double weight = std::clamp(x[nf + c], -vmax, vmax) * g.scale;
    if (field >= 0 && static_cast<size_t>(field) < nw) w[field] += static_cast<float>(weight);
  }
}

}  // namespace

JointSolveWorkspace make_joint_solve_workspace(const Rig&) { return JointSolveWorkspace{}; }

void solve_fap_groups(const Rig& rig, const Pose& pose, std::array<double, kNumFaps>* eff, float* weights,
                      std::size_t num_weights, JointSolveWorkspace*) {
  if (rig.fap_groups.empty()) return;
  const std::array<glm::mat4, kNumJoints> mats = joint_matrices(rig, pose);
  for (const FapGroup& g : rig.fap_groups) solve_group(rig, g, mats, eff, weights, num_weights);
}

}  // namespace fba
