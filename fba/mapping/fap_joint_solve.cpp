#include "fba/mapping/fap_joint_solve.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/mat3x3.hpp>

namespace fba {
namespace {

// Joint calibration, frame side. Over the FPs of the group's non-zero FAPs
// (rows: x, y, z of each), unknowns: each non-zero FAP's effective value u_j
// (its response column of the side of u_j) and the corrector deformer of every
// row that no non-zero FAP targets; targets: v_i·FAPU along FAP i's axis (plus
// the forward motion of a lip corner drawn in, FapGroup::forward), 0 on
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

// Cost: A is sparse (on Song's lip group ~93% of the FAP and corrector
// responses are exactly 0: a field moves only the FPs near it), so the normal
// equations are built from each row's non-zero entries (Σ_r nnz_r² instead of
// k²·nr) and the Cholesky factorisation is right-looking, skipping zero
// multipliers (skipping a zero product changes no bit). The correctors are
// eliminated before the FAPs (less fill-in; the only change of rounding
// against the dense solve in FAP-then-corrector order: measured within 1e-9
// FAPU counts on every stream and sample face). The normal equations are kept
// across the active-set passes; a pass redoes only the columns that changed.
// Measured (callgrind, Song, the 204 frames of angry_0 with and without
// visemes and expressions): 54M instructions against 231M for the dense
// per-pass solve. Session 8: the non-zeros are found without a branch per
// entry (a zero-test branch mispredicts about half the time, and adding a
// zero term changes no sum: no sum or entry here is ever -0), and a pass in
// which only FAPs switched side refactorises from the last pass
// (solve_normal_equations); 1.80M -> 1.62M instructions per animated frame
// (fap_to_pose 845k -> 716k) on that stream, 53.5 -> 46 µs.
// Based on: Golub & Van Loan, "Matrix Computations" (4th ed., 2013), §4.2
// (outer-product Cholesky), §11.1 (exploiting zeros in the factorisation).
// Second stage: what the FAPs leave of their own rows' targets (FAPs whose
// fields are one muscle cannot tell two FPs apart: on MediaPipe both corner
// FAPs 12 and 59 drive depressor anguli oris, whose ratio at 2.4 and 8.3 is
// the muscle's, not the targets') is fitted by the correctors of those rows,
// with the FAPs' values fixed, each corrector capped at kCorrectorShare of its
// row's target. The muscles keep the motion; a deformer only trims it (issue 15:
// a corrector contributes at most 20% of the FP's on-axis motion). Fitting the
// correctors together with the FAPs instead lets the deformers take over the
// muscles' work wherever the two are near collinear.
// Based on: block-coordinate least squares (fix one block, solve the other);
// Tikhonov regularisation as the first stage.
constexpr double kCorrectorShare = 0.2;

void fit_remainder_with_correctors(int nf, int nr, int nc, const std::array<int, kMaxGroupRows>& rows,
                                   const std::array<double, kMaxGroupRows>& t,
                                   const std::array<int, kMaxGroupRows>& corr,
                                   std::array<char, kMaxJointUnknowns>& on, std::array<double, kMaxJointUnknowns>& x,
                                   JointSolveScratch* s) {
  // The targeted rows' correctors still off, and where their rows sit.
  std::array<int, kMaxGroupRows> idx{}, own{};
  int k = 0;
  for (int c = 0; c < nc; ++c) {
    if (on[nf + c]) continue;
    int r = 0;
    while (r < nr && rows[r] != corr[c]) ++r;
    if (r == nr || t[r] == 0.0) continue;
    idx[k] = nf + c;
    own[k++] = r;
  }
  if (k == 0) return;
  auto& at = s->at;
  std::array<int, kMaxJointUnknowns> act{};
  int na = 0;
  for (int a = 0; a < nf + nc; ++a)
    if (on[a]) act[na++] = a;
  std::array<double, kMaxGroupRows> res{};
  for (int r = 0; r < nr; ++r) {
    double p = 0.0;
    for (int j = 0; j < na; ++j) p += at[r][act[j]] * x[act[j]];  // a zero term changes no sum
    res[r] = t[r] - p;
  }
  // Bᵀres and BᵀB (B: A's columns idx) by rows, from each row's non-zeros: the
  // sums over r ascending of the non-zero products, i.e. those of the dense
  // column sums bit for bit (adding a zero product changes no sum: none is -0).
  double* m = s->m.data();
  std::array<double, kMaxGroupRows> y{};
  for (int p = 0; p < k; ++p)
    for (int q = 0; q <= p; ++q) m[p * k + q] = 0.0;
  std::uint8_t* nz = s->nz.data();
  std::array<double, kMaxGroupRows> vals;
  for (int r = 0; r < nr; ++r) {
    int c = 0;
    for (int p = 0; p < k; ++p) {
      const double v = at[r][idx[p]];
      nz[c] = static_cast<std::uint8_t>(p);
      vals[c] = v;
      c += v != 0.0;
    }
    for (int i = 0; i < c; ++i) {
      const double vp = vals[i];
      double* mp = m + nz[i] * k;
      y[nz[i]] += vp * res[r];
      for (int j = 0; j <= i; ++j) mp[nz[j]] += vp * vals[j];
    }
  }
  for (int p = 0; p < k; ++p) m[p * k + p] += kJointRegularisation;
  // Dense Cholesky L·Lᵀ (lower triangle in place), then L·z = b, Lᵀ·y = z.
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = m[i * k + j];
      for (int q = 0; q < j; ++q) sum -= m[i * k + q] * m[j * k + q];
      if (i == j) {
        if (!(sum > 0.0)) return;  // cannot happen with λ > 0
        m[i * k + i] = std::sqrt(sum);
      } else {
        m[i * k + j] = sum / m[j * k + j];
      }
    }
  }
  for (int i = 0; i < k; ++i) {
    for (int q = 0; q < i; ++q) y[i] -= m[i * k + q] * y[q];
    y[i] /= m[i * k + i];
  }
  for (int i = k - 1; i >= 0; --i) {
    for (int q = i + 1; q < k; ++q) y[i] -= m[q * k + i] * y[q];
    y[i] /= m[i * k + i];
  }
  for (int p = 0; p < k; ++p) {
    const double unit = at[own[p]][idx[p]];  // the corrector's motion of its own row per unit
    if (unit == 0.0) continue;
    const double cap = kCorrectorShare * std::abs(t[own[p]] / unit);
    x[idx[p]] = std::clamp(y[p], -cap, cap);
    on[idx[p]] = 1;
  }
}

