// TextOverlay: a tiny built-in 5x7 bitmap font for labels on images (frame
// numbers on contact sheets).
//
// Glyphs: digits 0-9, A-Z (lower case is drawn as upper case), space and
// - : . / _ # ( ) = +; any other character is drawn as a hollow box. Each glyph
// is 5x7 font pixels in a 6x9 cell (1 column spacing, 1 row above and below);
// `scale` makes each font pixel scale x scale image pixels. Text is clipped to
// the image, never out of bounds.
#pragma once

#include <cstdint>
#include <string_view>

#include "fba/face/face.h"

namespace fba::player {

struct TextStyle {
  int scale = 2;                                // image pixels per font pixel, >= 1
  std::uint8_t color[3] = {255, 255, 255};      // sRGB
  bool backdrop = true;                         // a dark box behind the text for contrast
  std::uint8_t backdrop_color[3] = {0, 0, 0};
};

// Size in image pixels of `text` drawn with `scale` (cells of 6x9 font pixels).
int text_width(std::string_view text, int scale);
int text_height(int scale);

// Draws `text` with its cell's top-left corner at (x, y) pixels. Opaque: alpha
// is set to 255 where drawn.
void draw_text(fba::Image* image, int x, int y, std::string_view text, const TextStyle& style);

}  // namespace fba::player
