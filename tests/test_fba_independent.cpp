// A second implementation against codec/FbaDecoder: every syntax-coverage
// stream (samples/conformance), every sample stream (samples/streams) and the
// real streams of ../shared/conformance decode identically with the tests'
// independent decoder (tests/independent_fba_decoder.h, written from the spec
// with no shared code) and with codec/. The coverage streams' independent
// decodes also match their expected decodes (the generator's source frames).
#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "codec/bap_text.h"
#include "codec/fap_text.h"
#include "codec/fba_decoder.h"
#include "tests/independent_fba_decoder.h"
#include "tests/support/shared_data.h"

namespace fba::test {
namespace {

namespace fs = std::filesystem;
using indep::IndependentDecode;
using indep::IndependentPlane;

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::vector<fs::path> fba_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && ext == ".fba") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Frame numbers as codec/ numbers them: the first plane is 0 + its skip,
// every later one the previous + 1 + its skip.
std::vector<std::int64_t> frame_numbers(const IndependentDecode& d) {
  std::vector<std::int64_t> n;
  for (const IndependentPlane& p : d.planes) n.push_back((n.empty() ? 0 : n.back() + 1) + p.skip);
  return n;
}

std::array<std::int64_t, 4> viseme_fields(const Viseme& v) {
  return {v.viseme_select1, v.viseme_select2, v.viseme_blend, v.viseme_def};
}
std::array<std::int64_t, 6> expression_fields(const Expression& e) {
  return {e.expression_select1, e.expression_intensity1, e.expression_select2,
          e.expression_intensity2, e.init_face,           e.expression_def};
}

struct Compared {
  int planes = 0;
  std::int64_t values = 0;  // FAP, viseme/expression and BAP values compared
};

// Decodes `path` with both decoders and compares every plane; returns the counts.
Compared compare_with_codec(const fs::path& path) {
  Compared c;
  const std::vector<std::uint8_t> bytes = read_bytes(path);
  const IndependentDecode ind = indep::decode_independently(bytes);
  EXPECT_EQ(ind.error, "") << path;
  const std::vector<std::int64_t> numbers = frame_numbers(ind);

  codec::FbaDecoder dec;
  EXPECT_TRUE(dec.open_memory(bytes.data(), bytes.size(), path.filename().string()).ok()) << path;
  EXPECT_EQ(dec.object_start_code(), ind.start_code) << path;
  codec::FbaFrame f;
  double last_rate = 30;
  while (dec.next_frame(&f)) {
    const auto k = static_cast<std::size_t>(c.planes);
    if (k >= ind.planes.size()) {
      ADD_FAILURE() << path << ": codec/ decodes more planes than the independent decoder (" << ind.planes.size() << ")";
      return c;
    }
    const IndependentPlane& p = ind.planes[k];
    const std::string at = path.filename().string() + " plane " + std::to_string(k);
    EXPECT_EQ(f.is_intra, p.intra) << at;
    EXPECT_EQ(f.has_fap, (p.object_mask & 1) != 0) << at;
    EXPECT_EQ(f.has_bap, (p.object_mask & 2) != 0) << at;
    EXPECT_EQ(f.frame_number, numbers[k]) << at;
    if (p.rate_signalled) last_rate = p.frame_rate;
    EXPECT_NEAR(dec.frame_rate(), last_rate, 1e-9) << at;
    if (f.has_fap) {
      for (int i = 0; i < 68; ++i) {
        if (f.fap.mask[i] != p.fap_mask[i]) {
          ADD_FAILURE() << at << " FAP " << i + 1 << " mask differs";
          return c;
        }
        if (i >= 2 && p.fap_mask[i]) {
          EXPECT_EQ(f.fap.value[i], p.fap_value[i]) << at << " FAP " << i + 1;
          ++c.values;
        }
      }
      if (p.fap_mask[0]) {
        EXPECT_EQ(viseme_fields(f.fap.viseme), p.viseme) << at << " FAP 1";
        c.values += 4;
      }
      if (p.fap_mask[1]) {
        EXPECT_EQ(expression_fields(f.fap.expression), p.expression) << at << " FAP 2";
        c.values += 6;
      }
    }
    if (f.has_bap) {
      for (int i = 0; i < 296; ++i) {
        if (f.bap.mask[i] != p.bap_mask[i]) {
          ADD_FAILURE() << at << " BAP " << i + 1 << " mask differs";
          return c;
        }
        if (p.bap_mask[i]) {
          EXPECT_EQ(f.bap.value[i], p.bap_value[i]) << at << " BAP " << i + 1;
          ++c.values;
        }
      }
    }
    ++c.planes;
  }
  EXPECT_TRUE(dec.status().ok()) << path << ": " << dec.status().message;
  EXPECT_EQ(static_cast<std::size_t>(c.planes), ind.planes.size()) << path;
  return c;
}

TEST(FbaIndependent, CoverageStreamsDecodeAlikeWithBothDecoders) {
  const auto files = fba_files(source_dir() / "samples/conformance");
  ASSERT_GE(files.size(), 19u);
  Compared total;
  for (const fs::path& p : files) {
    const Compared c = compare_with_codec(p);
    EXPECT_GT(c.planes, 0) << p;
    total.planes += c.planes;
    total.values += c.values;
  }
  std::printf("independent decoder vs codec/: %zu coverage streams, %d planes, %lld values\n", files.size(),
              total.planes, static_cast<long long>(total.values));
}

TEST(FbaIndependent, SampleStreamsDecodeAlikeWithBothDecoders) {
  const auto files = fba_files(source_dir() / "samples/streams");
  ASSERT_GE(files.size(), 5u);
  for (const fs::path& p : files) EXPECT_GT(compare_with_codec(p).planes, 0) << p;
}

TEST(FbaIndependent, RealStreamsDecodeAlikeWithBothDecoders) {
  FBA_REQUIRE_SHARED();
  const auto files = fba_files(shared_dir() / "conformance/fba/streams");
  ASSERT_EQ(files.size(), 8u);
  for (const fs::path& p : files) EXPECT_GT(compare_with_codec(p).planes, 0) << p;
}

// The independent decode of each coverage stream against its expected decode
// (expected/NAME.fap / .bap, written from the generator's source frames).
TEST(FbaIndependent, CoverageStreamsMatchTheirExpectedDecodes) {
  const fs::path dir = source_dir() / "samples/conformance";
  int checked = 0;
  for (const fs::path& path : fba_files(dir)) {
    const IndependentDecode ind = indep::decode_independently(read_bytes(path));
    ASSERT_EQ(ind.error, "") << path;
    const std::vector<std::int64_t> numbers = frame_numbers(ind);
    const fs::path fap_path = dir / "expected" / (path.stem().string() + ".fap");
    const fs::path bap_path = dir / "expected" / (path.stem().string() + ".bap");
    ASSERT_TRUE(fs::exists(fap_path) || fs::exists(bap_path)) << path << " has no expected decode";
    if (fs::exists(fap_path)) {
      codec::FapTextReader want;
      ASSERT_TRUE(want.open(fap_path.string()).ok()) << fap_path;
      FapFrame w;
      for (std::size_t k = 0; k < ind.planes.size(); ++k) {
        const IndependentPlane& p = ind.planes[k];
        if (!(p.object_mask & 1)) continue;
        ASSERT_TRUE(want.next_frame(&w)) << fap_path << " ends before plane " << k;
        const std::string at = path.filename().string() + " plane " + std::to_string(k);
        EXPECT_EQ(w.frame_number, numbers[k]) << at;
        for (int i = 0; i < 68; ++i) {
          ASSERT_EQ(w.mask[i], p.fap_mask[i]) << at << " FAP " << i + 1;
          if (i >= 2 && w.mask[i]) {
            EXPECT_EQ(w.value[i], p.fap_value[i]) << at << " FAP " << i + 1;
          }
        }
        if (w.mask[0]) {
          EXPECT_EQ(viseme_fields(w.viseme), p.viseme) << at << " FAP 1";
        }
        if (w.mask[1]) {
          EXPECT_EQ(expression_fields(w.expression), p.expression) << at << " FAP 2";
        }
      }
      EXPECT_FALSE(want.next_frame(&w)) << fap_path << " has more frames than the stream";
      ++checked;
    }
    if (fs::exists(bap_path)) {
      codec::BapTextReader want;
      ASSERT_TRUE(want.open(bap_path.string()).ok()) << bap_path;
      BapFrame w;
      for (std::size_t k = 0; k < ind.planes.size(); ++k) {
        const IndependentPlane& p = ind.planes[k];
        if (!(p.object_mask & 2)) continue;
        ASSERT_TRUE(want.next_frame(&w)) << bap_path << " ends before plane " << k;
        const std::string at = path.filename().string() + " plane " + std::to_string(k);
        EXPECT_EQ(w.frame_number, numbers[k]) << at;
        for (int i = 0; i < 296; ++i) {
          ASSERT_EQ(w.mask[i], p.bap_mask[i]) << at << " BAP " << i + 1;
          if (w.mask[i]) {
            EXPECT_EQ(w.value[i], p.bap_value[i]) << at << " BAP " << i + 1;
          }
        }
      }
      EXPECT_FALSE(want.next_frame(&w)) << bap_path << " has more frames than the stream";
      ++checked;
    }
  }
  EXPECT_GE(checked, 19);
}

// The independent decoder is not lenient: a flipped marker, a truncation and a
// wrong start code are errors, so agreement above is not agreement on garbage.
TEST(FbaIndependent, RejectsBrokenStreams) {
  const std::vector<std::uint8_t> good = read_bytes(source_dir() / "samples/streams/joy.fba");
  ASSERT_GT(good.size(), 100u);
  EXPECT_EQ(indep::decode_independently(good).error, "");
  std::vector<std::uint8_t> bad = good;
  bad[3] = 0xB5;
  EXPECT_NE(indep::decode_independently(bad).error, "");
  bad = good;
  bad.resize(good.size() / 2);
  EXPECT_NE(indep::decode_independently(bad).error, "");
  // the first FAP group marker (after is_intra, mask, the timing block and
  // fap_quant) is at a fixed bit in joy.fba's intra header; find it by flipping
  // bits one by one until the decode breaks within the first 64 bits.
  int broken = 0;
  for (int b = 32; b < 96; ++b) {
    bad = good;
    bad[static_cast<std::size_t>(b / 8)] ^= static_cast<std::uint8_t>(0x80 >> (b % 8));
    const IndependentDecode d = indep::decode_independently(bad);
    const IndependentDecode ref = indep::decode_independently(good);
    bool differs = !d.error.empty() || d.planes.size() != ref.planes.size();
    for (std::size_t k = 0; !differs && k < d.planes.size(); ++k)
      differs = d.planes[k].fap_value != ref.planes[k].fap_value || d.planes[k].skip != ref.planes[k].skip;
    broken += differs;
  }
  EXPECT_GE(broken, 48) << "of 64 single-bit flips in the first plane header, too few change the decode";
}

}  // namespace
}  // namespace fba::test
