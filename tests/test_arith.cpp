// Arithmetic coder: random round trips (fixed and adaptive models, many
// segments), exact segment realignment, start-code emulation prevention,
// model rescaling, and the stuffing error.
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "codec/arith_decoder.h"
#include "codec/arith_encoder.h"
#include "codec/arith_model.h"
#include "codec/bit_reader.h"
#include "codec/bit_writer.h"
#include "tests/support/random_seed.h"

namespace fba::codec {
namespace {

int longest_zero_run(const std::vector<std::uint8_t>& bytes) {
  int run = 0, best = 0;
  for (std::uint8_t b : bytes)
    for (int i = 7; i >= 0; --i) {
      run = (b >> i) & 1 ? 0 : run + 1;
      best = std::max(best, run);
    }
  return best;
}

TEST(ArithModel, UniformAndUpdate) {
  ArithModel m;
  m.init(5);
  EXPECT_EQ(m.total(), 5u);
  EXPECT_EQ(m.cumul(5), 0u);
  m.update(2);
  EXPECT_EQ(m.total(), 6u);
  EXPECT_EQ(m.cumul(2), 4u);  // freq 2,1,1 of symbols 2..4
  EXPECT_EQ(m.cumul(3), 2u);
}

TEST(ArithModel, RescalesAtMaxFrequency) {
  ArithModel m;
  m.init(3);
  for (int i = 0; i < 20000; ++i) {
    m.update(i % 7 == 0 ? 1 : 0);
    ASSERT_LE(m.total(), static_cast<std::uint32_t>(ArithModel::kMaxFrequency));
    for (int j = 0; j < 3; ++j) ASSERT_GT(m.cumul(j), m.cumul(j + 1));  // every freq >= 1
  }
}

// The reference model of spec §5.7, literally: descending cumul array, O(n) update.
struct ReferenceModel {
  std::vector<int> freq, cumul;
  explicit ReferenceModel(int n) : freq(n, 1), cumul(n + 1) {
    for (int j = 0; j <= n; ++j) cumul[j] = n - j;
  }
  void update(int sym) {
    const int n = static_cast<int>(freq.size());
    if (cumul[0] == ArithModel::kMaxFrequency) {
      int cum = 0;
      for (int j = n - 1; j >= 0; --j) {
        freq[j] = (freq[j] + 1) / 2;
        cum += freq[j];
        cumul[j] = cum;
      }
    }
    ++freq[sym];
    for (int j = 0; j <= sym; ++j) ++cumul[j];
  }
};

TEST(ArithModel, MatchesTheReferenceModelExactly) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  for (int n : {1, 2, 3, 29, 127, 1201, 3721}) {
    ArithModel m;
    m.init(n);
    ReferenceModel ref(n);
    for (int i = 0; i < 40000; ++i) {
      const int sym = rng() % 3 ? n / 2 : static_cast<int>(rng() % n);
      m.update(sym);
      ref.update(sym);
      if (i % 997 == 0 || i > 39900) {
        ASSERT_EQ(m.total(), static_cast<std::uint32_t>(ref.cumul[0])) << "seed " << seed << " n " << n;
        for (int j = 0; j <= n; j += 1 + n / 64)
          ASSERT_EQ(m.cumul(j), static_cast<std::uint32_t>(ref.cumul[j])) << "seed " << seed << " n " << n;
        for (int t = 0; t < 20; ++t) {
          const std::uint32_t cum = rng() % m.total();
          std::uint32_t cs = 0;
          const int s = m.find(cum, &cs);
          ASSERT_LE(static_cast<std::uint32_t>(ref.cumul[s + 1]), cum);
          ASSERT_LT(cum, static_cast<std::uint32_t>(ref.cumul[s]));
          ASSERT_EQ(cs, static_cast<std::uint32_t>(ref.cumul[s]));
        }
      }
    }
  }
}

// init() clears only what the updates wrote (arith_model.cpp): one model
// re-initialised to other sizes, after any number of updates and halvings,
// must equal a fresh reference model every time (every cumul, every find).
TEST(ArithModel, ReinitIsAFreshModel) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  ArithModel m;
  int halvings = 0;
  for (int round = 0; round < 60; ++round) {
    const int n = round % 5 == 0 ? 3721 : 1 + static_cast<int>(rng() % (round % 2 ? 40 : 3721));
    m.init(n);
    ReferenceModel ref(n);
    const int updates = static_cast<int>(rng() % (round % 3 == 0 ? 30000 : 50));
    for (int i = 0; i < updates; ++i) {
      const int sym = rng() % 4 ? static_cast<int>(rng() % (1 + n / 50)) : static_cast<int>(rng() % n);
      if (ref.cumul[0] == ArithModel::kMaxFrequency) ++halvings;
      m.update(sym);
      ref.update(sym);
    }
    ASSERT_EQ(m.size(), n);
    ASSERT_EQ(m.total(), static_cast<std::uint32_t>(ref.cumul[0])) << "seed " << seed << " round " << round;
    for (int j = 0; j <= n; ++j)
      ASSERT_EQ(m.cumul(j), static_cast<std::uint32_t>(ref.cumul[j]))
          << "rerun with FBA_SEED=" << seed << ": round " << round << " n " << n << " j " << j;
    for (int j = 0; j < n; ++j) ASSERT_EQ(m.freq(j), static_cast<std::uint32_t>(ref.freq[j]));
    for (std::uint32_t cum = 0; cum < m.total(); cum += 1 + m.total() / 300) {
      std::uint32_t cs = 0;
      const int s = m.find(cum, &cs);
      ASSERT_LE(static_cast<std::uint32_t>(ref.cumul[s + 1]), cum) << "seed " << seed << " round " << round;
      ASSERT_LT(cum, static_cast<std::uint32_t>(ref.cumul[s]));
      ASSERT_EQ(cs, static_cast<std::uint32_t>(ref.cumul[s]));
    }
  }
  EXPECT_GT(halvings, 5) << "seed " << seed << ": the rounds must exercise the halving";
}

