// PNG writer: fba::Image (RGBA8, row 0 at the top) to a PNG file (8-bit RGBA or RGB).
//
// The encoder writes the minimal PNG chunk layout: signature, IHDR, one IDAT
// (zlib stream, deflate via zlib), IEND; every chunk carries its CRC-32 and the
// zlib stream its Adler-32 (both computed by zlib). Every row uses the Paeth
// filter (type 4; the first row, with no row above, is Paeth too, which the
// standard defines with zeros above). Output is deterministic: the same image
// and options give the same bytes on every run and platform that links the
// same zlib.
//
// Speed (512x512 rendered face, one core of the 2-core dev VM): `fast`
// (deflate with run-length matching only, Z_RLE) ~7 ms and ~66 KB; not fast,
// level 6: ~22 ms and ~58 KB. A PngEncoder keeps its buffers and zlib state
// between images, so encoding a sequence does not allocate after the first.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

enum class PngColor : std::uint8_t {
  kRgba,  // colour type 6: 4 bytes per pixel
  kRgb,   // colour type 2: alpha dropped (3 bytes per pixel)
};

struct PngOptions {
  PngColor color = PngColor::kRgba;
  // true: zlib's run-length strategy (Z_RLE), ~3x faster than level 6 for
  // ~15% more bytes on rendered frames. false: zlib's default strategy at
  // compression_level.
  bool fast = true;
  int compression_level = 6;  // 0 (store) .. 9 (smallest); used when !fast
};

// Reusable encoder (one per thread): keeps the filtered scanlines and the
// deflate state between calls. Not thread-safe; movable, not copyable.
class PngEncoder {
 public:
  PngEncoder();
  ~PngEncoder();
  PngEncoder(PngEncoder&&) noexcept;
  PngEncoder& operator=(PngEncoder&&) noexcept;
  PngEncoder(const PngEncoder&) = delete;
  PngEncoder& operator=(const PngEncoder&) = delete;

  // As encode_png below; *out keeps its capacity between calls.
  Status encode(const fba::Image& image, const PngOptions& options, std::vector<std::uint8_t>* out);
  // As write_png below, reusing this encoder's buffers.
  Status write(const std::string& path, const fba::Image& image, const PngOptions& options = PngOptions{});

 private:
  struct State;
  State* state_ = nullptr;
};

// Encodes `image` as a complete PNG file in memory. Errors: kInvalidArgument
// when the size is not 1..2^24 per side or rgba.size() != width*height*4, or
// when compression_level is outside 0..9; kIoError if zlib fails (out of memory).
Status encode_png(const fba::Image& image, const PngOptions& options,
                  std::vector<std::uint8_t>* out);

// Convenience form with default options (RGBA, level 6); returns an empty
// vector on error.
std::vector<std::uint8_t> encode_png(const fba::Image& image);

// Writes the PNG atomically (temp file + rename: no partial file on failure).
// Errors: those of encode_png, kIoError naming the path.
Status write_png(const std::string& path, const fba::Image& image,
                 const PngOptions& options = PngOptions{});

}  // namespace fba::player
