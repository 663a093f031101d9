// The command line with BAP dialects and extension BAPs: info says the
// dialect (recognised or given) and reports ranges in its unit; render and
// export warn when they recognise VREng's dialect and when extension BAPs are
// set that the body gives no meaning to; convert and encode rewrite VREng
// values in MPEG-4 units; bad widths are rejected with file:line (exit 1), bad
// option values are usage errors (exit 2).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "codec/bap_text.h"
#include "fba/body/body.h"
#include "player/io/body_gltf.h"
#include "tests/support/cli_run.h"
#include "tests/support/sample_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_fbaplayer;

std::string data(const char* name) { return quote(test::source_dir() / "tests/data/bap" / name); }

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// Runs fbaplayer with `args`: exit code 0, every `want` in its output (stdout + stderr), no `absent`.
void expect_output(const std::string& args, std::initializer_list<std::string> want, std::initializer_list<std::string> absent = {}) {
  const test::CliRun r = run_fbaplayer(args);
  EXPECT_EQ(r.code, 0) << args << "\n" << r.out;
  for (const std::string& w : want) EXPECT_TRUE(has(r.out, w)) << "missing '" << w << "' in: " << args << "\n" << r.out;
  for (const std::string& w : absent) EXPECT_FALSE(has(r.out, w)) << "unexpected '" << w << "' in: " << args << "\n" << r.out;
}

class BapDialectCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fba_test_bap_dialect_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(BapDialectCli, InfoSaysTheDialect) {
  auto r = run_fbaplayer("info " + data("vreng_sit.bap"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "mask lines:  186 flags")) << r.out;
  EXPECT_TRUE(has(r.out, "BAP dialect: vreng 3.2 (rotations value/555 deg, translations value/300 m), recognised from the file")) << r.out;
  EXPECT_TRUE(has(r.out, "warning: ")) << r.out;
  EXPECT_TRUE(has(r.out, "vreng_sit.bap:4: a 3.2 header over 186-flag mask lines is VREng's: read as VREng 3.2 (value/555 deg")) << r.out;
  EXPECT_TRUE(has(r.out, "-90.1..0.0 deg")) << r.out;  // BAP 4: -50000/555 deg
  EXPECT_TRUE(has(r.out, "-300..0 mm")) << r.out;      // BAP 181: -90/300 m
  r = run_fbaplayer("info --bap-dialect mpeg4 " + data("vreng_sit.bap"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "BAP dialect: mpeg4 (rotations 1e-5 rad, translations 1 mm), given by --bap-dialect")) << r.out;
  EXPECT_FALSE(has(r.out, "warning")) << r.out;
  EXPECT_TRUE(has(r.out, "-28.6..0.0 deg")) << r.out;
  r = run_fbaplayer("info " + data("mpeg4_pivot.bap"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "BAP dialect: mpeg4")) << r.out;
  EXPECT_FALSE(has(r.out, "warning")) << r.out;
  r = run_fbaplayer("info --json " + data("vreng_pivot.bap") + " " + data("mpeg4_pivot.bap"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto second = r.out.find('\n');  // one line per file, keys sorted
  ASSERT_NE(second, std::string::npos) << r.out;
  const std::string first_line = r.out.substr(0, second), second_line = r.out.substr(second);
  EXPECT_TRUE(has(first_line, "\"bap_dialect\":\"vreng\"") && has(first_line, "\"bap_mask_flags\":186")) << r.out;
  EXPECT_TRUE(has(second_line, "\"bap_dialect\":\"mpeg4\"") && has(second_line, "\"bap_mask_flags\":296")) << r.out;
  // Extension BAPs listed with their raw ranges.
  r = run_fbaplayer("info " + data("extension.bap"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "extension BAPs (187-296, meaning defined by the body): 2 masked, set (a value other than 0): 190 (0..157080) 250 (-2000..0)"))
      << r.out;
  r = run_fbaplayer("info --json " + data("extension.bap"));
  EXPECT_TRUE(has(r.out, "\"extension_baps_set\":[190,250]")) << r.out;
  // Rejected widths (exit 1, file:line) and bad option values (exit 2).
  r = run_fbaplayer("info " + data("bad_width.bap"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "bad_width.bap:3: mask line has 200 flags, expected 296 (BAP 3.2) or 186 (VREng's 3.2)")) << r.out;
  EXPECT_EQ(run_fbaplayer("info --bap-dialect visage " + data("vreng_sit.bap")).code, 2);
  EXPECT_EQ(run_fbaplayer("render " + data("vreng_sit.bap") + " --bap-dialect 3.2 -o " + quote(dir_ / "x")).code, 2);
}

TEST_F(BapDialectCli, RenderAndExportWarn) {
  // Recognised on render and export, said once; --bap-dialect silences it.
  auto r = run_fbaplayer("render " + data("vreng_sit.bap") + " --bap-convention greta --frames 18:18 --size 48x64 -o " +
                         quote(dir_ / "sit"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "read as VREng 3.2 (value/555 deg")) << r.out;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "sit/frame_00018.png"));
  expect_output("export " + data("vreng_sit.bap") + " -o " + quote(dir_ / "sit.bvh"),
                {"read as VREng 3.2 (value/555 deg", "(visage, vreng)"});
  expect_output("export " + data("vreng_sit.bap") + " --bap-dialect mpeg4 -o " + quote(dir_ / "sit2.bvh"), {"(visage, mpeg4)"},
                {"warning"});
  // Extension BAPs set on the bundled body (no mapping): one warning naming them.
  expect_output("render " + data("extension.bap") + " --size 48x64 -o " + quote(dir_ / "ext"),
                {"extension BAPs 190 (frame 1), 250 (frame 1) are set but body",
                 "defines no meaning for them (extras.mpeg4.body.extension_baps); they are ignored"});
  expect_output("export " + data("extension.bap") + " -o " + quote(dir_ / "ext.bvh"), {"extension BAPs 190 (frame 1), 250 (frame 1) are set"});
  // A body that maps 190: only 250 is left.
  Body body;
  const Status ls = test::load_sample_body(&body);
  ASSERT_TRUE(ls.ok()) << ls.message;
  body.extension_baps.push_back({190, body.find_joint("l_elbow"), glm::vec3(1, 0, 0)});
  const fs::path mapped = dir_ / "mapped.glb";
  ASSERT_TRUE(player::write_gltf_body(body, mapped.string()).ok());
  expect_output("render " + data("extension.bap") + " --body " + quote(mapped) + " --size 48x64 -o " + quote(dir_ / "ext2"),
                {"extension BAP 250 (frame 1) is set"}, {"190 (frame"});
  expect_output("body " + quote(mapped), {"extension BAPs the body defines (1): 190 -> l_elbow (1 0 0)"});
}

