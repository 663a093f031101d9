// The command line with bodies: render plays .bap, .fba with a body part and
// .fap + --bap on the bundled body (face and body); info describes BAPs by joint and
// degrees; export -o X.bvh; bad combinations are usage errors.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_run.h"
#include "tests/support/sample_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;

TEST(BodyCli, RenderInfoExport) {
  FBA_REQUIRE_SHARED();
  const fs::path dir = fs::temp_directory_path() / ("fba_test_body_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string conf = (test::shared_dir() / "conformance/fba").string();
  const std::string perf = conf + "/streams/perfumist_basicMotion.FBA";
  // A body-only .fba plays on the bundled body by default.
  auto r = test::run_fbaplayer("render '" + perf + "' -o '" + (dir / "perf").string() + "' --frames 0:2 --size 64x96 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::is_regular_file(dir / "perf/frame_00002.png"));
  // A .bap alone, upper-body view.
  r = test::run_fbaplayer("render '" + conf + "/expected/yes_0.bap' --view upper --sheet '" + (dir / "yes.png").string() +
                          "' --size 64x64 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::is_regular_file(dir / "yes.png"));
  // .fap + --bap on a body given explicitly.
  r = test::run_fbaplayer("render '" + conf + "/expected/yes_0.fap' --bap '" + conf + "/expected/yes_0.bap' --body '" +
                          test::sample_body_path().string() + "' --frames 0:0 -o '" +
                          (dir / "fb").string() + "' --size 64x64 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  // A stream with face and body parts plays both on the bundled body by default;
  // --body on a face-only stream plays its face on the body. Unknown view or
  // convention: usage errors (exit 2).
  r = test::run_fbaplayer("render '" + conf + "/streams/angry_0.fba' --view face --frames 30:30 -o '" + (dir / "angry").string() +
                          "' --size 64x64");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("makehuman.glb"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("not played"), std::string::npos) << r.out;
  EXPECT_EQ(test::run_fbaplayer("render '" + conf + "/expected/headmotion_long.fap' --body '" +
                                test::sample_body_path().string() + "' --frames 0:0 -o '" +
                                (dir / "hm").string() + "' --size 64x64 --quiet")
                .code,
            0);
  EXPECT_TRUE(fs::is_regular_file(dir / "hm/frame_00000.png"));
  EXPECT_EQ(test::run_fbaplayer("render '" + perf + "' --view feet -o '" + (dir / "x").string() + "'").code, 2);
  EXPECT_EQ(test::run_fbaplayer("render '" + perf + "' --bap-convention maya -o '" + (dir / "x").string() + "'").code, 2);
  // info: names, joints and degrees.
  r = test::run_fbaplayer("info '" + perf + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("l_wrist_twisting             l_wrist              -Y"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-0.4..28.9 deg"), std::string::npos) << r.out;  // BAP 46, spec §4.2
  EXPECT_NE(r.out.find("joints moved (a BAP value other than 0): 14"), std::string::npos) << r.out;
  // export -o X.bvh
  r = test::run_fbaplayer("export '" + perf + "' -o '" + (dir / "perf.bvh").string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("321 frames, 69 joints"), std::string::npos) << r.out;
  // conform plays the body part of the 5 body streams on the bundled body.
  r = test::run_fbaplayer("conform '" + conf + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  std::size_t with_body = 0;
  for (auto p = r.out.find("+ body)"); p != std::string::npos; p = r.out.find("+ body)", p + 1)) ++with_body;
  EXPECT_EQ(with_body, 5u) << r.out;
  // eval --body: every rotation BAP measured on the posed sample body, both conventions.
  for (const char* c : {"visage", "greta"}) {
    r = test::run_fbaplayer("eval --body '" + test::sample_body_path().string() + "' --bap-convention " + c);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("366 BAP rows, 51 mirror pairs"), std::string::npos) << r.out;  // 183 rotation BAPs, +-
    EXPECT_NE(r.out.find("joints the body lacks (20): l_subtalar"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\n0 failed"), std::string::npos) << r.out;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fba
