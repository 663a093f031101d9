// The Rig on MediaPipe's canonical face from ../shared (its hand-placed FPs): it
// builds, and every FAP's drive is explained and well formed.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "fba/mapping/animate.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "tests/support/rig_test_faces.h"

namespace fba {
namespace {

// MediaPipe's canonical face from ../shared (hand-placed FPs, not the sample):
// the rig builds, drives every FAP the face can show (today's count as the
// floor: kMinDriven), and says for each FAP what drives it or why nothing does.
// Build time is a benchmark (tests/bench/bench_rig), not measured here.
TEST(Rig, BuildsOnMediapipeWithEveryDriveExplained) {
  FBA_REQUIRE_SHARED();
  Face face;
  ASSERT_TRUE(test::load_mediapipe(&face));
  Rig rig;
  const Status s = build_rig(face, RigOptions{}, &rig);
  ASSERT_TRUE(s.ok()) << s.message;
  constexpr int kMinDriven = 49;  // measured: 49 of 66 (no eyeballs 23-30, tongue 43-47, ears 65-68)
  // Measured: 122 before the corner muscles drove FAPs 12, 13, 59, 60 (two
  // deformers fewer), 120 until session 7's muscle rows (nostril compressor,
  // cheek puff, brows, the corners drawn in) left four more deformers unused.
  // The count falls as muscle rows replace deformers: lower it then.
  constexpr size_t kMinFields = 116;
  int driven = 0;
  for (int n = 3; n <= 68; ++n) {
    const FapDrive& d = rig.drives[n - 1];
    std::printf("FAP %2d %-22s %s\n", n, fap_info(n).name, d.note.c_str());
    EXPECT_FALSE(d.note.empty()) << "FAP " << n << ": no note on what drives it or why not";
    if (d.action == FapAction::kNone) continue;
    ++driven;
    if (d.action == FapAction::kFields) {
      EXPECT_FALSE(d.positive.empty()) << "FAP " << n << " drives fields but has no terms";
      for (const FapTerm& t : d.positive) {
        ASSERT_LT(t.field, rig.fields.size()) << "FAP " << n;
        EXPECT_TRUE(std::isfinite(t.gain) && t.gain != 0.0f) << "FAP " << n << " " << rig.fields[t.field].name;
      }
    }
  }
  for (const auto& note : rig.notes) std::printf("note: %s\n", note.c_str());
  std::printf("mediapipe: %d of 66 FAPs driven, %zu fields\n", driven, rig.fields.size());
  EXPECT_GE(driven, kMinDriven);
  EXPECT_GE(rig.fields.size(), kMinFields);
}

}  // namespace
}  // namespace fba