TEST_F(BapDialectCli, ConvertAndEncodeRewriteInMpeg4Units) {
  const fs::path out = dir_ / "sit_mpeg4.bap";
  auto r = run_fbaplayer("convert " + data("vreng_sit.bap") + " " + quote(out));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "values rewritten from vreng 3.2")) << r.out;
  codec::BapTextReader reader;
  ASSERT_TRUE(reader.open(out.string()).ok()) << reader.status().message;
  EXPECT_EQ(reader.layout().mask_flags, 296);
  BapFrame f, last;
  while (reader.next_frame(&f)) last = f;
  const double pi = 3.14159265358979323846;
  EXPECT_EQ(last.get(4), static_cast<std::int32_t>(std::lround(-50000 * pi / 180.0 / 555.0 * 1e5)));
  EXPECT_EQ(last.get(181), -300);
  // Read back as MPEG-4, the same angle (to the rounding).
  r = run_fbaplayer("info " + quote(out));
  EXPECT_TRUE(has(r.out, "BAP dialect: mpeg4")) << r.out;
  EXPECT_TRUE(has(r.out, "-90.1..0.0 deg")) << r.out;
  // Encode: the bitstream carries MPEG-4 units.
  const fs::path fba = dir_ / "sit.fba", back = dir_ / "back.bap";
  r = run_fbaplayer("encode " + data("vreng_sit.bap") + " -o " + quote(fba));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "BAP values rewritten from vreng 3.2")) << r.out;
  r = run_fbaplayer("decode " + quote(fba) + " -o " + quote(back));
  ASSERT_EQ(r.code, 0) << r.out;
  codec::BapTextReader decoded;
  ASSERT_TRUE(decoded.open(back.string()).ok()) << decoded.status().message;
  while (decoded.next_frame(&f)) last = f;
  // Within the quantiser (bap_quant 1): far from the unscaled -50000 / -90.
  EXPECT_NEAR(last.get(4), -50000 * pi / 180.0 / 555.0 * 1e5, 1000.0);
  EXPECT_NEAR(last.get(181), -300, 5.0);
}

}  // namespace
}  // namespace fba
