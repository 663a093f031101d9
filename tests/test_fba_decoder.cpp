// FBA decoder: error handling (every truncation, bit flips, each syntax
// error with its bit offset), streaming from files, timestamps, legacy start
// codes. Streams are made by our encoder (no ../shared needed) and, where
// present, the real streams.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "codec/bit_writer.h"
#include "codec/fap_source.h"
#include "codec/fba_decoder.h"
#include "codec/fba_encoder.h"
#include "tests/support/shared_data.h"
#include "tests/support/random_seed.h"

namespace fba::codec {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

Bytes read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

struct Decoded {
  std::vector<StreamFrame> frames;
  Status status;
};

Decoded decode(const Bytes& b) {
  Decoded d;
  FbaDecoder dec;
  d.status = dec.open_memory(b.data(), b.size(), "s.fba");
  if (!d.status) return d;
  StreamFrame f;
  while (dec.next_frame(&f)) d.frames.push_back(f);
  d.status = dec.status();
  return d;
}

// A face + body stream from a sample .fap with a synthetic body part.
Bytes sample_stream() {
  FapSource src;
  EXPECT_TRUE(src.open((fba::test::source_dir() / "samples" / "streams" / "joy.fap").string()).ok());
  std::vector<StreamFrame> frames;
  StreamFrame f;
  int k = 0;
  while (src.next(&f)) {
    f.has_bap = true;
    f.bap = BapFrame{};
    f.bap.frame_number = f.frame_number;
    for (int n = 181; n <= 186; ++n) f.bap.set(n, ((k * 7 + n) % 13 - 6) * 170);
    frames.push_back(f);
    ++k;
  }
  Bytes out;
  FbaEncoderOptions o;
  o.intra_every = 40;
  Status s = encode_fba(
      [&](const FrameVisitor& v) -> Status {
        for (const auto& fr : frames)
          if (Status e = v(fr); !e) return e;
        return Status::success();
      },
      o, [&](const std::uint8_t* p, size_t n) { out.insert(out.end(), p, p + n); });
  EXPECT_TRUE(s.ok()) << s.message;
  return out;
}

void expect_prefix(const Decoded& part, const Decoded& full, const std::string& what) {
  ASSERT_LE(part.frames.size(), full.frames.size()) << what;
  for (size_t k = 0; k < part.frames.size(); ++k) {
    ASSERT_EQ(part.frames[k].fap, full.frames[k].fap) << what << " frame " << k;
    ASSERT_EQ(part.frames[k].bap, full.frames[k].bap) << what << " frame " << k;
  }
}

// Cuts the stream at every byte (stride 1) or at every stride-th byte after
// the first 512 (the header and the intra plane are always cut everywhere).
void every_truncation(const Bytes& stream, const std::string& name, size_t stride = 1) {
  const Decoded full = decode(stream);
  ASSERT_TRUE(full.status.ok()) << full.status.message;
  for (size_t len = 0; len < stream.size(); len += len < 512 ? 1 : stride) {
    const Bytes cut(stream.begin(), stream.begin() + static_cast<long>(len));
    const Decoded d = decode(cut);
    ASSERT_FALSE(d.status.ok()) << name << " cut at " << len;
    ASSERT_TRUE(d.status.code == Errc::kTruncated || d.status.code == Errc::kSyntax ||
                d.status.code == Errc::kCorrupt)
        << name << " cut at " << len << ": " << d.status.message;
    ASSERT_NE(d.status.message.find("bit "), std::string::npos) << d.status.message;
    expect_prefix(d, full, name + " cut at " + std::to_string(len));
  }
}

TEST(FbaDecoder, EveryTruncationOfOwnStream) { every_truncation(sample_stream(), "joy+body"); }

TEST(FbaDecoder, EveryTruncationOfRealStream) {
  FBA_REQUIRE_SHARED();
  const fs::path p = fba::test::shared_dir() / "conformance" / "fba" / "streams" / "yes_0.fba";
  ASSERT_TRUE(fs::exists(p)) << p << " absent from ../shared";
  every_truncation(read_file(p), "yes_0", 3);
}

TEST(FbaDecoder, BitFlipsNeverCrash) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  const Bytes stream = sample_stream();
  const Decoded full = decode(stream);
  int errors = 0;
  for (int t = 0; t < 3000; ++t) {
    Bytes b = stream;
    const int flips = 1 + static_cast<int>(rng() % 3);
    for (int i = 0; i < flips; ++i) {
      const size_t bit = rng() % (b.size() * 8);
      b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] ^ (1u << (7 - bit % 8)));
    }
    const Decoded d = decode(b);
    if (!d.status.ok()) ++errors;
    ASSERT_LE(d.frames.size(), 10 * full.frames.size() + 10) << "seed " << seed;  // bounded output
  }
  std::printf("%d of 3000 corrupted streams reported an error\n", errors);
  EXPECT_GT(errors, 0);
}

