// Joint calibration of overlapping FAPs (fba/rig/rig.h FapGroup, fap_mapping.cpp):
// the lip FAPs form a group on every sample face; a FAP alone poses exactly as
// without the joint solve; FAPs acting together (expressions, visemes, the
// frames of the sample streams) move each FP closer to its own target than
// the FAPs calibrated alone (the rig with its groups removed) do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "codec/fap_text.h"
#include "fba/mapping/animate.h"
#include "fba/eval/fap_fidelity.h"
#include "fba/standard/fap_state.h"
#include "fba/standard/high_level_faps.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "tests/support/eval_faces.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

class FapJoint : public ::testing::TestWithParam<std::string> {};

struct Score {
  double ratio_sum = 0;  // Σ |moved| / |target| over rows
  double worst = 0;      // largest relative error
  int rows = 0, bad = 0; // rows, rows off by > 10%
  void add(const std::vector<CombinedFpRow>& r) {
    for (const CombinedFpRow& x : r) {
      ratio_sum += glm::length(x.moved) / glm::length(x.target);
      worst = std::max(worst, x.error);
      bad += x.error > 0.10;
      ++rows;
    }
  }
  double mean_ratio() const { return rows ? ratio_sum / rows : 0.0; }
};

TEST_P(FapJoint, LipFapsFormAGroup) {
  FBA_REQUIRE_SAMPLE_FACES();
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  // FAP 4 (2.2 down) and FAP 8 (2.6 down) overlap on every face: same group.
  int g4 = -1, g8 = -1;
  for (size_t g = 0; g < rig.fap_groups.size(); ++g)
    for (int k = 0; k < rig.fap_groups[g].size; ++k) {
      if (rig.fap_groups[g].fap[k] == 4) g4 = static_cast<int>(g);
      if (rig.fap_groups[g].fap[k] == 8) g8 = static_cast<int>(g);
    }
  for (const std::string& n : rig.notes)
    if (n.rfind("joint FAP", 0) == 0) std::printf("%s: %s\n", GetParam().c_str(), n.c_str());
  EXPECT_GE(g4, 0);
  EXPECT_EQ(g4, g8);
  for (const FapGroup& g : rig.fap_groups)
    for (int i = 0; i < g.size; ++i)
      for (int s = 0; s < 2; ++s)  // each FAP alone moves its FP by its target (calibrate_side)
        EXPECT_NEAR(g.fap_response[s][i][g.row[i]], g.target[i], 0.02f * std::abs(g.target[i])) << "FAP " << int(g.fap[i]);
}

TEST_P(FapJoint, AFapAloneIsUnchanged) {
  FBA_REQUIRE_SAMPLE_FACES();
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  Rig alone = rig;
  alone.fap_groups.clear();
  Pose a = make_pose(rig), b = make_pose(rig);
  for (int n = 3; n <= kNumFaps; ++n)
    for (double v : {-200.0, 150.0}) {
      FapValues values;
      values.set(n, v);
      fap_to_pose(rig, values, &a);
      fap_to_pose(alone, values, &b);
      EXPECT_EQ(a.weights, b.weights) << "FAP " << n << " at " << v;
    }
}

Score score_expressions(const Face& face, const Rig& rig) {
  Score sc;
  const HighLevelTable& table = default_high_level_table();
  for (int k = 1; k < kNumExpressions + kNumVisemes - 1; ++k) {
    FapValues values;
    if (k < kNumExpressions)
      values.expression = Expression{k, kMaxBlend, 0, 0, 0, 0};
    else
      values.viseme = Viseme{k - kNumExpressions + 1, 0, kMaxBlend, 0};
    add_high_level_faps(table, &values);
    std::vector<CombinedFpRow> rows;
    EXPECT_TRUE(evaluate_combined_fidelity(face, rig, values, &rows));
    sc.add(rows);
  }
  return sc;
}

Score score_stream(const Face& face, const Rig& rig, const std::string& path) {
  Score sc;
  codec::FapTextReader reader;
  EXPECT_TRUE(reader.open(path)) << path;
  FapState state;
  FapValues values;
  FapFrame f;
  while (reader.next_frame(&f)) {
    state.apply(f);
    state.fill(&values);
    add_high_level_faps(default_high_level_table(), &values);
    std::vector<CombinedFpRow> rows;
    EXPECT_TRUE(evaluate_combined_fidelity(face, rig, values, &rows));
    sc.add(rows);
  }
  return sc;
}

TEST_P(FapJoint, CombinedFapsCloserToTheirTargetsThanAlone) {
  FBA_REQUIRE_SAMPLE_FACES();
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  Rig alone = rig;
  alone.fap_groups.clear();
  const Score before = score_expressions(face, alone), after = score_expressions(face, rig);
  std::printf("%s expressions+visemes: %d FP rows; alone: mean |moved|/|target| %.2f, %d off > 10%%, worst %.0f%%; "
              "joint: %.2f, %d, worst %.0f%%\n",
              GetParam().c_str(), after.rows, before.mean_ratio(), before.bad, 100 * before.worst, after.mean_ratio(),
              after.bad, 100 * after.worst);
  EXPECT_LT(after.bad, before.bad);
  EXPECT_LT(std::abs(after.mean_ratio() - 1.0), std::abs(before.mean_ratio() - 1.0));
  for (const char* s : {"joy", "anger", "fear"}) {
    const std::string path = (fba::test::source_dir() / "samples" / "streams" / (std::string(s) + ".fap")).string();
    const Score b = score_stream(face, alone, path), a = score_stream(face, rig, path);
    std::printf("%s %s.fap: %d FP rows; alone: mean ratio %.2f, %d off > 10%%, worst %.0f%%; joint: %.2f, %d, worst %.0f%%\n",
                GetParam().c_str(), s, a.rows, b.mean_ratio(), b.bad, 100 * b.worst, a.mean_ratio(), a.bad,
                100 * a.worst);
    EXPECT_LE(a.bad, b.bad) << s;
  }
}

INSTANTIATE_TEST_SUITE_P(SampleFaces, FapJoint, ::testing::ValuesIn(eval::sample_face_names()),
                         eval::face_param_name<::testing::TestParamInfo<std::string>>);

}  // namespace
}  // namespace fba
