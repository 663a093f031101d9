// fbaplayer info / convert: exit codes (0 done, 1 input rejected, 2 usage), messages,
// and no partial output after a failure.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace fs = std::filesystem;

namespace {

using fba::test::CliRun;
CliRun run(const std::string& args) { return fba::test::run_fbaplayer(args); }

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("fba_test_cli_text_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

const std::string kJoy = (fba::test::source_dir() / "samples/streams/joy.fap").string();

TEST(CliText, InfoDescribesASampleStream) {
  CliRun r = run("info " + kJoy);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("frames:      108"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frame rate:  25 fps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("duration:    4.320 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("open_jaw"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("groups used: 2(16/16)"), std::string::npos) << r.out;
}

TEST(CliText, HelpAndUsageErrors) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("info --help").code, 0);
  EXPECT_EQ(run("convert --help").code, 0);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("no-such-command").code, 2);
  CliRun r = run("info --bogus " + kJoy);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("error: unknown option --bogus"), std::string::npos) << r.out;
}

TEST(CliText, BadInputExitsOneWithFileAndLine) {
  const fs::path bad = temp_dir() / "bad.fap";
  { std::ofstream(bad) << "2.1 x 25 1\n0 0 1\n"; }
  CliRun r = run("info " + bad.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("error: " + bad.string() + ":2: mask line has 3 flags"), std::string::npos) << r.out;
  CliRun missing = run("info /nonexistent/x.fap");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("cannot open"), std::string::npos);
}

TEST(CliText, ConvertLeavesNoPartialOutput) {
  const fs::path dir = temp_dir();
  const fs::path bad = dir / "truncated.fap";
  std::string text;
  {
    std::ifstream in(kJoy);
    std::string line;
    for (int i = 0; i < 41 && std::getline(in, line); ++i) text += line + "\n";  // header + 20 frames
  }
  { std::ofstream(bad) << text; }  // header says 108 frames, file has fewer
  const fs::path out = dir / "out.fap";
  fs::remove(out);
  CliRun r = run("convert " + bad.string() + " " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("header declares 108 frames"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();

  CliRun ok = run("convert " + kJoy + " " + out.string());
  ASSERT_EQ(ok.code, 0) << ok.out;
  CliRun again = run("info " + out.string());
  EXPECT_EQ(again.code, 0);
  EXPECT_NE(again.out.find("frames:      108"), std::string::npos);
}

}  // namespace
