// PNG writer: chunk layout, CRC-32 and Adler-32 checked by independent code
// (bitwise CRC, plain Adler sums), pixels round-tripped through zlib inflate and
// PNG unfiltering, pngcheck on written files when it is installed.
#include "player/render/png.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include "tests/support/shared_data.h"
#include "tests/support/random_seed.h"

namespace fba::player {
namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         p[3];
}

// Bitwise CRC-32 (ISO 3309 / PNG), independent of zlib's table code.
std::uint32_t ref_crc(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}

std::uint32_t ref_adler(const std::uint8_t* p, std::size_t n) {
  std::uint32_t a = 1, b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    a = (a + p[i]) % 65521;
    b = (b + a) % 65521;
  }
  return (b << 16) | a;
}

struct Decoded {
  int width = 0, height = 0, color_type = -1;
  std::vector<std::uint8_t> pixels;  // width*height*channels
  std::vector<std::string> chunk_types;
};

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// A strict minimal decoder for what our writer produces (8-bit, non-interlaced).
::testing::AssertionResult decode(const std::vector<std::uint8_t>& png, Decoded* d) {
  static const std::uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (png.size() < 8 || std::memcmp(png.data(), sig, 8) != 0)
    return ::testing::AssertionFailure() << "bad signature";
  std::vector<std::uint8_t> idat;
  std::size_t at = 8;
  while (at < png.size()) {
    if (at + 12 > png.size()) return ::testing::AssertionFailure() << "truncated chunk at " << at;
    const std::uint32_t len = be32(&png[at]);
    if (at + 12 + len > png.size()) return ::testing::AssertionFailure() << "chunk overruns";
    const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
    const std::uint32_t crc = be32(&png[at + 8 + len]);
    if (crc != ref_crc(&png[at + 4], len + 4))
      return ::testing::AssertionFailure() << "bad CRC in " << type;
    d->chunk_types.push_back(type);
    const std::uint8_t* data = &png[at + 8];
    if (type == "IHDR") {
      if (len != 13) return ::testing::AssertionFailure() << "IHDR length " << len;
      d->width = static_cast<int>(be32(data));
      d->height = static_cast<int>(be32(data + 4));
      if (data[8] != 8 || data[10] != 0 || data[11] != 0 || data[12] != 0)
        return ::testing::AssertionFailure() << "unexpected IHDR fields";
      d->color_type = data[9];
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + len);
    }
    at += 12 + len;
  }
  if (d->chunk_types.empty() || d->chunk_types.front() != "IHDR" || d->chunk_types.back() != "IEND")
    return ::testing::AssertionFailure() << "chunk order";
  const int ch = d->color_type == 6 ? 4 : 3;
  const std::size_t row = static_cast<std::size_t>(d->width) * ch;
  std::vector<std::uint8_t> raw((row + 1) * d->height);
  uLongf raw_size = raw.size();
  if (uncompress(raw.data(), &raw_size, idat.data(), idat.size()) != Z_OK || raw_size != raw.size())
    return ::testing::AssertionFailure() << "inflate failed";
  // zlib verified the Adler-32 already; check it independently too.
  if (be32(&idat[idat.size() - 4]) != ref_adler(raw.data(), raw.size()))
    return ::testing::AssertionFailure() << "bad Adler-32";
  d->pixels.assign(row * d->height, 0);
  for (int y = 0; y < d->height; ++y) {
    const std::uint8_t f = raw[y * (row + 1)];
    const std::uint8_t* s = &raw[y * (row + 1) + 1];
    std::uint8_t* o = &d->pixels[y * row];
    const std::uint8_t* up = y ? &d->pixels[(y - 1) * row] : nullptr;
    for (std::size_t i = 0; i < row; ++i) {
      const int a = i >= static_cast<std::size_t>(ch) ? o[i - ch] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= static_cast<std::size_t>(ch)) ? up[i - ch] : 0;
      int v = s[i];
      switch (f) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: v += paeth(a, b, c); break;
        default: return ::testing::AssertionFailure() << "filter type " << int(f);
      }
      o[i] = static_cast<std::uint8_t>(v);
    }
  }
  return ::testing::AssertionSuccess();
}

fba::Image random_image(int w, int h, std::uint32_t seed) {
  std::mt19937 rng(seed);
  fba::Image im;
  im.width = w;
  im.height = h;
  im.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (auto& b : im.rgba) b = static_cast<std::uint8_t>(rng());
  return im;
}

TEST(Png, RoundTripRgbaRandom) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 70), h = 1 + static_cast<int>(rng() % 70);
    const fba::Image im = random_image(w, h, rng());
    for (int level : {-1, 0, 1, 6, 9}) {  // -1: the fast (run-length) mode
      std::vector<std::uint8_t> png;
      PngOptions o;
      o.fast = level < 0;
      o.compression_level = level < 0 ? 6 : level;
      ASSERT_TRUE(encode_png(im, o, &png).ok());
      Decoded d;
      ASSERT_TRUE(decode(png, &d));
      EXPECT_EQ(d.width, w);
      EXPECT_EQ(d.height, h);
      EXPECT_EQ(d.color_type, 6);
      EXPECT_EQ(d.pixels, im.rgba);
      EXPECT_EQ((std::vector<std::string>{"IHDR", "IDAT", "IEND"}), d.chunk_types);
    }
  }
}

