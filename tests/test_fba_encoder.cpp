// FBA encoder: lossless and quantised round trips, skip frames, intra refresh,
// body parts, transcode identity (--like) and compactness on the real streams.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "codec/fap_source.h"
#include "codec/fba_decoder.h"
#include "codec/fba_encoder.h"
#include "codec/fba_ranges.h"
#include "tests/support/shared_data.h"
#include "tests/support/random_seed.h"

namespace fba::codec {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Frames of a file through FapSource (text or binary).
Status load(const std::string& path, const std::string& bap, std::vector<StreamFrame>* out,
            double* rate = nullptr) {
  FapSource src;
  Status s = src.open(path, bap);
  if (!s) return s;
  if (rate) *rate = src.frame_rate();
  StreamFrame f;
  while (src.next(&f)) out->push_back(f);
  return src.status();
}

FrameReplay replay_of(const std::vector<StreamFrame>& frames) {
  return [&frames](const FrameVisitor& visit) -> Status {
    for (const StreamFrame& f : frames)
      if (Status s = visit(f); !s) return s;
    return Status::success();
  };
}

Status encode(const std::vector<StreamFrame>& frames, const FbaEncoderOptions& o, std::vector<std::uint8_t>* out,
              FbaEncodeStats* stats = nullptr) {
  return encode_fba(replay_of(frames), o, [out](const std::uint8_t* p, size_t n) { out->insert(out->end(), p, p + n); },
                    stats);
}

Status decode(const std::vector<std::uint8_t>& bytes, std::vector<StreamFrame>* out, double* rate = nullptr) {
  FbaDecoder d;
  Status s = d.open_memory(bytes.data(), bytes.size(), "memory");
  if (!s) return s;
  StreamFrame f;
  while (d.next_frame(&f)) out->push_back(f);
  if (rate) *rate = d.frame_rate();
  return d.status();
}

std::vector<fs::path> sample_faps() {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(fba::test::source_dir() / "samples" / "streams"))
    if (e.path().extension() == ".fap") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

TEST(FbaEncoder, LosslessRoundTripOfEverySampleFap) {
  const auto files = sample_faps();
  ASSERT_FALSE(files.empty());
  for (const fs::path& p : files) {
    std::vector<StreamFrame> in;
    double rate = 0;
    ASSERT_TRUE(load(p.string(), "", &in, &rate).ok()) << p;
    FbaEncoderOptions o;
    o.fap_quant = 0;
    o.frame_rate = rate;
    std::vector<std::uint8_t> bytes;
    Status s = encode(in, o, &bytes);
    ASSERT_TRUE(s.ok()) << p << ": " << s.message;
    std::vector<StreamFrame> out;
    double out_rate = 0;
    ASSERT_TRUE(decode(bytes, &out, &out_rate).ok()) << p;
    ASSERT_EQ(out.size(), in.size()) << p;
    EXPECT_DOUBLE_EQ(out_rate, rate);
    for (size_t k = 0; k < in.size(); ++k) {
      ASSERT_TRUE(out[k].has_fap);
      ASSERT_EQ(out[k].fap, in[k].fap) << p << " frame " << k;
    }
    std::printf("%s: %zu frames -> %zu bytes lossless\n", p.filename().string().c_str(), in.size(), bytes.size());
  }
}

// Every reconstructed value is within half a quantiser step of the input.
TEST(FbaEncoder, QuantisedRoundTripWithinHalfAStep) {
  for (int q : {1, 2, 7, 31}) {
    for (const fs::path& p : sample_faps()) {
      std::vector<StreamFrame> in;
      ASSERT_TRUE(load(p.string(), "", &in).ok());
      FbaEncoderOptions o;
      o.fap_quant = q;
      o.intra_every = 10;
      std::vector<std::uint8_t> bytes;
      Status s = encode(in, o, &bytes);
      ASSERT_TRUE(s.ok()) << p << " q " << q << ": " << s.message;
      std::vector<StreamFrame> out;
      ASSERT_TRUE(decode(bytes, &out).ok());
      ASSERT_EQ(out.size(), in.size());
      for (size_t k = 0; k < in.size(); ++k) {
        ASSERT_EQ(out[k].fap.mask, in[k].fap.mask);
        ASSERT_EQ(out[k].frame_number, in[k].frame_number);
        for (int n = 3; n <= kNumFaps; ++n) {
          if (!in[k].fap.has(n)) continue;
          const std::int64_t half = fap_step(n, q) / 2;
          ASSERT_LE(std::llabs(std::int64_t{out[k].fap.get(n)} - in[k].fap.get(n)), half)
              << p << " q " << q << " frame " << k << " FAP " << n;
        }
        if (in[k].fap.has(1)) {
          EXPECT_EQ(out[k].fap.viseme.viseme_select1, in[k].fap.viseme.viseme_select1);
          EXPECT_LE(std::abs(out[k].fap.viseme.viseme_blend - in[k].fap.viseme.viseme_blend), q / 2);
        }
      }
    }
  }
}

// A random walk of all 68 FAPs with skips, intra refresh and a BAP part.
std::vector<StreamFrame> random_stream(std::uint32_t seed, int frames, bool face, bool body) {
  std::mt19937 rng(seed);
  std::vector<StreamFrame> v;
  StreamFrame f;
  f.has_fap = face;
  f.has_bap = body;
  std::int64_t fn = 0;
  for (int k = 0; k < frames; ++k) {
    f.frame_number = fn;
    f.fap.frame_number = fn;
    f.bap.frame_number = fn;
    if (face) {
      for (int n = 1; n <= kNumFaps; ++n) f.fap.mask[n - 1] = true;
      f.fap.viseme = Viseme{int(rng() % 15), int(rng() % 15), int(rng() % 64), int(rng() % 2)};
      f.fap.expression = Expression{int(rng() % 7), int(rng() % 64), int(rng() % 7), int(rng() % 64),
                                    int(rng() % 2), int(rng() % 2)};
      for (int n = 3; n <= kNumFaps; ++n) {
        const int lim = 1800;
        int x = f.fap.value[n - 1] + int(rng() % 121) - 60;
        f.fap.value[n - 1] = std::max(-lim, std::min(lim, x));
      }
    }
    if (body) {
      for (int n = 1; n <= kNumBaps; ++n) {
        f.bap.mask[n - 1] = true;
        int x = f.bap.value[n - 1] + int(rng() % 81) - 40;
        f.bap.value[n - 1] = std::max(-1800, std::min(1800, x));
      }
    }
    v.push_back(f);
    fn += 1 + ((rng() % 10) == 0 ? int(rng() % 40) : 0);  // sometimes skip, up to 39 frames
  }
  return v;
}

TEST(FbaEncoder, LosslessFaceAndBodyWithSkipsAndIntraRefresh) {
  FBA_RANDOM_SEED(seed);
  const auto in = random_stream(seed, 300, true, true);
  FbaEncoderOptions o;
  o.fap_quant = 0;
  o.bap_quant = 0;
  o.intra_every = 50;
  std::vector<std::uint8_t> bytes;
  FbaEncodeStats st;
  ASSERT_TRUE(encode(in, o, &bytes, &st).ok());
  EXPECT_EQ(st.planes, 300);
  EXPECT_EQ(st.intra_planes, 6);
  EXPECT_EQ(st.bytes, static_cast<std::int64_t>(bytes.size()));
  std::vector<StreamFrame> out;
  ASSERT_TRUE(decode(bytes, &out).ok());
  ASSERT_EQ(out.size(), in.size());
  for (size_t k = 0; k < in.size(); ++k) {
    ASSERT_EQ(out[k].frame_number, in[k].frame_number) << "seed " << seed << " frame " << k;
    ASSERT_EQ(out[k].fap, in[k].fap) << "seed " << seed << " frame " << k;
    ASSERT_EQ(out[k].bap, in[k].bap) << "seed " << seed << " frame " << k;
    EXPECT_EQ(out[k].is_intra, k % 50 == 0);
    EXPECT_DOUBLE_EQ(out[k].time_ms, in[k].frame_number * 1000.0 / 25.0);
  }
}

TEST(FbaEncoder, BodyOnlyQuantisedWithinHalfAStep) {
  FBA_RANDOM_SEED(seed);
  const auto in = random_stream(seed, 120, false, true);
  FbaEncoderOptions o;
  o.bap_quant = 3;  // pred_scale 3
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode(in, o, &bytes).ok());
  std::vector<StreamFrame> out;
  ASSERT_TRUE(decode(bytes, &out).ok());
  ASSERT_EQ(out.size(), in.size());
  for (size_t k = 0; k < in.size(); ++k) {
    ASSERT_FALSE(out[k].has_fap);
    for (int n = 1; n <= kNumBaps; ++n)
      ASSERT_LE(std::llabs(std::int64_t{out[k].bap.get(n)} - in[k].bap.get(n)), bap_step(n, 3) / 2)
          << "seed " << seed << " frame " << k << " BAP " << n;
  }
}

