// The .fap / .bap text formats: every real file reads, quirks are accepted,
// each kind of bad input gets its file:line error, and read -> write -> read
// gives the same frames (byte-identical for canonical files).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "codec/bap_text.h"
#include "codec/fap_text.h"
#include "tests/support/shared_data.h"

namespace fs = std::filesystem;

namespace fba::codec {
namespace {

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

fs::path temp_path(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("fba_test_fap_text_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

struct ReadResult {
  std::vector<FapFrame> frames;
  Status status;
  std::vector<std::string> warnings;
  FapFileHeader header;
};

ReadResult read_fap(std::string_view text, const std::string& name = "t.fap") {
  ReadResult r;
  FapTextReader reader;
  r.status = reader.open_memory(text, name);
  if (!r.status.ok()) return r;
  r.header = reader.header();
  FapFrame f;
  while (reader.next_frame(&f)) r.frames.push_back(f);
  r.status = reader.status();
  r.warnings = reader.warnings();
  return r;
}

std::string mask_line(std::initializer_list<int> set_faps, int flags = 68) {
  std::string s;
  for (int i = 1; i <= flags; ++i) {
    bool on = false;
    for (int n : set_faps) on |= n == i;
    s += (i > 1 ? " " : "");
    s += on ? "1" : "0";
  }
  return s;
}

// A small valid file: FAP 1, 2, 3 and 48 in two frames.
std::string small_file() {
  const std::string m = mask_line({1, 2, 3, 48});
  return "2.1 small 25 2\n" + m + "\n0 1 2 32 0 3 40 4 10 1 0 120 -170\n" + m + "\n1 1 2 63 1 3 63 0 0 0 1 240 340\n";
}

void expect_error(std::string_view text, Errc code, const std::string& where, const std::string& what) {
  ReadResult r = read_fap(text);
  EXPECT_EQ(r.status.code, code) << r.status.message;
  EXPECT_NE(r.status.message.find(where), std::string::npos) << r.status.message;
  EXPECT_NE(r.status.message.find(what), std::string::npos) << r.status.message;
}

TEST(FapText, ReadsTheFieldsOfFap1And2AndLowLevelFaps) {
  ReadResult r = read_fap(small_file());
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.header.version, "2.1");
  EXPECT_EQ(r.header.name, "small");
  EXPECT_EQ(r.header.frame_rate, 25);
  ASSERT_EQ(r.frames.size(), 2u);
  const FapFrame& f = r.frames[0];
  EXPECT_TRUE(f.has(1) && f.has(2) && f.has(3) && f.has(48) && !f.has(4));
  EXPECT_EQ(f.viseme.viseme_select1, 1);
  EXPECT_EQ(f.viseme.viseme_select2, 2);
  EXPECT_EQ(f.viseme.viseme_blend, 32);
  EXPECT_EQ(f.viseme.viseme_def, 0);
  EXPECT_EQ(f.expression.expression_select1, 3);
  EXPECT_EQ(f.expression.expression_intensity1, 40);
  EXPECT_EQ(f.expression.expression_select2, 4);
  EXPECT_EQ(f.expression.expression_intensity2, 10);
  EXPECT_EQ(f.expression.init_face, 1);
  EXPECT_EQ(f.expression.expression_def, 0);
  EXPECT_EQ(f.get(3), 120);
  EXPECT_EQ(f.get(48), -170);
  EXPECT_EQ(r.frames[1].frame_number, 1);
  EXPECT_EQ(r.frames[1].get(48), 340);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(FapText, AcceptsTheQuirksOfRealFiles) {
  const std::string m = mask_line({3, 4});
  std::string text = "# a comment before the header\r\n"
                     "  2.1 AU Interpolation_1111.fap -25 3   \r\n"
                     "# between header and frame\r\n" +
                     mask_line({3, 4}, 69) + " \r\n" + "0 10.6 -3.5   # trailing comment\r\n\r\n" + m + "\r\n" +
                     "5 11 12\r\n" + "# between frames\n" + m + "\n" + "9 1 2";  // no final newline
  ReadResult r = read_fap(text);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.header.name, "AU Interpolation_1111.fap");  // spaces kept
  EXPECT_EQ(r.header.frame_rate, 25);                      // magnitude of -25
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.frames[0].get(3), 11);   // 10.6 rounds to 11
  EXPECT_EQ(r.frames[0].get(4), -4);   // -3.5 rounds half away from zero
  EXPECT_EQ(r.frames[1].frame_number, 5);  // frame numbers may skip
  EXPECT_EQ(r.frames[2].frame_number, 9);
  EXPECT_EQ(r.frames[2].get(4), 2);
  // One warning per kind: negative rate, 69 flags, floats.
  ASSERT_EQ(r.warnings.size(), 3u);
  std::string all;
  for (const auto& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("t.fap:2: negative frame rate"), std::string::npos) << all;
  EXPECT_NE(all.find("t.fap:4: mask line has 69 flags"), std::string::npos) << all;
  EXPECT_NE(all.find("t.fap:5: non-integer values are rounded"), std::string::npos) << all;
}

TEST(FapText, AcceptsVersions20And22) {
  for (const char* v : {"2.0", "2.2"}) {
    ReadResult r = read_fap(std::string(v) + " x 10 1\n" + mask_line({3}) + "\n0 5\n");
    EXPECT_TRUE(r.status.ok()) << v << ": " << r.status.message;
    EXPECT_TRUE(r.warnings.empty()) << v;
  }
  ReadResult r = read_fap("2.3 x 10 1\n" + mask_line({3}) + "\n0 5\n");
  EXPECT_TRUE(r.status.ok());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("unknown FAP version 2.3"), std::string::npos);
}

TEST(FapText, RejectsEachKindOfBadInput) {
  const std::string m = mask_line({3, 4});
  expect_error("", Errc::kTruncated, "t.fap", "empty file");
  expect_error("# only a comment\n\n", Errc::kTruncated, "t.fap", "empty file");
  expect_error("2.1 25 1\n", Errc::kSyntax, "t.fap:1:", "header has 3 fields");
  expect_error("3.1 x 25 1\n", Errc::kUnsupported, "t.fap:1:", "not a FAP file version");
  expect_error("two x 25 1\n", Errc::kSyntax, "t.fap:1:", "version 'two' is not a number");
  expect_error("2.1 x fast 1\n", Errc::kSyntax, "t.fap:1:", "frame rate 'fast'");
  expect_error("2.1 x 0 1\n", Errc::kOutOfRange, "t.fap:1:", "frame rate 0");
  expect_error("2.1 x 25 -1\n", Errc::kSyntax, "t.fap:1:", "number of frames");
  expect_error("2.1 x 25 1\n" + m + "\n0 1\n", Errc::kTruncated, "t.fap:3:", "1 values, the mask needs 2");
  expect_error("2.1 x 25 1\n" + m + "\n0 1 2 3\n", Errc::kSyntax, "t.fap:3:", "3 values, the mask needs 2");
  expect_error("2.1 x 25 1\n" + m + "\n0 1 abc\n", Errc::kSyntax, "t.fap:3:", "lower_t_midlip value 'abc'");
  expect_error("2.1 x 25 1\n" + m + "\n0 1 99999999999\n", Errc::kSyntax, "t.fap:3:", "is not a number");
  std::string bad_flag = m;
  bad_flag[2] = '2';
  expect_error("2.1 x 25 1\n" + bad_flag + "\n0 1 2\n", Errc::kSyntax, "t.fap:2:", "mask flag 2 is '2'");
  expect_error("2.1 x 25 1\n0 0 1\n0 1\n", Errc::kSyntax, "t.fap:2:", "mask line has 3 flags, expected 68");
  expect_error("2.1 x 25 1\n" + mask_line({3}, 70) + "\n0 1\n", Errc::kSyntax, "t.fap:2:", "70 flags");
  expect_error("2.1 x 25 2\n" + m + "\n0 1 2\n", Errc::kSyntax, "t.fap:3:", "declares 2 frames, file has 1");
  expect_error("2.1 x 25 1\n" + m + "\n0 1 2\n" + m + "\n1 1 2\n", Errc::kSyntax, "t.fap:4:",
               "more frames than the 1");
  expect_error("2.1 x 25 1\n" + m + "\n", Errc::kTruncated, "t.fap:2:", "mask line without its value line");
  expect_error("2.1 x 25 2\n" + m + "\n5 1 2\n" + m + "\n4 1 2\n", Errc::kSyntax, "t.fap:5:", "goes back");
  expect_error("2.1 x 25 1\n" + m + "\n-1 1 2\n", Errc::kSyntax, "t.fap:3:", "frame number '-1'");
  const std::string v = mask_line({1});
  expect_error("2.1 x 25 1\n" + v + "\n0 15 0 0 0\n", Errc::kOutOfRange, "t.fap:3:", "viseme_select1 = 15 outside 0..14");
  expect_error("2.1 x 25 1\n" + v + "\n0 0 0 64 0\n", Errc::kOutOfRange, "t.fap:3:", "viseme_blend = 64");
  const std::string e = mask_line({2});
  expect_error("2.1 x 25 1\n" + e + "\n0 7 0 0 0 0 0\n", Errc::kOutOfRange, "t.fap:3:", "expression_select1 = 7");
  expect_error("2.1 x 25 1\n" + e + "\n0 1 0 0 0 2 0\n", Errc::kOutOfRange, "t.fap:3:", "init_face = 2");
}

TEST(FapText, BinaryGarbageAndHugeLinesAreErrorsNotCrashes) {
  std::string garbage;
  std::uint32_t x = 12345;  // fixed LCG: deterministic garbage
  for (int i = 0; i < 5000; ++i) {
    x = x * 1103515245u + 12345u;
    garbage += static_cast<char>(x >> 24);
  }
  ReadResult r = read_fap(garbage);
  EXPECT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message.find("t.fap:"), std::string::npos) << r.status.message;

