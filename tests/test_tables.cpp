// Spot checks of the FAP and FP tables against shared/spec/mpeg4-fba.md §1.1, §1.3, §3.
#include <set>

#include <gtest/gtest.h>

#include "fba/standard/fap_table.h"
#include "fba/standard/fapu.h"
#include "fba/standard/feature_points.h"

namespace fba {
namespace {

TEST(FapTable, SpotChecksAgainstSpec) {
  const FapInfo& jaw = fap_info(3);
  EXPECT_STREQ(jaw.name, "open_jaw");
  EXPECT_EQ(jaw.unit, FapuKind::kMNS);
  EXPECT_EQ(jaw.fp, (FpId{2, 1}));
  EXPECT_EQ(jaw.axis, Axis::kY);
  EXPECT_EQ(jaw.sign, -1);  // DOWN
  EXPECT_TRUE(jaw.unidirectional);
  EXPECT_EQ(jaw.qp, 4);
  EXPECT_EQ(jaw.i_max, 1080);
  EXPECT_EQ(jaw.p_max, 360);

  const FapInfo& corner = fap_info(12);  // raise_l_cornerlip lifts 2.4 by v*MNS
  EXPECT_STREQ(corner.name, "raise_l_cornerlip");
  EXPECT_EQ(corner.fp, (FpId{2, 4}));
  EXPECT_EQ(corner.sign, 1);
  EXPECT_EQ(corner.twin, 13);

  EXPECT_EQ(fap_info(19).unit, FapuKind::kIRISD);  // not Xface's MNS
  EXPECT_EQ(fap_info(23).qp, 128);
  EXPECT_EQ(fap_info(23).motion, Motion::kRotation);
  EXPECT_EQ(fap_info(48).qp, 170);
  EXPECT_EQ(fap_info(48).axis, Axis::kX);
  EXPECT_EQ(fap_info(49).axis, Axis::kY);
  EXPECT_EQ(fap_info(50).axis, Axis::kZ);
  EXPECT_EQ(fap_info(47).qp, 512);
  EXPECT_STREQ(fap_info(68).name, "pull_r_ear");
  EXPECT_EQ(fap_info(37).sign, -1);  // squeeze_l_eyebrow: towards the right (-X)
  EXPECT_EQ(fap_info(38).sign, 1);
  EXPECT_EQ(fap_info(64).sign, -1);  // bend_nose: RIGHT
  EXPECT_EQ(fap_info(15).unit, FapuKind::kMW);
}

TEST(FapTable, NumbersNamesAndTwinsAreConsistent) {
  std::set<std::string> names;
  for (int n = 1; n <= kNumFaps; ++n) {
    const FapInfo& f = fap_info(n);
    EXPECT_EQ(f.number, n);
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_EQ(fap_by_name(f.name), n);
    if (f.twin) {
      EXPECT_EQ(fap_info(f.twin).twin, n) << n;
      EXPECT_EQ(fap_info(f.twin).unit, f.unit) << n;
      EXPECT_EQ(fap_info(f.twin).qp, f.qp) << n;
      EXPECT_EQ(fp_info(f.fp).twin, fap_info(f.twin).fp) << n;
    }
    if (n >= 3) {
      EXPECT_TRUE(is_valid_fp(f.fp)) << n;
      EXPECT_GT(f.i_max, 0);
      EXPECT_GT(f.p_max, 0);
      EXPECT_LE(f.p_max, f.i_max);
    }
  }
  EXPECT_FALSE(fap_by_name("no_such_fap").has_value());
}

TEST(FapTable, GroupsMatchMaskIndex) {
  // mask_index[] = {0, 2, 18, 30, 38, 42, 47, 50, 60, 64, 68}; group sizes 2,16,12,8,4,5,3,10,4,4.
  const int sizes[] = {2, 16, 12, 8, 4, 5, 3, 10, 4, 4};
  int total = 0;
  for (int g = 1; g <= kNumFapGroups; ++g) {
    EXPECT_EQ(fap_group_size(g), sizes[g - 1]) << g;
    for (int n = fap_group_begin(g); n < fap_group_end(g); ++n) EXPECT_EQ(fap_info(n).group, g) << n;
    total += fap_group_size(g);
  }
  EXPECT_EQ(total, kNumFaps);
}

TEST(FeaturePoints, DenseIndexRoundTripsAndTwinsMirror) {
  EXPECT_EQ(fp_group_size(2), 14);
  EXPECT_EQ(fp_group_size(9), 15);
  EXPECT_EQ(fp_group_size(12), 0);
  int count = 0;
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const FpId id = fp_from_dense_index(d);
    EXPECT_EQ(fp_dense_index(id), d);
    const FpInfo& info = fp_info(id);
    EXPECT_EQ(fp_info(info.twin).twin, id) << to_string(id);
    if (info.side == Side::kCenter) {
      EXPECT_EQ(info.twin, id);
    }
    if (info.side == Side::kLeft) {
      EXPECT_EQ(fp_info(info.twin).side, Side::kRight);
    }
    ++count;
  }
  EXPECT_EQ(count, 84);
  EXPECT_EQ(fp_info({3, 7}).twin, (FpId{3, 12}));  // outer eye corners (paper Table 2)
  EXPECT_EQ(fp_info({9, 6}).side, Side::kRight);    // paper Table 1: right Nasalis 9.6
  EXPECT_EQ(parse_fp_id("10.8"), (FpId{10, 8}));
  EXPECT_FALSE(parse_fp_id("2.15").has_value());
  EXPECT_FALSE(parse_fp_id("1.1").has_value());
  EXPECT_FALSE(parse_fp_id("2.").has_value());
  EXPECT_FALSE(parse_fp_id("x2.1").has_value());
  EXPECT_EQ(to_string(FpId{11, 6}), "11.6");
}

TEST(Fapu, ComputesDistancesAndNamesMissingPoints) {
  // A toy face: eyes at y=4, nose bottom at y=0, mouth at y=-2.
  auto lookup = [](FpId id) -> std::optional<glm::dvec3> {
    if (id == FpId{3, 5}) return glm::dvec3(3, 4, 0);
    if (id == FpId{3, 6}) return glm::dvec3(-3, 4, 0);
    if (id == FpId{3, 1}) return glm::dvec3(3, 4.5, 0);
    if (id == FpId{3, 3}) return glm::dvec3(3, 3.5, 0);
    if (id == FpId{9, 15}) return glm::dvec3(0, 0, 1);
    if (id == FpId{2, 2}) return glm::dvec3(0, -2, 1);
    if (id == FpId{8, 3}) return glm::dvec3(2.5, -2, 1);
    if (id == FpId{8, 4}) return glm::dvec3(-2.5, -2, 1);
    return std::nullopt;
  };
  Fapu f;
  ASSERT_TRUE(compute_fapu(lookup, &f).ok());
  EXPECT_DOUBLE_EQ(f.es0, 6);
  EXPECT_DOUBLE_EQ(f.irisd0, 1);
  EXPECT_DOUBLE_EQ(f.ens0, 4);
  EXPECT_DOUBLE_EQ(f.mns0, 2);
  EXPECT_DOUBLE_EQ(f.mw0, 5);
  EXPECT_DOUBLE_EQ(f.unit(FapuKind::kMNS), 2.0 / 1024);
  EXPECT_DOUBLE_EQ(f.unit(FapuKind::kAU), 1e-5);

  auto partial = [&](FpId id) -> std::optional<glm::dvec3> {
    if (id == FpId{9, 15} || id == FpId{8, 4}) return std::nullopt;
    return lookup(id);
  };
  Status s = compute_fapu(partial, &f);
  EXPECT_EQ(s.code, Errc::kMissingFeaturePoint);
  EXPECT_NE(s.message.find("9.15"), std::string::npos);
  EXPECT_NE(s.message.find("8.4"), std::string::npos);

  auto mirrored = [&](FpId id) -> std::optional<glm::dvec3> {  // left/right swapped: ES0 < 0
    auto p = lookup(id);
    if (p) p->x = -p->x;
    return p;
  };
  s = compute_fapu(mirrored, &f);
  EXPECT_EQ(s.code, Errc::kInvalidMesh);
  EXPECT_NE(s.message.find("ES0"), std::string::npos);
}

}  // namespace
}  // namespace fba
