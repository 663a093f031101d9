// fbaplayer conform: decodes the real conformance streams against their
// reference decodes, reports the first difference of a broken reference,
// writes JUnit, and animates streams on a face.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "player/playback/conform.h"
#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace fs = std::filesystem;

namespace fba::player {
namespace {

using test::CliRun;
CliRun run(const std::string& args) { return test::run_fbaplayer(args); }

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("fba_test_conform_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(Conform, FindsStreamsAndTheirReferences) {
  FBA_REQUIRE_SHARED();
  std::vector<ConformCase> cases;
  ASSERT_TRUE(find_conform_cases((test::shared_dir() / "conformance/fba").string(), &cases).ok());
  ASSERT_EQ(cases.size(), 8u);
  for (const ConformCase& c : cases) {
    EXPECT_FALSE(c.expected_fap.empty() && c.expected_bap.empty()) << c.name;
    if (c.name == "perfumist_basicMotion.FBA") {  // body only
      EXPECT_TRUE(c.expected_fap.empty());
      EXPECT_FALSE(c.expected_bap.empty());
    }
  }
}

TEST(Conform, AllRealStreamsDecodeLikeTheirReferencesWithJUnit) {
  FBA_REQUIRE_SHARED();
  const fs::path junit = temp_dir() / "conform.xml";
  CliRun r = run("conform " + (test::shared_dir() / "conformance/fba").string() + " --no-animate --junit " +
                 junit.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("8 passed, 0 failed"), std::string::npos) << r.out;
  std::ifstream in(junit);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("tests=\"8\" failures=\"0\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"headmotion_long.fba\""), std::string::npos);
}

TEST(Conform, ABrokenReferenceFailsWithTheFirstDifference) {
  FBA_REQUIRE_SHARED();
  // A folder with one real stream and a reference whose frame 2 differs.
  const fs::path dir = temp_dir() / "broken";
  fs::create_directories(dir / "expected");
  const fs::path src = test::shared_dir() / "conformance/fba";
  fs::copy_file(src / "streams/yes_0.fba", dir / "yes_0.fba", fs::copy_options::overwrite_existing);
  std::ifstream in(src / "expected/yes_0.fap");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("\n2 ");
  ASSERT_NE(at, std::string::npos);
  const size_t begin = at + 3, end = text.find(' ', begin);
  const long v = std::stol(text.substr(begin, end - begin));
  text.replace(begin, end - begin, std::to_string(v + 7));
  std::ofstream(dir / "expected/yes_0.fap") << text;
  const fs::path junit = temp_dir() / "broken.xml";
  CliRun r = run("conform " + dir.string() + " --no-animate --junit " + junit.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL  yes_0.fba"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frame 2: FAP "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("expected " + std::to_string(v + 7) + ", got " + std::to_string(v)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 passed, 1 failed"), std::string::npos) << r.out;
  std::ifstream x(junit);
  std::string xml((std::istreambuf_iterator<char>(x)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<failure message=\"frame 2: FAP"), std::string::npos) << xml;
}

TEST(Conform, BadArguments) {
  EXPECT_EQ(run("conform").code, 2);
  EXPECT_EQ(run("conform /nonexistent/folder --no-animate").code, 1);
  EXPECT_EQ(run("conform --help").code, 0);
}

TEST(Conform, AnimatesRealStreamsOnASampleFace) {
  FBA_REQUIRE_SHARED();
  const fs::path face = test::source_dir() / "samples/faces/mediapipe.glb";
  ASSERT_TRUE(fs::exists(face)) << face;
  CliRun r = run("conform " + (test::shared_dir() / "conformance/fba").string() + " --face " + face.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("(decode + animation)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 passed, 0 failed"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace fba::player