  std::string huge(LineReader::kMaxLineBytes + 10, '7');
  const fs::path p = temp_path("huge.fap");
  { std::ofstream(p, std::ios::binary) << huge; }
  FapTextReader reader;
  Status s = reader.open(p.string());
  EXPECT_EQ(s.code, Errc::kSyntax);
  EXPECT_NE(s.message.find("line longer than"), std::string::npos) << s.message;
}

TEST(FapText, OutOfCodableRangeValuesWarnButRead) {
  // 31*60*QP is the largest intra value; P frames accumulate beyond it in real streams.
  ReadResult r = read_fap("2.1 x 25 1\n" + mask_line({19}) + "\n0 1881\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.frames[0].get(19), 1881);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("close_t_l_eyelid = 1881"), std::string::npos);
  EXPECT_EQ(fap_value_limit(23), 1860 * 128);
}

TEST(FapText, MissingFileIsAnIoError) {
  FapTextReader reader;
  Status s = reader.open("/nonexistent/dir/x.fap");
  EXPECT_EQ(s.code, Errc::kIoError);
  EXPECT_NE(s.message.find("/nonexistent/dir/x.fap"), std::string::npos);
}

std::vector<fs::path> shared_files(const std::string& ext) {
  std::vector<fs::path> out;
  for (const char* dir : {"data/fap", "conformance/fba/expected"}) {
    const fs::path d = test::shared_dir() / dir;
    if (!fs::exists(d)) continue;
    for (const auto& e : fs::recursive_directory_iterator(d))
      if (e.path().extension() == ext) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FapText, EveryRealFileReadsAndRoundTrips) {
  FBA_REQUIRE_SHARED();
  auto files = shared_files(".fap");
  for (const auto& e : fs::directory_iterator(test::source_dir() / "samples/streams"))
    if (e.path().extension() == ".fap") files.push_back(e.path());
  ASSERT_GE(files.size(), 15u);
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.string());
    FapTextReader reader;
    ASSERT_TRUE(reader.open(p.string()).ok()) << reader.status().message;
    std::vector<FapFrame> frames;
    FapFrame f;
    while (reader.next_frame(&f)) frames.push_back(f);
    ASSERT_TRUE(reader.status().ok()) << reader.status().message;
    EXPECT_EQ(static_cast<std::int64_t>(frames.size()), reader.header().frame_count);

    const fs::path out = temp_path(p.filename().string());
    FapTextWriter w;
    ASSERT_TRUE(w.open(out.string(), reader.header().name, reader.header().frame_rate).ok());
    for (const FapFrame& x : frames) ASSERT_TRUE(w.write(x).ok());
    ASSERT_TRUE(w.finish().ok());

    FapTextReader again;
    ASSERT_TRUE(again.open(out.string()).ok()) << again.status().message;
    EXPECT_EQ(again.header().name, reader.header().name);
    EXPECT_EQ(again.header().frame_rate, reader.header().frame_rate);
    size_t i = 0;
    while (again.next_frame(&f)) {
      ASSERT_LT(i, frames.size());
      EXPECT_EQ(f, frames[i]) << "frame " << i;
      ++i;
    }
    EXPECT_TRUE(again.status().ok()) << again.status().message;
    EXPECT_EQ(i, frames.size());
    EXPECT_TRUE(again.warnings().empty() || p.string().find("headmotion") != std::string::npos ||
                p.string().find("interpolation_emot") != std::string::npos)
        << again.warnings()[0];
  }
}

