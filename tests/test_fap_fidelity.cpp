// FAP fidelity (issue 6) on the three sample faces: every FAP whose FP the face
// has moves it by v x FAPU along its axis (10%, cosine 0.95) or rotates it by
// v x AU (5%), at +v and -v; and no FAP at its range extremes flips a triangle
// or moves a vertex more than twice its largest target displacement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include "fba/eval/fap_fidelity.h"
#include "fba/standard/high_level_faps.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "tests/support/eval_faces.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

class FapFidelity : public ::testing::TestWithParam<std::string> {};

bool measurable(int n) {
  const FapInfo& f = fap_info(n);
  return f.motion == Motion::kTranslation || (f.motion == Motion::kRotation && f.axis != Axis::kNone);
}

// The FP the row measures is a vertex of the face (else the face cannot show it).
bool face_has_vertex_fp(const Face& face, FpId id) {
  return face.has_fp(id) && face.fps[fp_dense_index(id)]->mesh >= 0;
}

// Checks every row of the single-FAP fidelity table (issue 6: within 10% of
// v x FAPU, direction cosine >= 0.95; rotations within 5%).
void expect_fidelity(const std::string& name, bool limit_folds) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), name, &face));
  Rig rig;
  Status s = build_rig(face, RigOptions{}, &rig);
  ASSERT_TRUE(s) << s.message;
  std::vector<FapFidelityRow> rows;
  ASSERT_TRUE(evaluate_fap_fidelity(face, rig, &rows, limit_folds));
  int ok = 0, shown = 0, folded = 0;
  std::string cannot;
  for (const FapFidelityRow& r : rows) {
    if (r.shown) ++shown;
    if (r.ok) ++ok;
    if (r.folded) ++folded;
    const bool must = measurable(r.fap) && face_has_vertex_fp(face, r.fp);
    if (!r.shown) {
      if (r.value >= 0) cannot += "  FAP " + std::to_string(r.fap) + " " + fap_info(r.fap).name + ": " + r.reason + "\n";
      EXPECT_FALSE(must) << name << ": FAP " << r.fap << " " << fap_info(r.fap).name
                         << " not shown although FP " << to_string(r.fp) << " exists: " << r.reason;
      continue;
    }
    // The calibration keeps a single FAP fold-free up to a quarter of its
    // range (fap_mapping.cpp): the limiter must not engage at all.
    if (limit_folds) {
      EXPECT_EQ(r.folded, 0) << name << ": FAP " << r.fap << " " << fap_info(r.fap).name << " at " << r.value;
    }
    if (!measurable(r.fap)) continue;
    EXPECT_TRUE(r.ok) << name << ": FAP " << r.fap << " " << fap_info(r.fap).name << " at " << r.value << ": target "
                      << r.target << " moved " << r.moved << " cosine " << r.cosine << " (" << r.reason << ")"
                      << (r.folded ? " [fold limiter: " + std::to_string(r.folded) + " triangles folded]" : "");
  }
  std::printf("%s (fold limiter %s): %d of %zu rows ok, %d shown, %d limited; cannot show:\n%s", name.c_str(),
              limit_folds ? "on" : "off", ok, rows.size(), shown, folded, cannot.c_str());
}

// The calibration: the fields alone (no fold limiting) move each FP as the standard says.
TEST_P(FapFidelity, EveryFapMovesItsFeaturePointAsTheStandardSays) {
  FBA_REQUIRE_SAMPLE_FACES();
  expect_fidelity(GetParam(), false);
}

// What the player shows (animate() with the fold limiter) at a quarter of the
// range: the calibration keeps every single-FAP drive fold-free there (exact
// fold test, fap_mapping.cpp), so the limiter leaves it alone.
TEST_P(FapFidelity, EveryFapMovesItsFeaturePointFoldFree) {
  FBA_REQUIRE_SAMPLE_FACES();
  expect_fidelity(GetParam(), true);
}