// One group's system for the current frame (solve_group's steps below fill it
// in order): the non-zero FAPs, the rows of their FPs with targets, the FPs'
// world frames, the corrector unknowns, and the active-set state.
struct GroupSolve {
  int nf = 0;                                      // non-zero FAPs
  std::array<int, kMaxFapGroup> fj{};              // their group slots
  std::array<double, kMaxFapGroup> v{};            // their values (FAPU counts)
  std::array<char, kMaxGroupFps> fp_on{};          // FP slots of the non-zero FAPs
  std::array<char, kMaxGroupRows> row_targeted{};  // rows a non-zero FAP targets
  int nr = 0;
  std::array<int, kMaxGroupRows> rows{};           // group rows of the system, ascending
  std::array<double, kMaxGroupRows> t{};           // their targets
  std::array<glm::dmat3, kMaxGroupFps> frame{};    // per FP slot: field displacement -> world
  int nc = 0;
  std::array<int, kMaxGroupRows> corr{};           // the rows with a corrector, ascending
  // Unknowns: nf FAPs, then nc correctors (n = nf + nc).
  std::array<int, kMaxFapGroup> side{}, switched{};  // response column side of each FAP; switched once
  std::array<char, kMaxJointUnknowns> on{};         // active unknowns
  std::array<char, kMaxJointUnknowns> dirty{};      // column changed or came on since the last pass
  std::array<double, kMaxJointUnknowns> x{};        // solution by unknown
  std::array<double, kMaxJointUnknowns> bt;         // Aᵀt by unknown
  int unknowns() const { return nf + nc; }
};

