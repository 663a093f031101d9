// Texture image decoding through stb_image (compiled here, file-local).
#include "player/io/image_file.h"

#include "player/io/text_file.h"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace fba::player {

constexpr int kMaxSide = 16384;

Status decode_image(const std::uint8_t* data, size_t size, const std::string& name, Image* out) {
  if (size > 0x7fffffff) return Status::error(Errc::kOutOfRange, name + ": image too large");
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(data, static_cast<int>(size), &w, &h, &comp))
    return Status::error(Errc::kSyntax, name + ": cannot decode image (" + stbi_failure_reason() + ")");
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide)
    return Status::error(Errc::kOutOfRange, name + ": image size " + std::to_string(w) + "x" + std::to_string(h) +
                                                " outside 1..16384");
  stbi_uc* pixels = stbi_load_from_memory(data, static_cast<int>(size), &w, &h, &comp, 4);
  if (!pixels) return Status::error(Errc::kSyntax, name + ": cannot decode image (" + stbi_failure_reason() + ")");
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(pixels, pixels + static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  stbi_image_free(pixels);
  *out = std::move(img);
  return Status::success();
}

Status read_image_file(const std::string& path, Image* out) {
  // Through the one whole-file read: an istreambuf_iterator read of a folder
  // (a texture URL naming one) threw std::ios_base::failure (fuzz_face_sidecar).
  std::string bytes;
  if (Status s = read_text_file(path, &bytes); !s) return s;
  return decode_image(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), path, out);
}

}  // namespace fba::player