TEST(Png, RgbDropsAlpha) {
  const fba::Image im = random_image(13, 7, 1234);
  std::vector<std::uint8_t> png;
  PngOptions o;
  o.color = PngColor::kRgb;
  ASSERT_TRUE(encode_png(im, o, &png).ok());
  Decoded d;
  ASSERT_TRUE(decode(png, &d));
  EXPECT_EQ(d.color_type, 2);
  ASSERT_EQ(d.pixels.size(), 13u * 7u * 3u);
  for (std::size_t i = 0; i < 13u * 7u; ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(d.pixels[i * 3 + c], im.rgba[i * 4 + c]) << i;
}

TEST(Png, KnownHeaderBytes) {
  fba::Image im;
  im.width = 2;
  im.height = 3;
  im.rgba.assign(2 * 3 * 4, 0x80);
  const std::vector<std::uint8_t> png = encode_png(im);
  ASSERT_GE(png.size(), 33u);
  // IHDR: length 13, "IHDR", width 2, height 3, depth 8, type 6, 0, 0, 0.
  const std::uint8_t want[] = {0x89, 'P', 'N', 'G', 13, 10, 26, 10, 0, 0, 0, 13, 'I', 'H', 'D',
                               'R', 0, 0, 0, 2, 0, 0, 0, 3, 8, 6, 0, 0, 0};
  EXPECT_EQ(0, std::memcmp(png.data(), want, sizeof want));
  // The file ends with the fixed IEND chunk (its CRC is the well-known AE 42 60 82).
  const std::uint8_t iend[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  EXPECT_EQ(0, std::memcmp(png.data() + png.size() - 12, iend, 12));
}

TEST(Png, Deterministic) {
  const fba::Image im = random_image(64, 64, 99);
  EXPECT_EQ(encode_png(im), encode_png(im));
  // A reused encoder gives the same bytes as a fresh one, across sizes, colour
  // types and modes.
  PngEncoder enc;
  std::vector<std::uint8_t> out;
  for (int k = 0; k < 6; ++k) {
    const fba::Image img = random_image(10 + k * 7, 5 + k * 3, 100 + k);
    PngOptions o;
    o.fast = k % 2 == 0;
    o.color = k % 3 == 0 ? PngColor::kRgb : PngColor::kRgba;
    std::vector<std::uint8_t> fresh;
    ASSERT_TRUE(encode_png(img, o, &fresh).ok());
    ASSERT_TRUE(enc.encode(img, o, &out).ok());
    EXPECT_EQ(out, fresh) << k;
    Decoded d;
    ASSERT_TRUE(decode(out, &d));
  }
}

TEST(Png, RejectsBadImages) {
  std::vector<std::uint8_t> png;
  fba::Image empty;
  EXPECT_EQ(encode_png(empty, PngOptions{}, &png).code, Errc::kInvalidArgument);
  fba::Image wrong;
  wrong.width = 4;
  wrong.height = 4;
  wrong.rgba.resize(10);
  EXPECT_EQ(encode_png(wrong, PngOptions{}, &png).code, Errc::kInvalidArgument);
  EXPECT_TRUE(encode_png(wrong).empty());
  PngOptions bad;
  bad.compression_level = 11;
  EXPECT_EQ(encode_png(random_image(2, 2, 1), bad, &png).code, Errc::kInvalidArgument);
}

TEST(Png, WriteAtomicAndPngcheck) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("fba_test_png_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / "x.png";
  // A gradient with an alpha ramp: exercises all byte values through the filter.
  fba::Image im;
  im.width = 256;
  im.height = 64;
  im.rgba.resize(256 * 64 * 4);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 256; ++x) {
      std::uint8_t* p = &im.rgba[(y * 256 + x) * 4];
      p[0] = static_cast<std::uint8_t>(x);
      p[1] = static_cast<std::uint8_t>(y * 4);
      p[2] = static_cast<std::uint8_t>(255 - x);
      p[3] = static_cast<std::uint8_t>(x ^ y);
    }
  ASSERT_TRUE(write_png(path.string(), im).ok());
  std::ifstream f(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(bytes, encode_png(im));
  // No temporary left beside it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) (void)e, ++files;
  EXPECT_EQ(files, 1);

  FBA_REQUIRE_TOOL("pngcheck");
  const std::string cmd = "pngcheck -q '" + path.string() + "' >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "pngcheck complains about " << path;

  // Unwritable target: an error naming the path, no file appears.
  const fs::path bad = dir / "missing_dir" / "y.png";
  const Status s = write_png(bad.string(), im);
  EXPECT_EQ(s.code, Errc::kIoError);
  EXPECT_NE(s.message.find("y.png"), std::string::npos);
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fba::player