// The group's non-zero FAPs; false when fewer than two (the group is left as given).
bool collect_nonzero_faps(const FapGroup& g, const std::array<double, kNumFaps>& eff, GroupSolve* gs) {
  for (int k = 0; k < g.size; ++k) {
    const double x = eff[g.fap[k] - 1];
    if (x == 0.0) continue;
    gs->fj[gs->nf] = k;
    gs->v[gs->nf] = x;
    ++gs->nf;
    gs->fp_on[g.row[k] / 3] = 1;
    gs->row_targeted[g.row[k]] = 1;
  }
  return gs->nf >= 2;
}

// The x, y, z rows of the non-zero FAPs' FPs.
void collect_rows(const FapGroup& g, GroupSolve* gs) {
  for (int f = 0; f < g.num_fps; ++f)
    if (gs->fp_on[f])
      for (int a = 0; a < 3; ++a) gs->rows[gs->nr++] = 3 * f + a;
}

// Each FP's field displacement reaches the world through its skinning's
// linear part (the lips ride on the jaw): L_f = Σ_j weight_j · M_j.
void fp_world_frames(const Rig& rig, const FapGroup& g, const std::array<glm::mat4, kNumJoints>& mats,
                     GroupSolve* gs) {
  for (int r = 0; r < gs->nr; r += 3) {
    const int f = gs->rows[r] / 3;
    const MeshSkin& skin = rig.skins[g.fp_mesh[f]];
    glm::dmat3 l(0.0);
    if (skin.single_joint >= 0) {
      l = glm::dmat3(glm::mat3(mats[skin.single_joint]));
    } else {
      const SkinInfluence& inf = skin.influences[g.fp_vertex[f]];
      for (int k = 0; k < 4; ++k)
        if (inf.weight[k] != 0.0f) l += static_cast<double>(inf.weight[k]) * glm::dmat3(glm::mat3(mats[inf.joint[k]]));
    }
    gs->frame[f] = l;
  }
}

// Targets: v_i·FAPU along FAP i's axis on its row, 0 elsewhere.
void row_targets(const FapGroup& g, GroupSolve* gs) {
  for (int r = 0; r < gs->nr; ++r) {
    double& t = gs->t[r];
    t = 0.0;
    for (int a = 0; a < gs->nf; ++a) {
      const int slot = gs->fj[a];
      if (g.row[slot] == gs->rows[r]) t += g.target[slot] * gs->v[a];
      // A corner drawn in also moves forward (its Z row keeps its corrector
      // free). Without a branch: subtracting +0 changes no value.
      const bool forward = gs->v[a] < 0.0 && 3 * (g.row[slot] / 3) + 2 == gs->rows[r];
      t -= forward ? g.forward[slot] * gs->v[a] : 0.0;
    }
  }
}

// Unknowns: the FAPs, then the correctors of the rows, on for the rows no FAP
// targets (a targeted row's corrector stands in when its FAP drops out); each
// FAP's column starts on the side of its value.
void init_unknowns(const FapGroup& g, GroupSolve* gs) {
  for (int r = 0; r < gs->nr; ++r)
    if (g.corrector[gs->rows[r]] >= 0) gs->corr[gs->nc++] = gs->rows[r];
  for (int a = 0; a < gs->nf; ++a) gs->side[a] = gs->v[a] > 0 ? 0 : 1;
  for (int a = 0; a < gs->unknowns(); ++a) gs->on[a] = a < gs->nf || !gs->row_targeted[gs->corr[a - gs->nf]];
}