TEST(FapText, CanonicalFilesAreRewrittenByteForByte) {
  FBA_REQUIRE_SHARED();
  // The reference decodes are canonical 2.1 / 3.2 files with one comment line.
  for (const fs::path& p : shared_files(".fap")) {
    if (p.string().find("expected") == std::string::npos) continue;
    SCOPED_TRACE(p.string());
    const std::string original = read_file(p);
    const std::string comment = original.substr(2, original.find('\n') - 2);
    FapTextReader reader;
    ASSERT_TRUE(reader.open(p.string()).ok());
    const fs::path out = temp_path("canon_" + p.filename().string());
    FapTextWriter w;
    ASSERT_TRUE(w.open(out.string(), reader.header().name, reader.header().frame_rate, comment).ok());
    FapFrame f;
    while (reader.next_frame(&f)) ASSERT_TRUE(w.write(f).ok());
    ASSERT_TRUE(reader.status().ok());
    ASSERT_TRUE(w.finish().ok());
    const std::string got = read_file(out);
    EXPECT_TRUE(got == original) << "differs at byte " << std::mismatch(got.begin(), got.end(), original.begin(), original.end()).first - got.begin();
  }
  for (const fs::path& p : shared_files(".bap")) {
    SCOPED_TRACE(p.string());
    const std::string original = read_file(p);
    const std::string comment = original.substr(2, original.find('\n') - 2);
    BapTextReader reader;
    ASSERT_TRUE(reader.open(p.string()).ok()) << reader.status().message;
    EXPECT_EQ(reader.bap_count(), kNumBaps);
    const fs::path out = temp_path("canon_" + p.filename().string());
    BapTextWriter w;
    ASSERT_TRUE(w.open(out.string(), reader.header().name, reader.header().frame_rate, comment).ok());
    BapFrame f;
    while (reader.next_frame(&f)) ASSERT_TRUE(w.write(f).ok());
    ASSERT_TRUE(reader.status().ok()) << reader.status().message;
    ASSERT_TRUE(w.finish().ok());
    const std::string got = read_file(out);
    EXPECT_TRUE(got == original) << "differs at byte " << std::mismatch(got.begin(), got.end(), original.begin(), original.end()).first - got.begin();
  }
}

