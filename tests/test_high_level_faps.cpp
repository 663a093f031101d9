// FAP 1 / FAP 2: default tables, blending, profile files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "codec/fap_profiles.h"
#include "fba/standard/high_level_faps.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

double norm(const FapProfile& p) {
  double s = 0;
  for (double v : p.value) s += v * v;
  return std::sqrt(s);
}

TEST(HighLevelFaps, DefaultTableShape) {
  const HighLevelTable& t = default_high_level_table();
  EXPECT_EQ(norm(t.visemes[0]), 0.0);
  EXPECT_EQ(norm(t.expressions[0]), 0.0);
  for (int k = 1; k < kNumVisemes; ++k) {
    EXPECT_GT(norm(t.visemes[k]), 0.0) << viseme_name(k);
    EXPECT_EQ(t.visemes[k].name, viseme_name(k));
    EXPECT_EQ(t.visemes[k].value[0], 0.0);
    EXPECT_EQ(t.visemes[k].value[1], 0.0);
  }
  for (int k = 1; k < kNumExpressions; ++k) {
    EXPECT_GT(norm(t.expressions[k]), 0.0) << expression_name(k);
    EXPECT_EQ(t.expressions[k].name, expression_name(k));
  }
  // Every profile value is inside the FAP's default I range.
  auto check = [](const FapProfile& p) {
    for (int n = 3; n <= kNumFaps; ++n)
      EXPECT_LE(std::abs(p.value[n - 1]), fap_info(n).i_max) << p.name << " FAP " << n;
  };
  for (const auto& p : t.visemes) check(p);
  for (const auto& p : t.expressions) check(p);
}

// The standard's descriptions (spec §1.5), checked on the FAP signs.
TEST(HighLevelFaps, ExpressionsFollowTheStandardDescriptions) {
  const HighLevelTable& t = default_high_level_table();
  auto v = [&](int e, int fap) { return t.expressions[e].value[fap - 1]; };
  // joy: mouth corners up and back.
  EXPECT_GT(v(1, 12), 0);
  EXPECT_GT(v(1, 13), 0);
  EXPECT_GT(v(1, 6), 0);
  // sadness: inner brows up, eyes slightly closed, corners down.
  EXPECT_GT(v(2, 31), 0);
  EXPECT_GT(v(2, 19), 0);
  EXPECT_LT(v(2, 12), 0);
  // anger: inner brows down and together (squeeze +), eyes open.
  EXPECT_LT(v(3, 31), 0);
  EXPECT_GT(v(3, 37), 0);
  EXPECT_LE(v(3, 19), 0);
  // fear: brows raised and together, inner up, eyes wide.
  EXPECT_GT(v(4, 31), 0);
  EXPECT_GT(v(4, 33), 0);
  EXPECT_GT(v(4, 37), 0);
  EXPECT_LT(v(4, 19), 0);
  // disgust: upper lip raised (lower_t_* negative), asymmetric.
  EXPECT_LT(v(5, 8), 0);
  EXPECT_NE(v(5, 8), v(5, 9));
  // surprise: brows raised, upper lids open, jaw open.
  for (int f : {31, 33, 35}) EXPECT_GT(v(6, f), 0) << f;
  EXPECT_LT(v(6, 19), 0);
  EXPECT_GT(v(6, 3), 0);
}

TEST(HighLevelFaps, VisemeBlendFollowsTheStandard) {
  const HighLevelTable& t = default_high_level_table();
  const int aa = 10, ou = 14;
  for (int blend : {0, 1, 32, 62, 63}) {
    FapValues out;
    out.set(3, 25.0);  // a low-level value that the viseme adds to
    out.viseme = Viseme{aa, ou, blend, 0};
    add_high_level_faps(t, &out);
    const double w1 = blend / 63.0;
    for (int n = 3; n <= kNumFaps; ++n) {
      const double expect = (n == 3 ? 25.0 : 0.0) + w1 * t.visemes[aa].value[n - 1] +
                            (1 - w1) * t.visemes[ou].value[n - 1];
      EXPECT_NEAR(out.get(n), expect, 1e-9) << "blend " << blend << " FAP " << n;
    }
  }
  // blend 0 is exactly viseme 2, blend 63 exactly viseme 1.
  FapValues a;
  a.viseme = Viseme{aa, ou, 0, 0};
  add_high_level_faps(t, &a);
  EXPECT_EQ(a.get(3), t.visemes[ou].value[2]);
  FapValues b;
  b.viseme = Viseme{aa, ou, 63, 0};
  add_high_level_faps(t, &b);
  EXPECT_EQ(b.get(3), t.visemes[aa].value[2]);
}

TEST(HighLevelFaps, ExpressionIntensities) {
  const HighLevelTable& t = default_high_level_table();
  FapValues out;
  out.expression = Expression{1, 63, 6, 21, 0, 0};
  add_high_level_faps(t, &out);
  for (int n = 3; n <= kNumFaps; ++n)
    EXPECT_NEAR(out.get(n), t.expressions[1].value[n - 1] + t.expressions[6].value[n - 1] / 3.0, 1e-9);
  // Out-of-range selects do nothing; intensities clamp to 63.
  FapValues bad;
  bad.expression = Expression{9, 63, -1, 63, 0, 0};
  bad.viseme = Viseme{15, -3, 70, 0};
  add_high_level_faps(t, &bad);
  for (int n = 3; n <= kNumFaps; ++n) EXPECT_EQ(bad.get(n), 0.0);
  FapValues loud;
  loud.expression = Expression{2, 500, 0, 0, 0, 0};
  add_high_level_faps(t, &loud);
  EXPECT_EQ(loud.get(31), t.expressions[2].value[30]);
}

