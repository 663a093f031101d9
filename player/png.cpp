// Based on: the PNG specification (ISO/IEC 15948, W3C PNG 2nd ed.): signature,
// chunk = length(4, big-endian) + type(4) + data + CRC-32 over type+data;
// IHDR (width, height, bit depth 8, colour type 2/6, compression 0, filter 0,
// interlace 0); IDAT = zlib stream (RFC 1950, Adler-32 trailer) of scanlines,
// each prefixed with its filter type byte; IEND.
#include "player/png.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include <zlib.h>

#include "codec/atomic_file.h"

namespace fba::player {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr int kMaxSide = 1 << 24;

void put_u32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  out->push_back(static_cast<std::uint8_t>(v >> 24));
  out->push_back(static_cast<std::uint8_t>(v >> 16));
  out->push_back(static_cast<std::uint8_t>(v >> 8));
  out->push_back(static_cast<std::uint8_t>(v));
}

// Appends a chunk: length, type, data, CRC-32(type + data).
void put_chunk(std::vector<std::uint8_t>* out, const char type[4], const std::uint8_t* data,
               std::size_t size) {
  put_u32(out, static_cast<std::uint32_t>(size));
  const std::size_t type_at = out->size();
  out->insert(out->end(), type, type + 4);
  if (size) out->insert(out->end(), data, data + size);
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, out->data() + type_at, static_cast<uInt>(4));
  // crc32 takes uInt lengths: feed large data in pieces.
  std::size_t done = 0;
  while (done < size) {
    const std::size_t n = std::min<std::size_t>(size - done, 1u << 30);
    crc = crc32(crc, data + done, static_cast<uInt>(n));
    done += n;
  }
  put_u32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

Status encode_png(const fba::Image& image, const PngOptions& options,
                  std::vector<std::uint8_t>* out) {
  out->clear();
  if (image.width <= 0 || image.height <= 0 || image.width > kMaxSide || image.height > kMaxSide)
    return Status::error(Errc::kInvalidArgument,
                         "png: image size " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " is not 1..16777216 per side");
  const std::size_t w = static_cast<std::size_t>(image.width);
  const std::size_t h = static_cast<std::size_t>(image.height);
  if (image.rgba.size() != w * h * 4)
    return Status::error(Errc::kInvalidArgument, "png: pixel buffer holds " +
                                                     std::to_string(image.rgba.size()) +
                                                     " bytes, expected width*height*4");
  if (options.compression_level < 0 || options.compression_level > 9)
    return Status::error(Errc::kInvalidArgument, "png: compression level must be 0..9");

  const std::size_t channels = options.color == PngColor::kRgba ? 4 : 3;
  const std::size_t row_bytes = w * channels;

  // Filtered scanlines. Filter "Up" (type 2) for every row but the first
  // (type 0): rendered frames are smooth vertically, and one fixed filter keeps
  // the encoder simple, fast and deterministic.
  std::vector<std::uint8_t> raw((row_bytes + 1) * h);
  std::vector<std::uint8_t> prev(row_bytes, 0), cur(row_bytes);
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* src = image.rgba.data() + y * w * 4;
    if (channels == 4) {
      std::memcpy(cur.data(), src, row_bytes);
    } else {
      for (std::size_t x = 0; x < w; ++x) {
        cur[x * 3 + 0] = src[x * 4 + 0];
        cur[x * 3 + 1] = src[x * 4 + 1];
        cur[x * 3 + 2] = src[x * 4 + 2];
      }
    }
    std::uint8_t* dst = raw.data() + y * (row_bytes + 1);
    if (y == 0) {
      dst[0] = 0;
      std::memcpy(dst + 1, cur.data(), row_bytes);
    } else {
      dst[0] = 2;
      for (std::size_t i = 0; i < row_bytes; ++i)
        dst[1 + i] = static_cast<std::uint8_t>(cur[i] - prev[i]);
    }
    prev.swap(cur);
  }

  // zlib stream (header, deflate data, Adler-32) of the scanlines.
  if (raw.size() > std::numeric_limits<uLong>::max() / 2)
    return Status::error(Errc::kInvalidArgument, "png: image too large");
  uLongf zsize = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> zdata(zsize);
  const int zr = compress2(zdata.data(), &zsize, raw.data(), static_cast<uLong>(raw.size()),
                           options.compression_level);
  if (zr != Z_OK) return Status::error(Errc::kIoError, "png: zlib compression failed");

  std::uint8_t ihdr[13];
  const auto be32 = [](std::uint8_t* p, std::uint32_t v) {
    p[0] = static_cast<std::uint8_t>(v >> 24);
    p[1] = static_cast<std::uint8_t>(v >> 16);
    p[2] = static_cast<std::uint8_t>(v >> 8);
    p[3] = static_cast<std::uint8_t>(v);
  };
  be32(ihdr, static_cast<std::uint32_t>(w));
  be32(ihdr + 4, static_cast<std::uint32_t>(h));
  ihdr[8] = 8;                          // bit depth
  ihdr[9] = channels == 4 ? 6 : 2;      // colour type: RGBA / RGB
  ihdr[10] = 0;                         // compression: deflate
  ihdr[11] = 0;                         // filter method 0 (adaptive, per-row type byte)
  ihdr[12] = 0;                         // no interlace

  out->reserve(8 + 25 + 12 + zsize + 12);
  out->insert(out->end(), kSignature, kSignature + 8);
  put_chunk(out, "IHDR", ihdr, sizeof ihdr);
  put_chunk(out, "IDAT", zdata.data(), zsize);
  put_chunk(out, "IEND", nullptr, 0);
  return Status::success();
}

std::vector<std::uint8_t> encode_png(const fba::Image& image) {
  std::vector<std::uint8_t> out;
  if (!encode_png(image, PngOptions{}, &out)) out.clear();
  return out;
}

Status write_png(const std::string& path, const fba::Image& image, const PngOptions& options) {
  std::vector<std::uint8_t> bytes;
  Status s = encode_png(image, options, &bytes);
  if (!s) return Status::error(s.code, path + ": " + s.message);
  codec::AtomicFile file;
  s = file.open(path);
  if (!s) return s;
  file.write(bytes.data(), bytes.size());
  return file.commit();
}

}  // namespace fba::player
