// fbaplayer encode / decode / info for .fba: round trips through the command
// line, transcode identity with --like, exit codes, no partial output.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace fs = std::filesystem;

namespace {

using fba::test::CliRun;
CliRun run(const std::string& args) { return fba::test::run_fbaplayer(args); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("fba_test_cli_fba_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// The frames of a canonical text file (without its comment lines and header).
std::string body(const fs::path& p) {
  std::string s = slurp(p);
  while (!s.empty() && s[0] == '#') s = s.substr(s.find('\n') + 1);
  return s.substr(s.find('\n') + 1);
}

const fs::path kSamples = fba::test::source_dir() / "samples/streams";

TEST(CliFba, LosslessEncodeDecodeRoundTrip) {
  const fs::path d = temp_dir();
  const std::string fba = (d / "joy.fba").string(), back = (d / "joy.fap").string(),
                    canon = (d / "joy.canon.fap").string();
  CliRun r = run("encode " + (kSamples / "joy.fap").string() + " -o " + fba + " --quant 0");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("108 frames (1 intra)"), std::string::npos) << r.out;
  r = run("decode " + fba + " -o " + back);
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(run("convert " + (kSamples / "joy.fap").string() + " " + canon).code, 0);
  EXPECT_TRUE(body(back) == body(canon)) << "decode(encode(joy.fap)) differs from joy.fap";
  r = run("info " + fba);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("frames:      108 planes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fap_quant 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("open_jaw"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(CliFba, ShippedSamplesAreOurEncodingOfTheTextSamples) {
  const fs::path d = temp_dir();
  for (const char* n : {"joy", "anger", "fear", "basic_emotion", "7_basic_emotion"}) {
    const fs::path out = d / (std::string(n) + ".fba");
    CliRun r = run("encode " + (kSamples / (std::string(n) + ".fap")).string() + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(slurp(out) == slurp(kSamples / (std::string(n) + ".fba"))) << n << ": re-encode samples/streams";
  }
  fs::remove_all(d);
}

TEST(CliFba, TranscodeIdentityWithLike) {
  FBA_REQUIRE_SHARED();
  const fs::path d = temp_dir();
  const fs::path streams = fba::test::shared_dir() / "conformance/fba/streams";
  for (const char* n : {"angry_0.fba", "perfumist_basicMotion.FBA", "audio_es.lproj_vote-unlock.FBA"}) {
    const fs::path orig = streams / n;
    const std::string fap = (d / "x.fap").string(), bap = (d / "x.bap").string(), re = (d / "x.fba").string();
    fs::remove(fap);
    fs::remove(bap);
    CliRun r = run("decode " + orig.string() + " -o " + fap + " --bap " + bap);
    ASSERT_EQ(r.code, 0) << r.out;
    const bool body_only = std::string(n).find("perfumist") != std::string::npos;
    std::string in = body_only ? bap : fap;
    if (!body_only && fs::exists(bap)) in += " --bap " + bap;
    r = run("encode " + in + " -o " + re + " --like " + orig.string());
    ASSERT_EQ(r.code, 0) << n << ": " << r.out;
    EXPECT_TRUE(slurp(re) == slurp(orig)) << n << " is not reproduced byte for byte";
  }
  fs::remove_all(d);
}

TEST(CliFba, ErrorsLeaveNoOutput) {
  const fs::path d = temp_dir();
  const fs::path out = d / "never.fba";
  // fap_quant 0 cannot carry |v| > 1860 in an intra plane: fear.fap has head roll 4732 later,
  // so force intra planes everywhere.
  CliRun r = run("encode " + (kSamples / "fear.fap").string() + " -o " + out.string() + " --quant 0 --intra-every 1");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("error: frame "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("use a larger --quant"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  // A truncated stream: the decode fails with the bit offset and writes nothing.
  const std::string good = slurp(kSamples / "joy.fba");
  {
    std::ofstream t(d / "cut.fba", std::ios::binary);
    t << good.substr(0, good.size() / 2);
  }
  r = run("decode " + (d / "cut.fba").string() + " -o " + (d / "cut.fap").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("cut.fba: bit "), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "cut.fap"));
  EXPECT_EQ(run("encode " + (kSamples / "joy.fap").string() + " -o " + out.string() + " --quant 40").code, 2);
  EXPECT_EQ(run("decode " + (kSamples / "joy.fap").string() + " -o " + (d / "x.fap").string()).code, 1);
  EXPECT_EQ(run("encode --help").code, 0);
  EXPECT_EQ(run("decode --help").code, 0);
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(d);
}

}  // namespace
