// PNG writer: fba::Image (RGBA8, row 0 at the top) to a PNG file (8-bit RGBA or RGB).
//
// The encoder writes the minimal PNG chunk layout: signature, IHDR, one IDAT
// (zlib stream, deflate via zlib), IEND; every chunk carries its CRC-32 and the
// zlib stream its Adler-32 (both computed by zlib). Output is deterministic:
// the same image and options give the same bytes on every run and platform
// that links the same zlib.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face.h"
#include "fba/status.h"

namespace fba::player {

enum class PngColor : std::uint8_t {
  kRgba,  // colour type 6: 4 bytes per pixel
  kRgb,   // colour type 2: alpha dropped (3 bytes per pixel)
};

struct PngOptions {
  PngColor color = PngColor::kRgba;
  // zlib level 0 (store) .. 9 (smallest). Level 1-3 with the Up filter is
  // ~3x faster than 6 on rendered frames for ~10% more bytes.
  int compression_level = 6;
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