// Unknown a's column of A (world-frame response at each row; 0 for an FP it does not move).
void fill_column(const FapGroup& g, const GroupSolve& gs, int a, JointSolveScratch* s) {
  auto& at = s->at;
  const float* resp =
      a < gs.nf ? g.fap_response[gs.side[a]][gs.fj[a]].data() : g.corrector_response[gs.corr[a - gs.nf]].data();
  for (int r = 0; r < gs.nr; r += 3) {
    const int q = gs.rows[r];
    if (resp[q] == 0.0f && resp[q + 1] == 0.0f && resp[q + 2] == 0.0f) {
      for (int k = 0; k < 3; ++k) at[r + k][a] = 0.0;
      continue;
    }
    const glm::dvec3 d = gs.frame[q / 3] * glm::dvec3(resp[q], resp[q + 1], resp[q + 2]);
    for (int k = 0; k < 3; ++k) at[r + k][a] = d[k];
  }
}

// The active unknowns, correctors first, FAPs last (a FAP's column spans
// several FPs: eliminated first it would fill in the correctors' block; last,
// the fill-in stays in the FAP block). Returns their count; *kc = correctors.
int active_unknowns(const GroupSolve& gs, std::array<int, kMaxJointUnknowns>* act, int* kc) {
  int k = 0;
  for (int a = gs.nf; a < gs.unknowns(); ++a)
    if (gs.on[a]) (*act)[k++] = a;
  *kc = k;
  for (int a = 0; a < gs.nf; ++a)
    if (gs.on[a]) (*act)[k++] = a;
  return k;
}

// First pass: AᵀA and Aᵀt over the active unknowns, from the non-zeros of each row.
void build_normal_equations(GroupSolve* gs, const std::array<int, kMaxJointUnknowns>& act, int k,
                            JointSolveScratch* s) {
  auto& gram = s->gram;
  const auto& at = s->at;
  std::uint8_t* nz = s->nz.data();
  std::array<double, kMaxJointUnknowns> vals;
  for (int p = 0; p < k; ++p) {
    for (int q = 0; q <= p; ++q) gram[act[p]][act[q]] = 0.0;
    gs->bt[act[p]] = 0.0;
  }
  for (int r = 0; r < gs->nr; ++r) {
    const std::array<double, kMaxJointUnknowns>& ar = at[r];
    int c = 0;
    for (int p = 0; p < k; ++p) {  // the non-zeros, without a branch per entry
      const double value = ar[act[p]];
      nz[c] = static_cast<std::uint8_t>(act[p]);
      vals[c] = value;
      c += value != 0.0;
    }
    for (int i = 0; i < c; ++i) {
      const double vp = vals[i];
      std::array<double, kMaxJointUnknowns>& gp = gram[nz[i]];
      for (int j = 0; j <= i; ++j) gp[nz[j]] += vp * vals[j];
    }
    if (gs->t[r] != 0.0)
      for (int i = 0; i < c; ++i) gs->bt[nz[i]] += vals[i] * gs->t[r];
  }
  for (int p = 0; p < k; ++p)
    for (int q = 0; q < p; ++q) gram[act[q]][act[p]] = gram[act[p]][act[q]];
}

// Later passes: redo AᵀA's row and column and Aᵀt only for the unknowns whose
// column changed side or that came on.
void update_normal_equations(GroupSolve* gs, const std::array<int, kMaxJointUnknowns>& act, int k,
                             JointSolveScratch* s) {
  auto& gram = s->gram;
  const auto& at = s->at;
  for (int a = 0; a < gs->unknowns(); ++a) {
    if (!gs->dirty[a] || !gs->on[a]) continue;
    gs->dirty[a] = 0;
    // Row a against every active unknown, rows ascending (as the first pass sums them).
    std::array<double, kMaxJointUnknowns>& ga = gram[a];
    for (int q = 0; q < k; ++q) ga[act[q]] = 0.0;
    double b = 0.0;
    for (int r = 0; r < gs->nr; ++r) {
      const std::array<double, kMaxJointUnknowns>& ar = at[r];
      const double va = ar[a];
      if (va == 0.0) continue;
      for (int q = 0; q < k; ++q) ga[act[q]] += va * ar[act[q]];  // a zero term changes no sum
      b += va * gs->t[r];
    }
    gs->bt[a] = b;
    for (int q = 0; q < k; ++q) gram[act[q]][a] = ga[act[q]];
  }
}

