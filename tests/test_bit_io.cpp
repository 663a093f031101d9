// BitReader / BitWriter: MSB-first round trips, sticky overrun with its bit
// offset, start-code stuffing, streaming file reads with rewinds.
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "codec/bit_reader.h"
#include "codec/bit_writer.h"
#include "tests/support/random_seed.h"

namespace fba::codec {
namespace {

TEST(BitIo, MsbFirst) {
  BitWriter w;
  w.write(0b101, 3);
  w.write(0b00001, 5);
  w.write(0xBA, 8);
  ASSERT_EQ(w.bytes().size(), 2u);
  EXPECT_EQ(w.bytes()[0], 0b10100001);
  EXPECT_EQ(w.bytes()[1], 0xBA);
  BitReader r;
  r.open_memory(w.bytes().data(), w.bytes().size());
  EXPECT_EQ(r.read(1), 1u);
  EXPECT_EQ(r.read(2), 0b01u);
  EXPECT_EQ(r.peek(5), 0b00001u);
  EXPECT_EQ(r.position(), 3u);
  EXPECT_EQ(r.read(13), 0b0000110111010u);
  EXPECT_TRUE(r.at_end());
  EXPECT_FALSE(r.overrun());
}

TEST(BitIo, RandomRoundTrip) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  std::vector<std::pair<std::uint32_t, int>> fields;
  BitWriter w;
  for (int i = 0; i < 5000; ++i) {
    const int n = static_cast<int>(rng() % 33);
    const std::uint32_t v = n == 32 ? rng() : (rng() & ((1u << n) - 1));
    fields.emplace_back(v, n);
    w.write(v, n);
  }
  const std::uint64_t bits = w.position();
  w.zero_pad_to_byte();
  BitReader r;
  r.open_memory(w.bytes().data(), w.bytes().size());
  for (const auto& [v, n] : fields) ASSERT_EQ(r.read(n), v) << "seed " << seed;
  EXPECT_EQ(r.position(), bits);
  EXPECT_FALSE(r.overrun());
}

TEST(BitIo, OverrunIsStickyAndLocated) {
  const std::uint8_t data[2] = {0xFF, 0x80};
  BitReader r;
  r.open_memory(data, 2);
  EXPECT_EQ(r.read(12), 0xFF8u);
  EXPECT_EQ(r.read(8), 0u);  // 4 real zero bits, then 4 past the end
  EXPECT_TRUE(r.overrun());
  EXPECT_EQ(r.overrun_bit(), 16u);
  r.seek(0);
  EXPECT_EQ(r.read(1), 1u);
  EXPECT_TRUE(r.overrun());  // sticky
  EXPECT_EQ(r.peek(32), 0xFF000000u);  // bits 1..15, then zeros past the end
  EXPECT_EQ(r.overrun_bit(), 16u);     // peeking changes no error state
}

TEST(BitIo, StuffingPatterns) {
  BitWriter w;
  w.stuff_to_byte();  // aligned: 0111 1111
  w.write(1, 3);
  w.stuff_to_byte();  // 001 then 0 then 1111
  ASSERT_EQ(w.bytes().size(), 2u);
  EXPECT_EQ(w.bytes()[0], 0x7F);
  EXPECT_EQ(w.bytes()[1], 0b00101111);
  EXPECT_TRUE(w.byte_aligned());
}

TEST(BitIo, FileStreamingAcrossChunksWithRewind) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> data(3 * BitReader::kChunkBytes + 123);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  const auto path = std::filesystem::temp_directory_path() / ("fba_bit_io_" + std::to_string(seed) + ".bin");
  {
    std::FILE* f = std::fopen(path.string().c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(data.data(), 1, data.size(), f);
    std::fclose(f);
  }
  BitReader r;
  ASSERT_TRUE(r.open_file(path.string()).ok());
  BitReader m;
  m.open_memory(data.data(), data.size());
  std::uint64_t pos = 0;
  while (pos + 64 < data.size() * 8) {
    const int n = 1 + static_cast<int>(rng() % 32);
    ASSERT_EQ(r.read(n), m.read(n)) << "seed " << seed << " at " << pos;
    pos += n;
    if (rng() % 8 == 0) {  // go back up to 14 bits, as the arithmetic decoder does
      const std::uint64_t back = std::min<std::uint64_t>(pos, rng() % 15);
      pos -= back;
      r.seek(pos);
      m.seek(pos);
    }
  }
  EXPECT_FALSE(r.overrun());
  r.read(128);
  EXPECT_TRUE(r.overrun());
  EXPECT_TRUE(r.at_end());
  std::filesystem::remove(path);
  BitReader missing;
  EXPECT_EQ(missing.open_file(path.string()).code, Errc::kIoError);
}

}  // namespace
}  // namespace fba::codec
