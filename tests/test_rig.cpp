// The Rig built on MediaPipe: asserts only that build_rig succeeds, and prints
// the build time, every field with its vertex count and every FAP's drive (a
// listing to read, not a check of the rig's behaviour).
#include <chrono>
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

TEST(Rig, BuildsOnMediapipeAndPrints) {
  FBA_REQUIRE_SHARED();
  Face face;
  ASSERT_TRUE(test::load_mediapipe(&face));
  Rig rig;
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = build_rig(face, RigOptions{}, &rig);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(s.ok()) << s.message;
  std::printf("build %.1f ms, %zu fields\n", ms, rig.fields.size());
  for (const auto& f : rig.fields) std::printf("  %-32s %zu\n", f.name.c_str(), f.parts.empty() ? 0 : f.parts[0].vertices.size());
  for (int n = 3; n <= 68; ++n) std::printf("FAP %2d %-22s %s\n", n, fap_info(n).name, rig.drives[n - 1].note.c_str());
  for (const auto& note : rig.notes) std::printf("note: %s\n", note.c_str());
}

}  // namespace
}  // namespace fba