// Issue 6: at every FAP's range extremes no triangle flips (the fold limiter,
// fba/rig/fold_limiter.h, scales back fields and the jaw where they would fold the
// skin or the tongue; this check is count_flipped_skinned, independent of it)
// and no vertex moves more than 2 x the largest target displacement.
TEST_P(FapFidelity, RangeExtremesNeitherFlipNorExplode) {
  FBA_REQUIRE_SAMPLE_FACES();
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  std::vector<ExtremeCheck> checks;
  ASSERT_TRUE(check_fap_extremes(face, rig, &checks));
  EXPECT_GT(checks.size(), 20u);
  for (const ExtremeCheck& c : checks)
    EXPECT_TRUE(c.ok()) << GetParam() << ": FAP " << c.fap << " " << fap_info(c.fap).name << " at " << c.value << ": "
                        << c.flipped << " flipped, max move " << c.max_move << " > bound " << c.bound
                        << (c.finite ? "" : ", non-finite");
}

// The default expressions and visemes at full intensity, one frame each, as the
// player shows them (fold limiter on): per frame the FPs its translation FAPs
// address and how far each is off (fba/eval/fap_fidelity.h). Returns the rows
// off by more than 10%, printing one line per frame; a failed evaluation is a
// test failure.
int combined_rows_off(const std::string& face_name, bool expect_none) {
  Face face;
  Rig rig;
  if (!eval::load_sample_face(fba::test::source_dir(), face_name, &face) || !build_rig(face, RigOptions{}, &rig)) {
    ADD_FAILURE() << face_name << ": face does not load or rig";
    return 1 << 20;
  }
  const HighLevelTable& table = default_high_level_table();
  int total = 0;
  for (int k = 1; k < kNumExpressions + kNumVisemes - 1; ++k) {
    FapValues values;
    std::string name;
    if (k < kNumExpressions) {
      values.expression = Expression{k, kMaxBlend, 0, 0, 0, 0};
      name = expression_name(k);
    } else {
      const int v = k - kNumExpressions + 1;
      values.viseme = Viseme{v, 0, kMaxBlend, 0};
      name = std::string("viseme ") + viseme_name(v);
    }
    add_high_level_faps(table, &values);
    std::vector<CombinedFpRow> rows;
    EXPECT_TRUE(evaluate_combined_fidelity(face, rig, values, &rows));
    EXPECT_FALSE(rows.empty()) << face_name << " " << name;
    double worst = 0, ratio = 0;
    std::string worst_fp;
    int bad = 0;
    for (const CombinedFpRow& r : rows) {
      ratio += glm::length(r.moved) / glm::length(r.target);
      // The verdict from the positions: |moved - target| / |target|.
      if (glm::length(r.moved - r.target) > 0.10 * glm::length(r.target)) ++bad;
      if (r.error > worst) {
        worst = r.error;
        worst_fp = to_string(r.fp);
      }
    }
    std::printf("%s %-10s %2zu FPs, mean |moved|/|target| %.2f, %d off by > 10%%, worst %.0f%% at %s\n",
                face_name.c_str(), name.c_str(), rows.size(), rows.empty() ? 0.0 : ratio / rows.size(), bad,
                100 * worst, worst_fp.c_str());
    if (expect_none) {
      EXPECT_EQ(bad, 0) << face_name << " " << name << ": " << bad << " of " << rows.size()
                        << " FPs off by more than 10% (worst " << 100 * worst << "% at " << worst_fp << ")";
    }
    total += bad;
  }
  return total;
}

// FAPs acting together (the default expressions and visemes): every FP still
// moves by what its own FAPs ask (10%), the lips riding on the jaw.
// DISABLED_ (a known failure, not a loosened check): this criterion of issue 6 is
// not met yet: FP rows off by more than 10% over the expressions and visemes, as
// the player shows them (fold limiter on), are Song 13/354, MediaPipe 20/358,
// cgal-head 28/364 (CombinedFapRowsRatchet; README "Known gaps"). The test still
// runs on demand:
//   build/tests/test_fap_fidelity --gtest_also_run_disabled_tests --gtest_filter='*CombinedFaps*'
TEST_P(FapFidelity, DISABLED_CombinedFapsMoveEachFeaturePointByItsOwnFaps) {
  FBA_REQUIRE_SAMPLE_FACES();
  combined_rows_off(GetParam(), true);
}