TEST(FbaEncoder, LargeDifferenceForcesIntraInsteadOfFailing) {
  std::vector<StreamFrame> in(3);
  for (int k = 0; k < 3; ++k) {
    in[k].frame_number = k;
    in[k].has_fap = true;
    in[k].fap.frame_number = k;
    in[k].fap.set(3, k == 1 ? 1800 : -1800);  // difference 3600 > 1860 at fap_quant 0
  }
  FbaEncoderOptions o;
  o.fap_quant = 0;
  std::vector<std::uint8_t> bytes;
  FbaEncodeStats st;
  ASSERT_TRUE(encode(in, o, &bytes, &st).ok());
  EXPECT_EQ(st.intra_planes, 3);
  std::vector<StreamFrame> out;
  ASSERT_TRUE(decode(bytes, &out).ok());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(out[k].fap.get(3), in[k].fap.get(3));
}

TEST(FbaEncoder, RejectsWhatNoStreamCanCarry) {
  std::vector<StreamFrame> in(1);
  in[0].has_fap = true;
  in[0].fap.set(3, 5000);  // > 1860 in an intra plane at fap_quant 0
  FbaEncoderOptions o;
  o.fap_quant = 0;
  std::vector<std::uint8_t> bytes;
  Status s = encode(in, o, &bytes);
  EXPECT_EQ(s.code, Errc::kOutOfRange);
  EXPECT_NE(s.message.find("FAP 3"), std::string::npos) << s.message;
  o.fap_quant = 1;  // 5000 / QP 4 = 1250 steps: fine
  bytes.clear();
  EXPECT_TRUE(encode(in, o, &bytes).ok());

  std::vector<StreamFrame> twice(2, in[0]);  // repeated frame number
  bytes.clear();
  EXPECT_EQ(encode(twice, o, &bytes).code, Errc::kInvalidArgument);
  o.fap_quant = 32;
  EXPECT_EQ(encode(in, o, &bytes).code, Errc::kInvalidArgument);
}