// (AᵀA + λI) y = Aᵀt over the active unknowns: compacted to k x k (lower
// triangle, stride k), Cholesky (right-looking, skipping zero multipliers)
// with the forward solve L·y = rhs folded in, then the backward solve
// Lᵀ·y = z over each column's non-zeros. Writes gs->x (0 for inactive
// unknowns); false when the matrix is not positive definite (cannot happen
// with λ > 0).
//
// A later pass with the same active unknowns, in which only FAP columns
// changed (a FAP switched side: `redo`, their positions ≥ kc, ascending),
// starts from the previous pass's factorisation: the correctors' columns of L
// (rows and columns < kc) and the other FAPs' rows of those columns do not
// depend on the changed entries, and the FAP block after the correctors'
// elimination is kept (s->schur). Only the changed FAPs' rows and columns are
// brought through the correctors' elimination again, each entry receiving the
// same updates in the same column order as the full factorisation, so the
// result is the same bit for bit; the FAP block is then factorised as usual.
// On Song's lip group this saves ~2/3 of a second pass.
bool solve_normal_equations(GroupSolve* gs, const std::array<int, kMaxJointUnknowns>& act, int k, int kc,
                            const int* redo, int nredo, JointSolveScratch* s) {
  const auto& gram = s->gram;
  double* m = s->m.data();
  std::uint8_t* nz = s->nz.data();
  std::array<double, kMaxJointUnknowns> y, vals;
  // Column i of the right-looking factorisation (correctors sparse, FAP block dense).
  auto eliminate = [&](int i) {
    const double d = m[i * k + i];
    if (!(d > 0.0)) return false;
    const double lii = std::sqrt(d);
    m[i * k + i] = lii;
    y[i] /= lii;
    int c = 0;
    for (int p = i + 1; p < k; ++p) {  // 0 / lii = 0; no branch per entry
      const double l = m[p * k + i] / lii;
      m[p * k + i] = l;
      y[p] -= l * y[i];
      nz[c] = static_cast<std::uint8_t>(p);
      vals[c] = l;
      c += l != 0.0;
    }
    if (i < kc) {
      for (int a = 0; a < c; ++a) {
        const double lpi = vals[a];
        double* mp = m + nz[a] * k;
        for (int b = 0; b <= a; ++b) mp[nz[b]] -= lpi * vals[b];
      }
    } else {
      // The FAP block is dense after fill-in: column i into vals by row
      // (zeros included; subtracting 0 changes no entry: no entry is ever -0),
      // contiguous updates.
      for (int p = i + 1; p < k; ++p) vals[p] = m[p * k + i];
      for (int p = i + 1; p < k; ++p) {
        const double lpi = vals[p];
        double* mp = m + p * k;
        for (int q = i + 1; q <= p; ++q) mp[q] -= lpi * vals[q];
      }
    }
    return true;
  };
  if (redo == nullptr) {
    for (int p = 0; p < k; ++p) {
      const std::array<double, kMaxJointUnknowns>& gp = gram[act[p]];
      double* mp = m + p * k;
      for (int q = 0; q <= p; ++q) mp[q] = gp[act[q]];
      y[p] = gs->bt[act[p]];
    }
    for (int p = 0; p < k; ++p) m[p * k + p] += kJointRegularisation;
    for (int i = 0; i < kc; ++i)
      if (!eliminate(i)) return false;
  } else {
    std::array<char, kMaxJointUnknowns> changed{};
    for (int e = 0; e < nredo; ++e) changed[redo[e]] = 1;
    for (int p = kc; p < k; ++p) {
      const double* sp = s->schur.data() + (p - kc) * kMaxFapGroup;
      for (int q = kc; q <= p; ++q) m[p * k + q] = sp[q - kc];
    }
    for (int p = 0; p < k; ++p) y[p] = s->schur_y[p];
    for (int e = 0; e < nredo; ++e) {
      const int p = redo[e];
      const std::array<double, kMaxJointUnknowns>& gp = gram[act[p]];
      for (int q = 0; q <= p; ++q) m[p * k + q] = gp[act[q]];
      m[p * k + p] += kJointRegularisation;
      for (int r = p + 1; r < k; ++r) m[r * k + p] = gram[act[r]][act[p]];
      y[p] = gs->bt[act[p]];
    }
    for (int i = 0; i < kc; ++i) {
      const double lii = m[i * k + i];
      for (int e = 0; e < nredo; ++e) {
        const int p = redo[e];
        const double l = m[p * k + i] / lii;
        m[p * k + i] = l;
        y[p] -= l * y[i];
      }
      for (int e = 0; e < nredo; ++e) {
        const int p = redo[e];
        const double lpi = m[p * k + i];
        if (lpi == 0.0) continue;
        double* mp = m + p * k;
        for (int q = i + 1; q <= p; ++q) mp[q] -= lpi * m[q * k + i];
        for (int r = p + 1; r < k; ++r)
          if (!changed[r]) m[r * k + p] -= m[r * k + i] * lpi;  // a changed row has it in its own row
      }
    }
  }
  // The FAP block after the correctors' elimination, for a later pass.
  for (int p = kc; p < k; ++p) {
    double* sp = s->schur.data() + (p - kc) * kMaxFapGroup;
    for (int q = kc; q <= p; ++q) sp[q - kc] = m[p * k + q];
  }
  for (int p = 0; p < k; ++p) s->schur_y[p] = y[p];
  for (int i = kc; i < k; ++i)
    if (!eliminate(i)) return false;
  // Lᵀ·y = z: column p's non-zeros below the diagonal (a zero term changes no sum).
  for (int p = k - 1; p >= 0; --p) {
    double sum = y[p];
    for (int i = p + 1; i < k; ++i) sum -= m[i * k + p] * y[i];
    y[p] = sum / m[p * k + p];
  }
  for (int a = 0; a < gs->unknowns(); ++a) gs->x[a] = 0.0;
  for (int p = 0; p < k; ++p) gs->x[act[p]] = y[p];
  return true;
}