std::filesystem::path temp_path(const char* name) {
  return std::filesystem::path(FBA_BINARY_DIR) / name;
}

TEST(FapProfiles, SaveLoadRoundTrip) {
  const HighLevelTable& d = default_high_level_table();
  for (auto kind : {codec::ProfileKind::kViseme, codec::ProfileKind::kExpression}) {
    const auto path = temp_path(kind == codec::ProfileKind::kViseme ? "test_visemes.fap" : "test_expr.fap");
    ASSERT_TRUE(codec::save_fap_profiles(path.string(), kind, d)) << path;
    HighLevelTable loaded;  // all zero
    Status s = codec::load_fap_profiles(path.string(), kind, &loaded);
    ASSERT_TRUE(s) << s.message;
    const auto& a = kind == codec::ProfileKind::kViseme ? std::vector<FapProfile>(d.visemes.begin(), d.visemes.end())
                                                        : std::vector<FapProfile>(d.expressions.begin(), d.expressions.end());
    const auto& b = kind == codec::ProfileKind::kViseme ? std::vector<FapProfile>(loaded.visemes.begin(), loaded.visemes.end())
                                                        : std::vector<FapProfile>(loaded.expressions.begin(), loaded.expressions.end());
    for (size_t k = 1; k < a.size(); ++k) {
      EXPECT_EQ(b[k].name, a[k].name);
      for (int i = 2; i < kNumFaps; ++i) EXPECT_EQ(b[k].value[i], std::round(a[k].value[i])) << a[k].name << " " << i + 1;
    }
    std::filesystem::remove(path);
  }
}

TEST(FapProfiles, PartialFileOverridesOnlyItsFrames) {
  const auto path = temp_path("test_partial_expr.fap");
  {
    std::ofstream f(path);
    f << "2.1 my_expressions 25 1\n";
    std::string mask(68 * 2, ' ');
    for (int i = 0; i < 68; ++i) mask[2 * i] = (i + 1 == 3 || i + 1 == 31) ? '1' : '0';
    f << mask << "\n3 100 -250\n";
  }
  HighLevelTable t = default_high_level_table();
  Status s = codec::load_fap_profiles(path.string(), codec::ProfileKind::kExpression, &t);
  ASSERT_TRUE(s) << s.message;
  EXPECT_EQ(t.expressions[3].name, "anger");
  EXPECT_EQ(t.expressions[3].value[2], 100);
  EXPECT_EQ(t.expressions[3].value[30], -250);
  EXPECT_EQ(t.expressions[3].value[36], 0);  // was 220 in the default: the frame replaces the whole profile
  EXPECT_EQ(t.expressions[1].value[11], default_high_level_table().expressions[1].value[11]);
  std::filesystem::remove(path);
}

TEST(FapProfiles, Errors) {
  HighLevelTable t = default_high_level_table();
  Status s = codec::load_fap_profiles("/nonexistent/x.fap", codec::ProfileKind::kViseme, &t);
  EXPECT_EQ(s.code, Errc::kIoError);
  const auto path = temp_path("test_bad_profiles.fap");
  {
    std::ofstream f(path);
    f << "2.1 x 25 1\n";
    for (int i = 0; i < 68; ++i) f << (i == 2 ? "1 " : "0 ");
    f << "\n9 100\n";  // expression 9 does not exist
  }
  s = codec::load_fap_profiles(path.string(), codec::ProfileKind::kExpression, &t);
  EXPECT_EQ(s.code, Errc::kOutOfRange);
  EXPECT_NE(s.message.find("frame 9"), std::string::npos) << s.message;
  // Same file as visemes is fine (9 = nn).
  s = codec::load_fap_profiles(path.string(), codec::ProfileKind::kViseme, &t);
  EXPECT_TRUE(s) << s.message;
  EXPECT_EQ(t.visemes[9].value[2], 100);
  std::filesystem::remove(path);
}

// The Crystal TTVS file the default expressions come from is readable as a
// profile file (its frame order is its own: 0 anger .. 5 joy, 6 neutral).
TEST(FapProfiles, ReadsCrystalBasicEmotions) {
  FBA_REQUIRE_SHARED();
  const auto path = fba::test::shared_dir() / "data/fap/crystal-ttvs/7_basic_emotion.fap";
  HighLevelTable t;
  std::vector<std::string> warnings;
  Status s = codec::load_fap_profiles(path.string(), codec::ProfileKind::kExpression, &t, &warnings);
  ASSERT_TRUE(s) << s.message;
  EXPECT_FALSE(warnings.empty());  // floats rounded
  // Frame 5 (joy in that file) raises the lip corners by 353 like our default joy.
  EXPECT_EQ(t.expressions[5].value[11], 353);
  EXPECT_EQ(default_high_level_table().expressions[1].value[11], 353);
}

}  // namespace
}  // namespace fba