TEST(BapText, ReadsVersion31With186Flags) {
  std::string m;
  for (int i = 1; i <= kNumBapsV31; ++i) m += std::string(i > 1 ? " " : "") + (i == 1 || i == 186 ? "1" : "0");
  BapTextReader r;
  const std::string text = "3.1 body 30 1\n" + m + "\n0 -100 2.5\n";
  ASSERT_TRUE(r.open_memory(text, "b.bap").ok()) << r.status().message;
  EXPECT_EQ(r.bap_count(), 186);
  BapFrame f;
  ASSERT_TRUE(r.next_frame(&f)) << r.status().message;
  EXPECT_EQ(f.get(1), -100);
  EXPECT_EQ(f.get(186), 3);
  EXPECT_FALSE(f.has(187));
  EXPECT_EQ(r.warnings().size(), 1u);
  EXPECT_FALSE(r.next_frame(&f));
  EXPECT_TRUE(r.status().ok());

  // 186 flags under a 3.2 header: VREng's files (the dialect is decided in
  // fba/body/bap_semantics.h; tests/test_bap_dialect.cpp); 187 flags: an error.
  BapTextReader vreng;
  const std::string vreng_text = "3.2 body 30 1\n" + m + "\n0 1 2\n";  // must outlive the reader
  ASSERT_TRUE(vreng.open_memory(vreng_text, "v.bap").ok()) << vreng.status().message;
  EXPECT_EQ(vreng.layout().mask_flags, 186);
  ASSERT_TRUE(vreng.next_frame(&f));
  EXPECT_EQ(f.get(186), 2);
  BapTextReader bad;
  const std::string wrong_count = "3.2 body 30 1\n" + m + " 0\n0 1 2\n";
  const Status bs = bad.open_memory(wrong_count, "b.bap");
  EXPECT_FALSE(bs.ok());
  EXPECT_NE(bs.message.find("b.bap:2: mask line has 187 flags, expected 296 (BAP 3.2) or 186 (VREng's 3.2)"), std::string::npos)
      << bs.message.substr(0, 200);
  BapTextReader fap_as_bap;
  EXPECT_EQ(fap_as_bap.open_memory("2.1 x 25 1\n", "b.bap").code, Errc::kUnsupported);
}