TEST(FbaDecoder, FileStreamingEqualsMemory) {
  // Longer than the reader's 64 KiB chunk: exercises the sliding window.
  std::vector<StreamFrame> frames;
  std::mt19937 rng(7);
  StreamFrame f;
  f.has_fap = true;
  for (int k = 0; k < 3000; ++k) {
    f.frame_number = k;
    f.fap.frame_number = k;
    for (int n = 3; n <= kNumFaps; ++n) f.fap.set(n, static_cast<int>(rng() % 400) - 200);
    frames.push_back(f);
  }
  Bytes bytes;
  FbaEncoderOptions o;
  o.fap_quant = 0;
  ASSERT_TRUE(encode_fba(
                  [&](const FrameVisitor& v) -> Status {
                    for (const auto& fr : frames)
                      if (Status e = v(fr); !e) return e;
                    return Status::success();
                  },
                  o, [&](const std::uint8_t* p, size_t n) { bytes.insert(bytes.end(), p, p + n); })
                  .ok());
  ASSERT_GT(bytes.size(), 2 * BitReader::kChunkBytes);
  const fs::path path = fs::temp_directory_path() / "fba_decoder_stream_test.fba";
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
  }
  FbaDecoder d;
  ASSERT_TRUE(d.open_file(path.string()).ok());
  StreamFrame g;
  size_t k = 0;
  while (d.next_frame(&g)) {
    ASSERT_LT(k, frames.size());
    ASSERT_EQ(g.fap, frames[k].fap) << k;
    ++k;
  }
  EXPECT_TRUE(d.status().ok()) << d.status().message;
  EXPECT_EQ(k, frames.size());
  fs::remove(path);
}

// Hand-made streams for each syntax error.
struct Hand {
  BitWriter w;
  Hand() { w.write(kFbaObjectStartCode, 32); }
  Hand& bits(std::uint32_t v, int n) {
    w.write(v, n);
    return *this;
  }
  Bytes done() {
    w.stuff_to_byte();
    w.write(kFbaObjectEndCode, 32);
    return w.bytes();
  }
};

Status error_of(const Bytes& b) { return decode(b).status; }

