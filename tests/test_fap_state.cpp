// FapState: held values, left/right interpolation, inner<->outer lip copying.
#include <gtest/gtest.h>

#include <random>

#include "fba/standard/fap_state.h"
#include "tests/support/random_seed.h"

namespace fba {
namespace {

TEST(FapState, StartsNeutral) {
  FapState s;
  FapValues v;
  v.value.fill(7.0);
  s.fill(&v);
  for (int n = 3; n <= kNumFaps; ++n) {
    EXPECT_EQ(s.value(n), 0) << n;
    EXPECT_FALSE(s.known(n)) << n;
    EXPECT_EQ(v.get(n), 0.0) << n;
  }
  EXPECT_EQ(s.viseme(), Viseme{});
  EXPECT_EQ(s.expression(), Expression{});
}

TEST(FapState, UnmaskedFapKeepsItsLastValue) {
  FapState s(FapStateOptions{false, false});
  FapFrame a;
  a.set(3, 400);
  a.set(31, -120);
  s.apply(a);
  FapFrame b;  // only FAP 31 this time
  b.frame_number = 1;
  b.set(31, 55);
  s.apply(b);
  EXPECT_EQ(s.value(3), 400);
  EXPECT_EQ(s.value(31), 55);
  EXPECT_EQ(s.value(32), 0);  // interpolation off: the twin stays neutral
  FapFrame empty;
  empty.frame_number = 2;
  s.apply(empty);
  EXPECT_EQ(s.value(3), 400);
  EXPECT_EQ(s.value(31), 55);
  s.reset();
  EXPECT_EQ(s.value(3), 0);
}

TEST(FapState, LeftRightInterpolationCopiesTheMaskedSide) {
  FapState s;  // defaults: left/right on, lips off
  ASSERT_TRUE(s.options().interpolate_left_right);
  ASSERT_FALSE(s.options().copy_inner_outer_lips);
  FapFrame f;
  f.set(12, 150);  // raise_l_cornerlip only
  f.set(37, -30);
  f.set(3, 200);   // no twin
  s.apply(f);
  EXPECT_EQ(s.value(13), 150);
  EXPECT_EQ(s.value(38), -30);
  EXPECT_TRUE(s.known(13));
  EXPECT_EQ(s.value(59), 0);  // lips off: no outer copy
  // Both sides present: each keeps its own value.
  FapFrame g;
  g.set(12, 10);
  g.set(13, -20);
  s.apply(g);
  EXPECT_EQ(s.value(12), 10);
  EXPECT_EQ(s.value(13), -20);
  // Only the right side now: copied to the left (the held left value is replaced).
  FapFrame h;
  h.set(13, 77);
  s.apply(h);
  EXPECT_EQ(s.value(12), 77);
}

TEST(FapState, EveryTwinPairIsInterpolatedBothWays) {
  for (int n = 3; n <= kNumFaps; ++n) {
    const int twin = fap_info(n).twin;
    if (twin == 0) continue;
    EXPECT_EQ(fap_info(twin).twin, n);
    FapState s;
    FapFrame f;
    f.set(n, 100 + n);
    s.apply(f);
    EXPECT_EQ(s.value(twin), 100 + n) << "FAP " << n << " -> " << twin;
  }
}

TEST(FapState, InnerOuterLipCopying) {
  FapState s(FapStateOptions{true, true});
  FapFrame f;
  f.set(4, -90);   // inner top middle -> outer 51
  f.set(57, 33);   // outer bottom left -> inner 10, and by left/right to 58, 11
  f.set(12, 120);  // inner corner raise -> 59 (one way), 13, 60
  s.apply(f);
  EXPECT_EQ(s.value(51), -90);
  EXPECT_EQ(s.value(10), 33);
  EXPECT_EQ(s.value(58), 33);
  EXPECT_EQ(s.value(11), 33);
  EXPECT_EQ(s.value(59), 120);
  EXPECT_EQ(s.value(13), 120);
  EXPECT_EQ(s.value(60), 120);
  // Corner raise is inner -> outer only.
  FapState t(FapStateOptions{false, true});
  FapFrame g;
  g.set(59, 50);
  t.apply(g);
  EXPECT_EQ(t.value(12), 0);
  // A FAP present in the frame is never overwritten by a copy.
  FapFrame h;
  h.set(5, 10);
  h.set(52, -10);
  t.apply(h);
  EXPECT_EQ(t.value(5), 10);
  EXPECT_EQ(t.value(52), -10);
}

TEST(FapState, HighLevelParametersAreHeld) {
  FapState s;
  FapFrame f;
  f.mask[0] = true;
  f.viseme = Viseme{10, 3, 40, 0};
  f.mask[1] = true;
  f.expression = Expression{1, 63, 0, 0, 0, 0};
  s.apply(f);
  FapFrame g;
  g.set(3, 5);
  s.apply(g);
  FapValues v;
  s.fill(&v);
  EXPECT_EQ(v.viseme, (Viseme{10, 3, 40, 0}));
  EXPECT_EQ(v.expression.expression_select1, 1);
  EXPECT_EQ(v.get(3), 5.0);
}

// Random frames: the state equals a straightforward model of "last value seen,
// then twin copy of this frame's lone sides".
TEST(FapState, RandomFramesMatchModel) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  FapState s;
  std::array<int, kNumFaps> model{};
  for (int k = 0; k < 500; ++k) {
    FapFrame f;
    f.frame_number = k;
    for (int n = 3; n <= kNumFaps; ++n)
      if (rng() % 4 == 0) f.set(n, static_cast<int>(rng() % 2001) - 1000);
    for (int n = 3; n <= kNumFaps; ++n)
      if (f.has(n)) model[n - 1] = f.get(n);
    for (int n = 3; n <= kNumFaps; ++n) {
      const int t = fap_info(n).twin;
      if (t && f.has(n) && !f.has(t)) model[t - 1] = f.get(n);
    }
    s.apply(f);
    for (int n = 3; n <= kNumFaps; ++n) ASSERT_EQ(s.value(n), model[n - 1]) << "seed " << seed << " frame " << k << " FAP " << n;
  }
}

}  // namespace
}  // namespace fba