// Sign constraints: a FAP that came out against its column's side switches to
// the other side once (its column refilled); a second disagreement fixes it at
// 0 and turns on its row's corrector. Returns whether anything changed.
bool enforce_sign_constraints(const FapGroup& g, GroupSolve* gs, JointSolveScratch* s) {
  bool changed = false;
  for (int a = 0; a < gs->nf; ++a) {
    if (!gs->on[a]) continue;
    const bool against = gs->side[a] == 0 ? gs->x[a] < 0.0 : gs->x[a] > 0.0;
    if (!against) continue;
    changed = true;
    if (!gs->switched[a]) {
      gs->switched[a] = 1;
      gs->side[a] = 1 - gs->side[a];
      fill_column(g, *gs, a, s);
      gs->dirty[a] = 1;
    } else {
      gs->on[a] = 0;
      gs->x[a] = 0.0;
      for (int c = 0; c < gs->nc; ++c)
        if (gs->corr[c] == g.row[gs->fj[a]] && !gs->on[gs->nf + c]) gs->on[gs->nf + c] = gs->dirty[gs->nf + c] = 1;
    }
  }
  return changed;
}

// The solution out: each FAP's effective value (capped at kMaxEffectiveGain of
// its value), the correctors' weights added to w (capped at the largest FAP cap).
void write_solution(const FapGroup& g, const GroupSolve& gs, std::array<double, kNumFaps>* eff, float* w, size_t nw) {
  double vmax = 0.0;
  for (int a = 0; a < gs.nf; ++a) {
    const double cap = kMaxEffectiveGain * std::abs(gs.v[a]);
    vmax = std::max(vmax, cap);
    (*eff)[g.fap[gs.fj[a]] - 1] = gs.on[a] ? std::clamp(gs.x[a], -cap, cap) : 0.0;
  }
  for (int c = 0; c < gs.nc; ++c) {
    if (!gs.on[gs.nf + c]) continue;
    const int field = g.corrector[gs.corr[c]];
    // Row units are g.scale model units; the corrector responds per unit weight in model units.
    const double weight = std::clamp(gs.x[gs.nf + c], -vmax, vmax) * g.scale;
    if (field >= 0 && static_cast<size_t>(field) < nw) w[field] += static_cast<float>(weight);
  }
}