// A model owns its storage: a move carries the state, and the source can be
// re-initialised without touching the destination.
TEST(ArithModel, MoveCarriesTheStateAndFreesTheSource) {
  ArithModel a;
  a.init(100);
  for (int i = 0; i < 50; ++i) a.update(i % 7);
  std::vector<std::uint32_t> before(101);
  for (int j = 0; j <= 100; ++j) before[static_cast<size_t>(j)] = a.cumul(j);
  ArithModel b(std::move(a));
  a.init(10);
  a.update(3);
  EXPECT_EQ(a.total(), 11u);
  EXPECT_EQ(a.cumul(3), 8u);  // freq 2 at symbol 3, 1 at 4..9
  ArithModel c;
  c = std::move(b);
  ASSERT_EQ(c.size(), 100);
  for (int j = 0; j <= 100; ++j) EXPECT_EQ(c.cumul(j), before[static_cast<size_t>(j)]) << j;
  b.init(5);
  EXPECT_EQ(b.cumul(0), 5u);
  for (int j = 0; j <= 100; ++j) EXPECT_EQ(c.cumul(j), before[static_cast<size_t>(j)]) << j;
}

TEST(Arith, UniformShortcutEqualsAFreshModel) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  BitWriter a, b;
  ArithEncoder ea, eb;
  ea.reset();
  eb.reset();
  std::vector<std::pair<int, int>> syms;
  for (int i = 0; i < 3000; ++i) {
    const int n = 1 + static_cast<int>(rng() % 3721);
    const int s = static_cast<int>(rng() % n);
    syms.emplace_back(s, n);
    ArithModel m;
    m.init(n);
    ea.encode(s, m, &a);
    eb.encode_uniform(s, n, &b);
  }
  ea.flush(&a);
  eb.flush(&b);
  a.zero_pad_to_byte();
  b.zero_pad_to_byte();
  ASSERT_EQ(a.bytes(), b.bytes()) << "seed " << seed;
  BitReader r;
  r.open_memory(a.bytes().data(), a.bytes().size());
  ArithDecoder d;
  d.reset(&r);
  for (const auto& [s, n] : syms) ASSERT_EQ(d.decode_uniform(n), s) << "seed " << seed;
}

struct Segment {
  std::vector<int> alphabet;  // model size per symbol slot
  std::vector<int> symbols;
  bool adaptive;
  std::uint32_t tail;  // fixed-length field after the segment (5 bits)
};