TEST(FbaDecoder, SyntaxErrorsCarryTheirBitOffset) {
  EXPECT_EQ(error_of({}).code, Errc::kSyntax);
  EXPECT_NE(error_of({}).message.find("empty"), std::string::npos);
  const Bytes text = {'2', '.', '1', ' ', 'x'};
  EXPECT_NE(error_of(text).message.find("not an FBA stream"), std::string::npos);

  // Intra face plane, no rate/time code/skip, fap_quant 1, then group 1 with a 0 marker.
  Status s = error_of(Hand().bits(0b1'01'0'0'0, 6).bits(1, 5).bits(0, 1).done());
  EXPECT_EQ(s.code, Errc::kCorrupt);
  EXPECT_NE(s.message.find("s.fba: bit 43: marker_bit"), std::string::npos) << s.message;

  // coding_type 1 (DCT).
  Hand dct;
  dct.bits(0b1'01'0'0'0, 6).bits(1, 5);
  for (int g = 0; g < 10; ++g) dct.bits(0b1'00, 3);
  dct.bits(0, 1).bits(1, 1);
  s = error_of(dct.done());
  EXPECT_EQ(s.code, Errc::kUnsupported);
  EXPECT_NE(s.message.find("DCT"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("bit 74:"), std::string::npos) << s.message;

  // bap_mask_type 2.
  s = error_of(Hand().bits(0b1'10'0'0'0, 6).bits(1, 5).bits(0b1'10, 3).done());
  EXPECT_EQ(s.code, Errc::kSyntax);
  EXPECT_NE(s.message.find("bap_mask_type 2"), std::string::npos) << s.message;

  // A predictive plane first.
  s = error_of(Hand().bits(0b0'01'0, 4).bits(0xFF, 8).done());
  EXPECT_EQ(s.code, Errc::kCorrupt);
  EXPECT_NE(s.message.find("before any intra"), std::string::npos) << s.message;

  // fba_object_mask 0.
  s = error_of(Hand().bits(0b1'00'0, 4).bits(0xFF, 8).done());
  EXPECT_EQ(s.code, Errc::kCorrupt);

  // A BAP masked without ranges (no new min/max flags).
  Hand nb;
  nb.bits(0b1'10'0'0'0, 6).bits(1, 5).bits(0b1'11, 3);
  for (int g = 1; g < 24; ++g) nb.bits(0b1'00, 3);
  nb.bits(0, 2).bits(0, 4);
  s = error_of(nb.done());
  EXPECT_EQ(s.code, Errc::kOutOfRange);
  EXPECT_NE(s.message.find("BAP 1 "), std::string::npos) << s.message;
}

TEST(FbaDecoder, EndCodeProblems) {
  const Bytes good = sample_stream();
  ASSERT_TRUE(decode(good).status.ok());
  Bytes trailing = good;
  trailing.push_back('x');
  Status s = error_of(trailing);
  EXPECT_EQ(s.code, Errc::kSyntax);
  EXPECT_NE(s.message.find("trailing data"), std::string::npos) << s.message;
  const Bytes no_end(good.begin(), good.end() - 4);
  const Decoded d = decode(no_end);
  EXPECT_EQ(d.status.code, Errc::kTruncated);
  EXPECT_NE(d.status.message.find("without the end code"), std::string::npos) << d.status.message;
  EXPECT_EQ(d.frames.size(), decode(good).frames.size());  // all frames were there
  // Just the object start code and the end code: a valid empty stream.
  EXPECT_TRUE(decode(Hand().done()).status.ok());
}

TEST(FbaDecoder, TimeCodesRatesSkipsAndLegacyStartCodes) {
  BitWriter w;
  FbaPlaneWriter pw(&w);
  pw.begin(kFbaObjectStartCodeOld);
  StreamFrame f;
  f.has_fap = true;
  f.fap.set(3, 40);
  FbaPlaneSyntax s;
  s.header.plane_start_code = kFbaObjectPlaneStartCodeOld;
  s.header.is_frame_rate = true;
  s.header.frame_rate = 30;
  s.header.frequency_offset = true;  // 29.97
  s.header.is_time_code = true;
  s.header.time_code_hours = 1;
  s.header.time_code_minutes = 2;
  s.header.time_code_seconds = 3;
  s.fap.fap_quant = 1;
  s.fap.fap_mask[2] = true;
  s.fap.fap_mask_type[1] = kMaskExplicit;
  ASSERT_TRUE(pw.write_plane(s, f).ok());
  FbaPlaneSyntax p;
  p.header.is_intra = false;
  p.header.plane_start_code = kFbaObjectPlaneStartCode;
  p.header.skip_frames = true;
  p.header.number_of_frames_to_skip = 31;  // coded 15 + 15 + 1
  f.fap.set(3, 48);
  f.frame_number = 32;
  ASSERT_TRUE(pw.write_plane(p, f).ok());
  pw.end();
  const Decoded d = decode(w.bytes());
  ASSERT_TRUE(d.status.ok()) << d.status.message;
  ASSERT_EQ(d.frames.size(), 2u);
  EXPECT_EQ(d.frames[0].frame_number, 0);
  EXPECT_DOUBLE_EQ(d.frames[0].time_ms, 3723000.0);
  EXPECT_EQ(d.frames[1].frame_number, 32);
  EXPECT_NEAR(d.frames[1].time_ms, 3723000.0 + 32 * 1001.0 / 30.0, 1e-6);
  EXPECT_EQ(d.frames[0].fap.get(3), 40);
  EXPECT_EQ(d.frames[1].fap.get(3), 48);
  FbaDecoder dec;
  ASSERT_TRUE(dec.open_memory(w.bytes().data(), w.bytes().size(), "x").ok());
  StreamFrame g;
  ASSERT_TRUE(dec.next_frame(&g));
  EXPECT_EQ(dec.object_start_code(), kFbaObjectStartCodeOld);
  EXPECT_EQ(dec.plane().header.plane_start_code, kFbaObjectPlaneStartCodeOld);
  EXPECT_NEAR(dec.frame_rate(), 30000.0 / 1001.0, 1e-9);
}

}  // namespace
}  // namespace fba::codec