TEST(FapTextWriter, WritesCanonicalTextAtomically) {
  const fs::path out = temp_path("w.fap");
  fs::remove(out);
  FapTextWriter w;
  ASSERT_TRUE(w.open(out.string(), "my name", 29.97).ok());
  FapFrame f;
  f.frame_number = 3;
  f.set(3, 100);
  f.set(68, -7);
  f.mask[0] = true;
  f.viseme = {1, 2, 3, 0};
  ASSERT_TRUE(w.write(f).ok());
  EXPECT_FALSE(fs::exists(out));  // nothing visible before finish()
  f.frame_number = 2;
  EXPECT_EQ(w.write(f).code, Errc::kInvalidArgument);  // goes back
  ASSERT_TRUE(w.finish().ok());
  const std::string expected = "2.1 my name 29.97 1\n" + mask_line({1, 3, 68}) + "\n3 1 2 3 0 100 -7\n";
  EXPECT_EQ(read_file(out), expected);

  FapTextWriter bad;
  FapTextWriter never_finished;
  ASSERT_TRUE(never_finished.open(temp_path("abandoned.fap").string(), "x", 25).ok());
  EXPECT_EQ(bad.open("/nonexistent/dir/x.fap", "x", 25).code, Errc::kOk);  // body store is anonymous
  EXPECT_EQ(bad.finish().code, Errc::kIoError);
  EXPECT_FALSE(fs::exists(temp_path("abandoned.fap")));
}

}  // namespace
}  // namespace fba::codec