TEST(FbaEncoder, FrameRateFields) {
  FbaObjectPlaneHeader h;
  ASSERT_TRUE(frame_rate_fields(25, &h).ok());
  EXPECT_EQ(h.frame_rate, 25);
  EXPECT_EQ(h.seconds, 0);
  EXPECT_FALSE(h.frequency_offset);
  ASSERT_TRUE(frame_rate_fields(30000.0 / 1001.0, &h).ok());
  EXPECT_EQ(h.frame_rate, 30);
  EXPECT_TRUE(h.frequency_offset);
  EXPECT_DOUBLE_EQ(h.rate(), 30000.0 / 1001.0);
  ASSERT_TRUE(frame_rate_fields(12.5, &h).ok());
  EXPECT_EQ(h.frame_rate, 12);
  EXPECT_EQ(h.seconds, 8);
  EXPECT_FALSE(frame_rate_fields(0, &h).ok());
  EXPECT_FALSE(frame_rate_fields(300, &h).ok());
}

// ---------------------------------------------------------------------------
// The real streams: transcode identity and compactness.

const char* const kReal[] = {"angry_0.fba", "audio_en.lproj_enter-location.FBA", "audio_es.lproj_vote-unlock.FBA",
                             "headmotion_long.fba", "partial_0.fba", "perfumist_basicMotion.FBA",
                             "thinking_0.fba", "yes_0.fba"};

fs::path real_dir() { return fba::test::shared_dir() / "conformance" / "fba"; }