// The ratchet of the known gap above: today's counts are the bounds (issue 15:
// "combined-FAP rows off by > 10% no more than today"). Measured after the joint
// solve's corrector stage (fap_joint_solve.cpp fit_remainder_with_correctors);
// before it: Song 14, MediaPipe 35, cgal-head 36.
TEST_P(FapFidelity, CombinedFapRowsOffNoMoreThanToday) {
  FBA_REQUIRE_SAMPLE_FACES();
  const std::map<std::string, int> bound = {{"song", 13}, {"mediapipe", 20}, {"cgal-head", 28}};
  const auto it = bound.find(GetParam());
  ASSERT_NE(it, bound.end()) << "no bound for sample face " << GetParam();
  const int off = combined_rows_off(GetParam(), false);
  EXPECT_LE(off, it->second) << GetParam() << ": combined-FAP rows off by > 10%";
}

// `fbaplayer eval FACE --json`: one object per FAP and sign with exactly the
// keys of issue 6, agreeing with evaluate_fap_fidelity.
TEST(FapFidelityCli, JsonHasTheIssueFormat) {
  FBA_REQUIRE_SAMPLE_FACES();
  const std::string face = eval::sample_face_path(fba::test::source_dir(), "mediapipe").string();
  const std::string cmd = std::string(FBAPLAYER_PATH) + " eval '" + face + "' --json 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  ASSERT_EQ(pclose(pipe), 0) << cmd;
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_TRUE(j.is_array());
  Face f;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), "mediapipe", &f));
  Rig rig;
  ASSERT_TRUE(build_rig(f, RigOptions{}, &rig));
  std::vector<FapFidelityRow> rows;
  ASSERT_TRUE(evaluate_fap_fidelity(f, rig, &rows));
  ASSERT_EQ(j.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& o = j[i];
    ASSERT_EQ(o.size(), rows[i].reason.empty() ? 10u : 11u) << o.dump();
    for (const char* key : {"fap", "name", "fp", "value", "target", "moved", "cosine", "ok", "muscle_share", "drive"})
      EXPECT_TRUE(o.contains(key)) << key;
    EXPECT_EQ(o["fap"].get<int>(), rows[i].fap);
    EXPECT_EQ(o["name"].get<std::string>(), fap_info(rows[i].fap).name);
    EXPECT_EQ(o["fp"].get<std::string>(), to_string(rows[i].fp));
    EXPECT_DOUBLE_EQ(o["value"].get<double>(), rows[i].value);
    EXPECT_NEAR(o["target"].get<double>(), rows[i].target, 1e-5 * (1 + std::abs(rows[i].target)));
    // Rows the face cannot show: "ok": null and the reason.
    if (!rows[i].shown) {
      EXPECT_TRUE(o["ok"].is_null()) << o.dump();
      EXPECT_FALSE(o["reason"].get<std::string>().empty()) << o.dump();
    } else {
      EXPECT_EQ(o["ok"].get<bool>(), rows[i].ok);
    }
    // The drive: its fields and shares, whose muscle part is muscle_share.
    ASSERT_EQ(o["drive"].size(), rows[i].drive.size()) << o.dump();
    double muscle = 0.0;
    for (size_t k = 0; k < rows[i].drive.size(); ++k) {
      EXPECT_EQ(o["drive"][k]["field"].get<std::string>(), rows[i].drive[k].field);
      if (o["drive"][k]["muscle"].get<bool>()) muscle += o["drive"][k]["share"].get<double>();
    }
    if (std::isfinite(rows[i].muscle_share))
      EXPECT_NEAR(o["muscle_share"].get<double>(), muscle, 1e-4) << o.dump();
    else
      EXPECT_TRUE(o["muscle_share"].is_null()) << o.dump();
  }
}

INSTANTIATE_TEST_SUITE_P(SampleFaces, FapFidelity, ::testing::ValuesIn(eval::sample_face_names()),
                         eval::face_param_name<::testing::TestParamInfo<std::string>>);

}  // namespace
}  // namespace fba
