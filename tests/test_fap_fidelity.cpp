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
#include "fba/mapping/animate.h"
#include "fba/standard/fapu.h"
#include "tests/support/cli_run.h"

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

glm::dvec3 unit_axis(Axis a) {
  return a == Axis::kX ? glm::dvec3(1, 0, 0) : a == Axis::kY ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
}

// The test's own verdict on one row, from its own measurement: the FAP alone
// at row.value through animate(), the FP's vertex (the face's binding) before
// and after; translation: the displacement along the FAP's axis and sign
// (fba/fap_table.h) against value x FAPU (FAPU computed here from the face's
// FPs), within 10% and direction cosine >= 0.95; rotation: the angle about the
// joint's pivot against value x 1e-5 rad, within 5%. Nothing of the row but
// its FAP, value and FP is used.
bool own_verdict(const Face& face, const Rig& rig, const FapFidelityRow& row, bool limit_folds, std::string* why) {
  const FapInfo& info = fap_info(row.fap);
  const FeaturePoint& fp = *face.fps[fp_dense_index(row.fp)];
  Fapu fapu;
  if (!compute_fapu(face.fp_lookup(), &fapu).ok()) {
    *why = "no FAPU";
    return false;
  }
  RigFrame frame = make_frame(rig);
  frame.limit_folds = limit_folds;
  FapValues values;
  values.set(row.fap, row.value);
  animate(rig, values, &frame);
  const glm::dvec3 p0(face.meshes[fp.mesh].positions[fp.vertex]);
  const glm::dvec3 p1(frame.positions[fp.mesh][fp.vertex]);
  const glm::dvec3 d = p1 - p0;
  char buf[160];
  if (info.motion == Motion::kTranslation) {
    const glm::dvec3 dir = unit_axis(info.axis) * static_cast<double>(info.sign) * (row.value < 0 ? -1.0 : 1.0);
    const double target = std::abs(row.value) * fapu.unit(info.unit);
    const double along = glm::dot(d, dir);
    const double cosine = glm::length(d) > 0 ? along / glm::length(d) : 0.0;
    std::snprintf(buf, sizeof buf, "own measure: %.5g along the axis of %.5g, cosine %.3f", along, target, cosine);
    *why = buf;
    return std::abs(along - target) <= 0.10 * target && cosine >= 0.95;
  }
  const glm::dvec3 e = unit_axis(info.axis);
  const glm::dvec3 pivot(rig.joints[rig.drives[row.fap - 1].joint].pivot);
  glm::dvec3 a0 = p0 - pivot, a1 = p1 - pivot;
  a0 -= glm::dot(a0, e) * e;
  a1 -= glm::dot(a1, e) * e;
  const double angle = std::atan2(glm::dot(glm::cross(a0, a1), e), glm::dot(a0, a1));
  const double target = row.value * 1e-5 * info.sign;
  std::snprintf(buf, sizeof buf, "own measure: %.5g rad of %.5g", angle, target);
  *why = buf;
  return std::abs(angle - target) <= 0.05 * std::abs(target);
}

// Checks every row of the single-FAP fidelity table (issue 6: within 10% of
// v x FAPU, direction cosine >= 0.95; rotations within 5%), with the test's
// own verdict (own_verdict) and the library's row.ok agreeing with it.
void expect_fidelity(const std::string& name, bool limit_folds) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), name, &face));
  Rig rig;
  Status s = build_rig(face, RigOptions{}, &rig);
  ASSERT_TRUE(s) << s.message;
  std::vector<FapFidelityRow> rows;
  ASSERT_TRUE(evaluate_fap_fidelity(face, rig, &rows, limit_folds));
  int ok = 0, shown = 0, folded = 0, own_checked = 0;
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
    std::string own_why;
    const bool own_ok = own_verdict(face, rig, r, limit_folds, &own_why);
    EXPECT_TRUE(own_ok) << name << ": FAP " << r.fap << " " << fap_info(r.fap).name << " at " << r.value << ": "
                        << own_why;
    EXPECT_EQ(r.ok, own_ok) << name << ": FAP " << r.fap << " at " << r.value << ": the library's verdict "
                            << r.ok << " disagrees with the test's (" << own_why << ")";
    ++own_checked;
    EXPECT_TRUE(r.ok) << name << ": FAP " << r.fap << " " << fap_info(r.fap).name << " at " << r.value << ": target "
                      << r.target << " moved " << r.moved << " cosine " << r.cosine << " (" << r.reason << ")"
                      << (r.folded ? " [fold limiter: " + std::to_string(r.folded) + " triangles folded]" : "");
  }
  std::printf("%s (fold limiter %s): %d of %zu rows ok, %d shown, %d limited, %d checked by the test; cannot show:\n%s",
              name.c_str(), limit_folds ? "on" : "off", ok, rows.size(), shown, folded, own_checked, cannot.c_str());
  EXPECT_GE(own_checked, 90) << name << ": too few rows measured";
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