void solve_group(const Rig& rig, const FapGroup& g, const std::array<glm::mat4, kNumJoints>& mats,
                 std::array<double, kNumFaps>* eff, float* w, size_t nw, JointSolveScratch* s) {
  GroupSolve gs;
  if (!collect_nonzero_faps(g, *eff, &gs)) return;
  collect_rows(g, &gs);
  fp_world_frames(rig, g, mats, &gs);
  row_targets(g, &gs);
  init_unknowns(g, &gs);
  for (int a = 0; a < gs.unknowns(); ++a) fill_column(g, gs, a, s);
  std::array<int, kMaxJointUnknowns> prev_act{};
  int prev_k = -1;
  for (int pass = 0; pass < 2 * gs.nf + 1; ++pass) {
    // AᵀA and Aᵀt live by unknown across passes.
    std::array<int, kMaxJointUnknowns> act;
    int kc = 0;
    const int k = active_unknowns(gs, &act, &kc);
    // Same unknowns as the last pass and only FAP columns changed: refactorise
    // from the last pass's (solve_normal_equations).
    std::array<int, kMaxJointUnknowns> redo;
    int nredo = 0;
    bool reuse = pass > 0 && k == prev_k && std::equal(act.begin(), act.begin() + k, prev_act.begin());
    for (int p = 0; p < k && reuse; ++p)
      if (gs.dirty[act[p]]) {
        if (p < kc) reuse = false;
        redo[nredo++] = p;
      }
    if (pass == 0) {
      build_normal_equations(&gs, act, k, s);
    } else {
      update_normal_equations(&gs, act, k, s);
    }
    if (!solve_normal_equations(&gs, act, k, kc, reuse ? redo.data() : nullptr, nredo, s))
      return;  // keep the values as given
    prev_act = act;
    prev_k = k;
    if (!enforce_sign_constraints(g, &gs, s)) break;
  }
  fit_remainder_with_correctors(gs.nf, gs.nr, gs.nc, gs.rows, gs.t, gs.corr, gs.on, gs.x, s);
  write_solution(g, gs, eff, w, nw);
}

}  // namespace

JointSolveWorkspace make_joint_solve_workspace(const Rig& rig) {
  JointSolveWorkspace w;
  if (!rig.fap_groups.empty()) w.scratch.resize(1);
  return w;
}

void solve_fap_groups(const Rig& rig, const Pose& pose, std::array<double, kNumFaps>* eff, float* weights,
                      std::size_t num_weights, JointSolveWorkspace* workspace) {
  if (rig.fap_groups.empty()) return;
  const std::array<glm::mat4, kNumJoints> mats = joint_matrices(rig, pose);
  if (workspace && !workspace->scratch.empty()) {
    for (const FapGroup& g : rig.fap_groups) solve_group(rig, g, mats, eff, weights, num_weights, &workspace->scratch[0]);
    return;
  }
  JointSolveScratch s;  // uninitialised: every entry read is written first
  for (const FapGroup& g : rig.fap_groups) solve_group(rig, g, mats, eff, weights, num_weights, &s);
}

}  // namespace fba
