// The fold limiter's cell bound (fba/rig/fold_limiter.h): it never clears a cell
// that folds. Checked on random triangles, skin weights, joint transforms and
// displacements against the lemma it rests on (N0'·N1 ≥ |N0'|² (1 − 2Q − Q²)),
// and on random Song poses (fields, jaw, head, eyes) against the independent
// fold count of fba/eval/fap_fidelity.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "fba/mapping/build_rig.h"
#include "fba/mapping/animate.h"
#include "fba/eval/fap_fidelity.h"
#include "fba/rig/fold_limiter.h"
#include "tests/support/eval_faces.h"
#include "tests/support/shared_data.h"
#include "tests/support/random_seed.h"

namespace fba {
namespace {

using Rng = std::mt19937;

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

glm::vec3 random_vec(Rng& rng, float r) { return glm::vec3(uniform(rng, -r, r), uniform(rng, -r, r), uniform(rng, -r, r)); }

glm::vec3 random_axis(Rng& rng) {
  for (;;) {
    const glm::vec3 v = random_vec(rng, 1.0f);
    const float l = glm::length(v);
    if (l > 0.1f && l <= 1.0f) return v / l;
  }
}

// T(pivot + t) R T(−pivot).
glm::mat4 local_transform(const glm::vec3& pivot, const glm::vec3& t, float angle, const glm::vec3& axis) {
  return glm::translate(glm::mat4(1.0f), pivot + t) * glm::mat4_cast(glm::angleAxis(angle, axis)) *
         glm::translate(glm::mat4(1.0f), -pivot);
}

glm::dmat3 linear(const glm::mat4& m) { return glm::dmat3(glm::mat3(m)); }
glm::dvec3 apply(const glm::mat4& m, const glm::dvec3& p) { return glm::dvec3(glm::dmat4(m) * glm::dvec4(p, 1.0)); }

TEST(FoldBound, NeverClearsATriangleThatCouldFold) {
  FBA_RANDOM_SEED(seed);
  Rng rng(seed);
  constexpr int kCases = 200000;
  int cleared = 0, folded = 0, checked = 0;
  double tightest = std::numeric_limits<double>::infinity();  // smallest N0'·N1 / |N0'|² − (1 − 2Q − Q²) at Q ≥ 0.1
  for (int n = 0; n < kCases; ++n) {
    FoldTriangleSkin tri;
    tri.p[0] = random_vec(rng, 20.0f);
    tri.p[1] = tri.p[0] + random_vec(rng, 4.0f);
    tri.p[2] = rng() % 4 == 0 ? tri.p[0] + uniform(rng, 0.2f, 0.8f) * (tri.p[1] - tri.p[0]) + random_vec(rng, 0.2f)  // sliver
                              : tri.p[0] + random_vec(rng, 4.0f);
    const glm::dvec3 a1 = glm::dvec3(tri.p[1]) - glm::dvec3(tri.p[0]), a2 = glm::dvec3(tri.p[2]) - glm::dvec3(tri.p[0]);
    const double longest = std::max({glm::length(a1), glm::length(a2), glm::length(a2 - a1)});
    const double h = glm::length(glm::cross(a1, a2)) / longest;
    if (!(h > 1e-3)) continue;
    // Skin weights: one joint, two (head/jaw blend) or several.
    const int mode = static_cast<int>(rng() % 3);
    const int j0 = static_cast<int>(rng() % kNumJoints), j1 = static_cast<int>(rng() % kNumJoints);
    for (int i = 0; i < 3; ++i) {
      tri.w[i].fill(0.0f);
      if (mode == 0) {
        tri.w[i][j0] = 1.0f;
      } else if (mode == 1) {
        const float w = rng() % 5 == 0 ? float(rng() % 2) : uniform(rng, 0.0f, 1.0f);
        tri.w[i][kJointHead] = 1.0f - w;
        tri.w[i][kJointJaw] = w;
      } else {
        float sum = 0.0f;
        for (int j = 0; j < kNumJoints; ++j) sum += tri.w[i][j] = j == j1 ? 0.0f : uniform(rng, 0.0f, 1.0f);
        for (int j = 0; j < kNumJoints; ++j) tri.w[i][j] /= sum;
      }
    }
    // Joints: a head pose, a jaw (its child) turned and shifted about a pivot, eyes.
    std::array<glm::mat4, kNumJoints> m;
    m[kJointHead] = rng() % 4 == 0 ? glm::mat4(1.0f)
                                   : local_transform(random_vec(rng, 10.0f), random_vec(rng, 2.0f), uniform(rng, -0.6f, 0.6f),
                                                     random_axis(rng));
    const bool jaw_still = rng() % 6 == 0;
    const glm::vec3 pivot = tri.p[0] + random_vec(rng, 15.0f);
    for (int j = 1; j < kNumJoints; ++j)
      m[j] = jaw_still ? m[kJointHead]
                       : m[kJointHead] * local_transform(pivot, random_vec(rng, rng() % 2 ? 0.0f : 1.0f),
                                                         uniform(rng, -0.5f, 0.5f),
                                                         rng() % 2 ? glm::vec3(1.0f, 0.0f, 0.0f) : random_axis(rng));
    // Displacements per unit weight, and their factors as the header defines them.
    std::array<glm::vec3, 3> d;
    for (glm::vec3& v : d) v = random_vec(rng, static_cast<float>(h) * uniform(rng, 0.1f, 3.0f));
    const double q1 = std::max(glm::length(glm::dvec3(d[1] - d[0])), glm::length(glm::dvec3(d[2] - d[0]))) / h;
    const double m1 = std::max({glm::length(glm::dvec3(d[0])), glm::length(glm::dvec3(d[1])), glm::length(glm::dvec3(d[2]))});
    const FoldCell cell = make_fold_cell(&tri, 1);
    const FoldJoints joints = make_fold_joints(m);
    // Q is affine in the weight: aim it at a random level up to 0.6.
    const float q_rest = fold_cell_q(cell, joints, 0.0f, 0.0f);
    const float q_unit = fold_cell_q(cell, joints, static_cast<float>(q1 * 1.0001), static_cast<float>(m1 * 1.0001)) - q_rest;
    if (!std::isfinite(q_rest) || !(q_unit > 0.0f)) continue;
    const float target = uniform(rng, 0.0f, 0.6f);
    double weight = target > q_rest ? (target - q_rest) / q_unit : 0.0;
    if (rng() % 2) weight = -weight;
    const float q = fold_cell_q(cell, joints, static_cast<float>(std::abs(weight) * q1 * 1.0001),
                                static_cast<float>(std::abs(weight) * m1 * 1.0001));
    // Posed positions (double) and the fold test's normals.
    std::array<glm::dvec3, 3> posed;
    glm::dmat3 mean_lin(0.0);
    for (int i = 0; i < 3; ++i) {
      const glm::dvec3 y = glm::dvec3(tri.p[i]) + weight * glm::dvec3(d[i]);
      posed[i] = glm::dvec3(0.0);
      for (int j = 0; j < kNumJoints; ++j) {
        posed[i] += static_cast<double>(tri.w[i][j]) * apply(m[j], y);
        mean_lin += (static_cast<double>(tri.w[i][j]) / 3.0) * linear(m[j]);
      }
    }
    const glm::dvec3 n0 = glm::cross(mean_lin * a1, mean_lin * a2);
    const glm::dvec3 n1 = glm::cross(posed[1] - posed[0], posed[2] - posed[0]);
    const double ratio = glm::dot(n0, n1) / glm::dot(n0, n0);
    ++checked;
    if (ratio < 0.0) ++folded;
    if (q < kFoldFreeBound) {
      ++cleared;
      EXPECT_GT(ratio, 0.0) << "case " << n << ": Q " << q << " cleared a folded triangle";
    }
    if (q < 1.0f) {
      const double margin = ratio - (1.0 - 2.0 * q - double(q) * q);
      if (q >= 0.1f) tightest = std::min(tightest, margin);
      EXPECT_GE(margin, -1e-4) << "case " << n << ": Q " << q << ", N0'·N1 / |N0'|² " << ratio;
    }
  }
  std::printf("%d cases: %d cleared by the bound, %d folded (all with Q >= %.2f); tightest margin %.4f\n", checked,
              cleared, folded, kFoldFreeBound, tightest);
  // Not vacuous: the bound clears many cases, and the cases do fold where it does not.
  EXPECT_GT(cleared, checked / 5);
  EXPECT_GT(folded, checked / 50);
}

TEST(FoldBound, StillJointsLeaveThePlainFieldSum) {
  FoldTriangleSkin tri;
  tri.p = {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)};
  for (auto& w : tri.w) w = {1.0f, 0.0f, 0.0f, 0.0f};
  std::array<glm::mat4, kNumJoints> still;
  still.fill(glm::mat4(1.0f));
  const FoldJoints rest = make_fold_joints(still);
  const FoldCell rigid = make_fold_cell(&tri, 1);
  EXPECT_FALSE(rigid.blended);
  EXPECT_EQ(fold_cell_q(rigid, rest, 0.3f, 2.0f), 0.3f);
  // A rigid head turn keeps it (up to rounding of the rotation's orthogonality).
  std::array<glm::mat4, kNumJoints> turned = still;
  for (glm::mat4& m : turned) m = local_transform(glm::vec3(1.0f, 2.0f, 3.0f), glm::vec3(0.5f), 0.4f, glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_NEAR(fold_cell_q(rigid, make_fold_joints(turned), 0.3f, 2.0f), 0.3f, 1e-4f);
  // A blended cell adds the jaw's motion relative to the head, nothing when it does not move.
  tri.w[1] = {0.5f, 0.5f, 0.0f, 0.0f};
  const FoldCell blended = make_fold_cell(&tri, 1);
  EXPECT_TRUE(blended.blended);
  EXPECT_NEAR(fold_cell_q(blended, rest, 0.3f, 2.0f), 0.3f, 1e-5f);
  std::array<glm::mat4, kNumJoints> jaw = still;
  jaw[kJointJaw] = local_transform(glm::vec3(0.0f, -1.0f, -3.0f), glm::vec3(0.0f), 0.2f, glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_GT(fold_cell_q(blended, make_fold_joints(jaw), 0.3f, 2.0f), 0.4f);
  // Weights the bound does not cover are always checked.
  tri.w[2] = {1.5f, -0.5f, 0.0f, 0.0f};
  EXPECT_EQ(fold_cell_q(make_fold_cell(&tri, 1), rest, 0.0f, 0.0f), std::numeric_limits<float>::infinity());
}

// Random Song poses: no cell the bound clears holds a folded triangle, and
// limit_folds finds exactly the folds the independent checker counts.
TEST(FoldLimiterSong, ClearedCellsNeverFoldAndEveryFoldIsFound) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(test::source_dir(), "song", &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  RigFrame frame = make_frame(rig);
  const FoldLimiter& lim = frame.limiter;
  ASSERT_FALSE(lim.meshes.empty());
  std::vector<double> min_edge;
  for (size_t m = 0; m < rig.neutral.size(); ++m) min_edge.push_back(fold_min_edge(rig.neutral[m], rig.triangles[m]));
  FBA_RANDOM_SEED(seed);
  Rng rng(seed);
  const float nf = static_cast<float>(rig.fields.size());
  long cleared = 0, cells = 0, folded_total = 0, jaw_poses = 0;
  constexpr int kPoses = 150;
  for (int n = 0; n < kPoses; ++n) {
    Pose& pose = frame.pose;
    reset_pose(&pose);
    const float scale = uniform(rng, 0.05f, 1.5f);
    const int active = 1 + static_cast<int>(rng() % 20);
    for (int k = 0; k < active; ++k)
      pose.weights[static_cast<size_t>(uniform(rng, 0.0f, nf - 0.5f))] = scale * uniform(rng, -1.0f, 1.0f);
    if (rng() % 4 != 0) {
      ++jaw_poses;
      pose.joints[kJointJaw].rotation = glm::angleAxis(uniform(rng, -0.05f, 0.45f), glm::vec3(1.0f, 0.0f, 0.0f));
      pose.joints[kJointJaw].translation = random_vec(rng, 0.3f * static_cast<float>(rig.fapu.mns0));
    }
    if (rng() % 2) pose.joints[kJointHead].rotation = glm::angleAxis(uniform(rng, -0.3f, 0.3f), random_axis(rng));
    for (int e : {kJointEyeL, kJointEyeR}) pose.joints[e].rotation = glm::angleAxis(uniform(rng, -0.4f, 0.4f), random_axis(rng));
    evaluate(rig, pose, &frame.positions);
    const std::array<glm::mat4, kNumJoints> mats = joint_matrices(rig, pose);
    const FoldJoints joints = make_fold_joints(mats);
    // Every checked mesh: the cells' bounds, then every triangle against the lemma.
    int folded = 0;
    for (const FoldMesh& fm : lim.meshes) {
      std::vector<glm::vec2> sum(fm.cells.size(), glm::vec2(0.0f));
      for (size_t f = 0; f + 1 < fm.field_cell_offsets.size(); ++f)
        for (std::uint32_t i = fm.field_cell_offsets[f]; i < fm.field_cell_offsets[f + 1]; ++i)
          sum[fm.field_cells[i].cell] += std::abs(pose.weights[f]) * glm::vec2(fm.field_cells[i].q, fm.field_cells[i].m);
      const MeshSkin& sk = rig.skins[fm.mesh];
      const std::vector<glm::vec3>& p0 = rig.neutral[fm.mesh];
      const std::vector<glm::vec3>& p = frame.positions[fm.mesh];
      for (size_t c = 0; c < fm.cells.size(); ++c) {
        const float q = fold_cell_q(fm.cells[c], joints, sum[c].x, sum[c].y);
        ++cells;
        if (q < kFoldFreeBound) {
          ++cleared;
        }
        for (std::uint32_t t = fm.cell_offsets[c]; t < fm.cell_offsets[c + 1]; ++t) {
          const glm::uvec3 tri = fm.triangles[t];
          glm::dmat3 mean(0.0);
          for (int k = 0; k < 3; ++k) {
            if (sk.single_joint >= 0) {
              mean += linear(mats[sk.single_joint]) / 3.0;
              continue;
            }
            const SkinInfluence& in = sk.influences[tri[k]];
            for (int z = 0; z < 4; ++z) mean += (static_cast<double>(in.weight[z]) / 3.0) * linear(mats[in.joint[z]]);
          }
          const glm::dvec3 n0 = glm::cross(mean * glm::dvec3(p0[tri.y] - p0[tri.x]), mean * glm::dvec3(p0[tri.z] - p0[tri.x]));
          const glm::dvec3 a(p[tri.x]), b(p[tri.y]), e(p[tri.z]);
          const double ratio = glm::dot(n0, glm::cross(b - a, e - a)) / glm::dot(n0, n0);
          if (ratio < 0.0) ++folded;
          if (q < kFoldFreeBound) {
            EXPECT_GE(ratio, 1.0 - 2.0 * q - double(q) * q - 1e-4) << "pose " << n << ", mesh " << fm.mesh << ", cell " << c;
          }
        }
      }
    }
    // The limiter finds exactly the folds the independent checker counts.
    int independent = 0;
    for (const FoldMesh& fm : lim.meshes)
      independent += count_flipped_skinned(rig, pose, fm.mesh, frame.positions[fm.mesh], rig.triangles[fm.mesh], min_edge[fm.mesh]);
    EXPECT_EQ(folded, independent) << "pose " << n;
    const FoldReport report = limit_folds(rig, &frame.limiter, &frame.pose, &frame.positions);
    EXPECT_EQ(report.folded, independent) << "pose " << n;
    folded_total += independent;
  }
  std::printf("%d poses (%ld with the jaw moved): %ld of %ld cells cleared, %ld folded triangles found\n", kPoses,
              jaw_poses, cleared, cells, folded_total);
  EXPECT_GT(cleared, cells / 10);
  EXPECT_GT(folded_total, kPoses / 10);
}

}  // namespace
}  // namespace fba