// FAPs acting together (the default expressions and visemes): every FP should
// still move by what its own FAPs ask (10%), the lips riding on the jaw. Not met
// yet (README "Known gaps": sadness's lower lip from the joint solve, anger's
// lids and brows and viseme ou fold together although each FAP alone does not),
// so this is a ratchet: the FP rows off by more than 10% over all expressions
// and visemes, as the player shows them (fold limiter on), may not exceed
// today's counts. Lower the bound in kCombinedRatchet when the rig improves.
struct CombinedRatchet {
  const char* face;
  int max_bad;  // rows off by > 10%, all expressions and visemes together
  int min_rows; // rows measured (so the ratchet cannot pass by measuring nothing)
};
// MediaPipe 17 -> 18 (lowerlip, FAPs 8/9 - levator labii superioris +
// zygomaticus minor): fear's lower lip (2.3, 2.8, 2.9, 8.2, 8.7, 8.8, driven
// by mentalis and the joint solve) has 6 rows off instead of 5, the largest
// still 2.3 at 74% (was 77%); no upper-lip row is off. For the lead to weigh
// against the upper lip's correctors (MediaPipe 0.47 -> 0.28, Song 0.56 -> 0.32).
// cgal-head 28 -> 26 with the orbicularis oris drawing the corners in along the
// mouth's width (muscle_table.cpp kOrisAcross: viseme ou 11 -> 9 rows).
// MediaPipe 18 -> 12 with the orbicularis oris's ellipse through the modiolus,
// ½(2.4 + 8.3), instead of the outer corner (corners2): fear's lower lip 6 -> 0
// rows off (6/7 - now by the sphincter, its inner and outer corners drawn in
// together); Song and cgal-head, whose inner and outer corners are one vertex,
// are unchanged.
constexpr CombinedRatchet kCombinedRatchet[] = {{"song", 13, 340}, {"mediapipe", 12, 340}, {"cgal-head", 26, 340}};

TEST_P(FapFidelity, CombinedFapsRatchet) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  const HighLevelTable& table = default_high_level_table();
  int total_bad = 0, total_rows = 0;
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
    EXPECT_FALSE(rows.empty()) << GetParam() << " " << name;
    double worst = 0, ratio = 0;
    std::string worst_fp;
    int bad = 0;
    for (const CombinedFpRow& r : rows) {
      // The test's own error from the row's vectors (not the library's r.error).
      const double error = glm::length(r.moved - r.target) / glm::length(r.target);
      EXPECT_NEAR(error, r.error, 1e-9) << GetParam() << " " << name << " FP " << to_string(r.fp);
      ratio += glm::length(r.moved) / glm::length(r.target);
      if (error > 0.10) ++bad;
      if (error > worst) {
        worst = error;
        worst_fp = to_string(r.fp);
      }
    }
    std::printf("%s %-10s %2zu FPs, mean |moved|/|target| %.2f, %d off by > 10%%, worst %.0f%% at %s\n",
                GetParam().c_str(), name.c_str(), rows.size(), rows.empty() ? 0.0 : ratio / rows.size(), bad,
                100 * worst, worst_fp.c_str());
    total_bad += bad;
    total_rows += static_cast<int>(rows.size());
  }
  std::printf("%s: %d of %d combined-FAP rows off by more than 10%%\n", GetParam().c_str(), total_bad, total_rows);
  const CombinedRatchet* ratchet = nullptr;
  for (const CombinedRatchet& r : kCombinedRatchet)
    if (GetParam() == r.face) ratchet = &r;
  ASSERT_NE(ratchet, nullptr) << "no ratchet for " << GetParam();
  EXPECT_LE(total_bad, ratchet->max_bad) << GetParam() << ": more combined-FAP rows off by > 10% than the ratchet";
  EXPECT_GE(total_rows, ratchet->min_rows) << GetParam();
  if (total_bad < ratchet->max_bad)
    std::printf("%s: ratchet can be lowered to %d (kCombinedRatchet)\n", GetParam().c_str(), total_bad);
}

// `fbaplayer eval FACE --json`: one object per FAP and sign with exactly the
// keys of issue 6, agreeing with evaluate_fap_fidelity.
TEST(FapFidelityCli, JsonHasTheIssueFormat) {
  FBA_REQUIRE_SAMPLE_FACES();
  const std::string face = eval::sample_face_path(fba::test::source_dir(), "mediapipe").string();
  // stderr (progress, notes) dropped: stdout is the JSON.
  const test::CliRun r = test::run_fbaplayer("eval " + test::quote(face) + " --json 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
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
    ASSERT_EQ(o.size(), rows[i].reason.empty() ? 11u : 12u) << o.dump();
    for (const char* key :
         {"fap", "name", "fp", "value", "target", "moved", "cosine", "ok", "muscle_share", "drive", "drive_note"})
      EXPECT_TRUE(o.contains(key)) << key;
    EXPECT_EQ(o["drive_note"].get<std::string>(), rows[i].drive_note);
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
