// Reading texture images (PNG, TGA, JPEG, BMP, ...) into fba::Image.
//
// Based on: stb_image (libstb-dev), private to image_file.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

// Decodes an image file to RGBA8, row 0 at the top. Errors: kIoError when the
// file cannot be read, kSyntax when it cannot be decoded (naming the path and
// stb's reason), kOutOfRange when a side exceeds 16384 pixels.
Status read_image_file(const std::string& path, Image* out);

// Same from memory; `name` is used in messages.
Status decode_image(const std::uint8_t* data, size_t size, const std::string& name, Image* out);

}  // namespace fba::player