// The reference decode (.fap and/or .bap), merged.
Status load_expected(const std::string& name, std::vector<StreamFrame>* frames, double* rate) {
  const fs::path stem = real_dir() / "expected" / fs::path(name).stem();
  const std::string fap = stem.string() + ".fap", bap = stem.string() + ".bap";
  if (fs::exists(fap)) return load(fap, fs::exists(bap) ? bap : "", frames, rate);
  return load(bap, "", frames, rate);
}

TEST(FbaEncoder, TranscodeIdentityOnRealStreams) {
  FBA_REQUIRE_SHARED();
  for (const char* name : kReal) {
    const fs::path orig = real_dir() / "streams" / name;
    std::vector<StreamFrame> frames;
    ASSERT_TRUE(load_expected(name, &frames, nullptr).ok()) << name;
    std::vector<std::uint8_t> bytes;
    Status s = encode_fba_like(replay_of(frames), orig.string(),
                               [&](const std::uint8_t* p, size_t n) { bytes.insert(bytes.end(), p, p + n); });
    ASSERT_TRUE(s.ok()) << name << ": " << s.message;
    const auto want = read_file(orig);
    size_t first_diff = 0;
    while (first_diff < want.size() && first_diff < bytes.size() && want[first_diff] == bytes[first_diff])
      ++first_diff;
    EXPECT_EQ(bytes, want) << name << ": " << bytes.size() << " vs " << want.size()
                           << " bytes, first difference at byte " << first_diff;
    std::printf("%s: %zu bytes, %s\n", name, want.size(), bytes == want ? "identical" : "DIFFERENT");
  }
}

// Our encoder's output size per real stream, pinned (measured on this encoder;
// a change of the arithmetic coder, the model adaptation or the syntax shows
// here). Within 2%; update the figures with the reason when the encoder changes.
struct PinnedSize {
  const char* stream;
  std::size_t bytes;
};
constexpr PinnedSize kPinnedSizes[] = {
#include "tests/data/encoder_sizes.inc"
};

TEST(FbaEncoder, CompactnessAgainstTheOriginalEncoder) {
  FBA_REQUIRE_SHARED();
  std::printf("%-36s %10s %10s %7s\n", "stream", "original", "ours", "ratio");
  for (const char* name : kReal) {
    const fs::path orig = real_dir() / "streams" / name;
    std::vector<StreamFrame> frames;
    double rate = 25;
    ASSERT_TRUE(load_expected(name, &frames, &rate).ok()) << name;
    FbaEncoderOptions o;
    o.fap_quant = 1;  // all 8 streams use fap_quant 1 and bap_quant 1
    o.bap_quant = 1;
    o.frame_rate = rate;
    std::vector<std::uint8_t> bytes;
    Status s = encode(frames, o, &bytes);
    ASSERT_TRUE(s.ok()) << name << ": " << s.message;
    // Same quantiser, and the values are on its grid: the decode is exact.
    std::vector<StreamFrame> back;
    ASSERT_TRUE(decode(bytes, &back).ok());
    ASSERT_EQ(back.size(), frames.size());
    for (size_t k = 0; k < frames.size(); ++k) {
      ASSERT_EQ(back[k].fap, frames[k].fap) << name << " frame " << k;
      ASSERT_EQ(back[k].bap, frames[k].bap) << name << " frame " << k;
    }
    const auto size = fs::file_size(orig);
    std::printf("%-36s %10llu %10zu %6.1f%%\n", name, static_cast<unsigned long long>(size), bytes.size(),
                100.0 * bytes.size() / size);
    EXPECT_LE(bytes.size(), size) << name;
    std::printf("    {\"%s\", %zu},\n", name, bytes.size());
    const PinnedSize* pinned = nullptr;
    for (const PinnedSize& p : kPinnedSizes)
      if (std::string(p.stream) == name) pinned = &p;
    ASSERT_NE(pinned, nullptr) << name << ": no pinned size in tests/data/encoder_sizes.inc";
    EXPECT_NEAR(static_cast<double>(bytes.size()), static_cast<double>(pinned->bytes), 0.02 * pinned->bytes)
        << name << ": encoded size moved from the pinned " << pinned->bytes << " bytes";
  }
}

}  // namespace
}  // namespace fba::codec
