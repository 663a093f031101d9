// Conformance: the 8 real FBA streams in ../shared/conformance/fba/streams
// decode to exactly their reference decodes in expected/ (every frame, every
// value, FAP and BAP parts, frame numbers and signalled frame rate).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "codec/bap_text.h"
#include "codec/fap_text.h"
#include "codec/fba_decoder.h"
#include "tests/support/shared_data.h"

namespace fba::codec {
namespace {

namespace fs = std::filesystem;

struct StreamCase {
  const char* file;
  std::int64_t frames;
  bool face, body;
};

const StreamCase kStreams[] = {
    {"angry_0.fba", 102, true, true},
    {"audio_en.lproj_enter-location.FBA", 98, true, false},
    {"audio_es.lproj_vote-unlock.FBA", 45, true, false},
    {"headmotion_long.fba", 2253, true, false},
    {"partial_0.fba", 123, true, true},
    {"perfumist_basicMotion.FBA", 321, false, true},
    {"thinking_0.fba", 116, true, true},
    {"yes_0.fba", 58, true, true},
};

class FbaConformance : public ::testing::TestWithParam<StreamCase> {};

std::string stem(const char* file) { return fs::path(file).stem().string(); }

TEST_P(FbaConformance, DecodesToReference) {
  FBA_REQUIRE_SHARED();
  const StreamCase& c = GetParam();
  const fs::path dir = fba::test::shared_dir() / "conformance" / "fba";
  const fs::path stream = dir / "streams" / c.file;
  ASSERT_TRUE(fs::exists(stream)) << stream << " absent from ../shared";

  FbaDecoder dec;
  ASSERT_TRUE(dec.open_file(stream.string()).ok()) << dec.status().message;

  FapTextReader fap_ref;
  BapTextReader bap_ref;
  const fs::path fap_path = dir / "expected" / (stem(c.file) + ".fap");
  const fs::path bap_path = dir / "expected" / (stem(c.file) + ".bap");
  ASSERT_EQ(fs::exists(fap_path), c.face);
  ASSERT_EQ(fs::exists(bap_path), c.body);
  if (c.face) {
    ASSERT_TRUE(fap_ref.open(fap_path.string()).ok());
  }
  if (c.body) {
    ASSERT_TRUE(bap_ref.open(bap_path.string()).ok());
  }

  FbaFrame f;
  std::int64_t n = 0;
  std::int64_t fap_values = 0, bap_values = 0;
  while (dec.next_frame(&f)) {
    ASSERT_EQ(f.has_fap, c.face) << "frame " << n;
    ASSERT_EQ(f.has_bap, c.body) << "frame " << n;
    if (c.face) {
      FapFrame want;
      ASSERT_TRUE(fap_ref.next_frame(&want)) << "reference has fewer frames than the stream: " << n;
      ASSERT_EQ(f.fap.frame_number, want.frame_number);
      ASSERT_EQ(f.fap.mask, want.mask) << "frame " << n;
      if (want.mask[0]) {
        EXPECT_EQ(f.fap.viseme, want.viseme) << "frame " << n << " FAP 1";
        ++fap_values;
      }
      if (want.mask[1]) {
        EXPECT_EQ(f.fap.expression, want.expression) << "frame " << n << " FAP 2";
        ++fap_values;
      }
      for (int i = 3; i <= kNumFaps; ++i)
        if (want.has(i)) {
          ASSERT_EQ(f.fap.get(i), want.get(i)) << "frame " << n << " FAP " << i;
          ++fap_values;
        }
    }
    if (c.body) {
      BapFrame want;
      ASSERT_TRUE(bap_ref.next_frame(&want)) << "reference has fewer frames than the stream: " << n;
      ASSERT_EQ(f.bap.frame_number, want.frame_number);
      ASSERT_EQ(f.bap.mask, want.mask) << "frame " << n;
      for (int i = 1; i <= kNumBaps; ++i)
        if (want.has(i)) {
          ASSERT_EQ(f.bap.get(i), want.get(i)) << "frame " << n << " BAP " << i;
          ++bap_values;
        }
    }
    ++n;
  }
  ASSERT_TRUE(dec.status().ok()) << dec.status().message;
  EXPECT_EQ(n, c.frames);
  if (c.face) {
    FapFrame extra;
    EXPECT_FALSE(fap_ref.next_frame(&extra)) << "reference has more frames";
    EXPECT_TRUE(fap_ref.status().ok()) << fap_ref.status().message;
    EXPECT_DOUBLE_EQ(dec.frame_rate(), fap_ref.header().frame_rate);
  }
  if (c.body) {
    BapFrame extra;
    EXPECT_FALSE(bap_ref.next_frame(&extra)) << "reference has more frames";
    EXPECT_TRUE(bap_ref.status().ok()) << bap_ref.status().message;
    EXPECT_DOUBLE_EQ(dec.frame_rate(), bap_ref.header().frame_rate);
  }
  std::printf("%s: %lld frames, %lld FAP values, %lld BAP values equal\n", c.file,
              static_cast<long long>(n), static_cast<long long>(fap_values),
              static_cast<long long>(bap_values));
}

INSTANTIATE_TEST_SUITE_P(Streams, FbaConformance, ::testing::ValuesIn(kStreams),
                         [](const ::testing::TestParamInfo<StreamCase>& i) {
                           std::string s = stem(i.param.file);
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace fba::codec