TEST(Arith, RandomSegmentsRoundTripAndRealign) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  std::vector<Segment> segs(200);
  for (auto& s : segs) {
    s.adaptive = rng() % 2;
    const int slots = static_cast<int>(rng() % 8);  // 0 symbols allowed: an empty segment
    const int len = static_cast<int>(rng() % 60);
    for (int k = 0; k < slots; ++k) s.alphabet.push_back(1 + static_cast<int>(rng() % 3721));
    for (int i = 0; slots && i < len; ++i) {
      const int n = s.alphabet[i % slots];
      // Skewed: mostly near the middle (like prediction residuals), sometimes anywhere.
      int v = rng() % 4 ? n / 2 + static_cast<int>(rng() % 5) - 2 : static_cast<int>(rng() % n);
      s.symbols.push_back(std::max(0, std::min(n - 1, v)));
    }
    s.tail = rng() & 31;
  }
  BitWriter w;
  ArithEncoder enc;
  std::vector<std::uint64_t> ends;
  for (const auto& s : segs) {
    std::vector<ArithModel> models(s.alphabet.size());
    for (size_t k = 0; k < models.size(); ++k) models[k].init(s.alphabet[k]);
    enc.reset();
    for (size_t i = 0; i < s.symbols.size(); ++i) {
      ArithModel& m = models[i % models.size()];
      enc.encode(s.symbols[i], m, &w);
      if (s.adaptive) m.update(s.symbols[i]);
    }
    enc.flush(&w);
    ends.push_back(w.position());
    w.write(s.tail, 5);
  }
  w.stuff_to_byte();
  w.write(0x000001B1, 32);

  BitReader r;
  r.open_memory(w.bytes().data(), w.bytes().size());
  ArithDecoder dec;
  for (size_t si = 0; si < segs.size(); ++si) {
    const auto& s = segs[si];
    std::vector<ArithModel> models(s.alphabet.size());
    for (size_t k = 0; k < models.size(); ++k) models[k].init(s.alphabet[k]);
    dec.reset(&r);
    for (size_t i = 0; i < s.symbols.size(); ++i) {
      ArithModel& m = models[i % models.size()];
      const int got = dec.decode(m);
      ASSERT_EQ(got, s.symbols[i]) << "seed " << seed << " segment " << si << " symbol " << i;
      if (s.adaptive) m.update(got);
    }
    ASSERT_TRUE(dec.finish().ok());
    ASSERT_EQ(r.position(), ends[si]) << "seed " << seed << " segment " << si;
    ASSERT_EQ(r.read(5), s.tail);
  }
  EXPECT_FALSE(r.overrun());
}

// The lowest symbol of a big alphabet emits runs of zeros: the coder must
// break them with a stuffing 1 after 22 zeros, and the decoder remove it.
TEST(Arith, StartCodeEmulationPrevention) {
  ArithModel m;
  m.init(3000);
  BitWriter w;
  ArithEncoder enc;
  enc.reset();
  for (int i = 0; i < 400; ++i) enc.encode(2999, m, &w);
  enc.flush(&w);
  const std::uint64_t end = w.position();
  w.write(0, 20);  // zeros right after the segment: they are not stuffed
  w.write(1, 1);
  w.zero_pad_to_byte();
  std::vector<std::uint8_t> payload = w.bytes();
  payload.resize(payload.size() - 3);  // look only at the segment's bytes
  EXPECT_LE(longest_zero_run(payload), 22);

  BitReader r;
  r.open_memory(w.bytes().data(), w.bytes().size());
  ArithDecoder dec;
  dec.reset(&r);
  for (int i = 0; i < 400; ++i) ASSERT_EQ(dec.decode(m), 2999) << i;
  ASSERT_TRUE(dec.finish().ok());
  EXPECT_EQ(r.position(), end);
  EXPECT_EQ(r.read(20), 0u);
  EXPECT_EQ(r.read(1), 1u);
}

TEST(Arith, ZeroStuffingBitIsAnError) {
  ArithModel m;
  m.init(3000);
  BitWriter w;
  ArithEncoder enc;
  enc.reset();
  for (int i = 0; i < 400; ++i) enc.encode(2999, m, &w);
  enc.flush(&w);
  w.write(0xFFFFFFFF, 32);
  std::vector<std::uint8_t> bytes = w.bytes();
  // Find the first stuffing bit: the bit after the first run of 22 zeros.
  int run = 0;
  size_t bit = 0;
  for (; bit < bytes.size() * 8; ++bit) {
    const int b = (bytes[bit / 8] >> (7 - bit % 8)) & 1;
    if (run == 22) break;
    run = b ? 0 : run + 1;
  }
  ASSERT_LT(bit, bytes.size() * 8);
  ASSERT_EQ((bytes[bit / 8] >> (7 - bit % 8)) & 1, 1);
  bytes[bit / 8] = static_cast<std::uint8_t>(bytes[bit / 8] & ~(1u << (7 - bit % 8)));
  BitReader r;
  r.open_memory(bytes.data(), bytes.size());
  ArithDecoder dec;
  dec.reset(&r);
  for (int i = 0; i < 400; ++i) dec.decode(m);
  const Status s = dec.finish();
  EXPECT_EQ(s.code, Errc::kCorrupt);
  EXPECT_NE(s.message.find("bit " + std::to_string(bit)), std::string::npos) << s.message;
}

TEST(Arith, EmptySegmentIsTwoBits) {
  BitWriter w;
  ArithEncoder enc;
  enc.reset();
  enc.flush(&w);
  EXPECT_EQ(w.position(), 2u);
  w.write(0x2A, 6);
  BitReader r;
  r.open_memory(w.bytes().data(), w.bytes().size());
  ArithDecoder dec;
  dec.reset(&r);
  ASSERT_TRUE(dec.finish().ok());
  EXPECT_EQ(r.position(), 2u);
  EXPECT_EQ(r.read(6), 0x2Au);
}

}  // namespace
}  // namespace fba::codec
