// Rasterizer: triangles to a visibility buffer (depth + triangle id per sample).
//
// The renderer draws every triangle of the frame here, then shades each output
// pixel from the ids of its samples (player/render/renderer.h). Keeping the rasterizer
// to coverage and depth makes it small and exact:
//   - vertices snap to 1/256 sample; edge functions are evaluated in 64-bit
//     integers, so two triangles sharing an edge never both cover, and never
//     both miss, a sample on it (tie-break: the edge with dy > 0, or dy == 0
//     and dx < 0, owns the samples exactly on it);
//   - a sample (i, j) is the point (i + 0.5, j + 0.5) in sample units, x to the
//     right, y down, (0, 0) the top-left corner of the buffer;
//   - depth is NDC z mapped to [0, 1] (smaller is nearer), interpolated linearly
//     in screen space (which is exact for z/w); a sample is written when its
//     depth is strictly smaller than the stored one, so among equal depths the
//     first triangle drawn wins: the result depends only on the draw order.
// Both windings are drawn (the caller tags back faces in the id); degenerate
// triangles and triangles with a vertex behind the eye or outside the guard band
// (|x|, |y| > 32768 samples) are skipped.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace fba::player {

// A projected vertex. x, y: sample units (see above); z: depth in [0, 1];
// inv_w: 1 / clip w (for perspective-correct interpolation); valid: false when
// the vertex is behind the eye or outside the guard band.
struct ScreenVertex {
  float x = 0, y = 0, z = 0, inv_w = 0;
  bool valid = false;
};

constexpr std::uint32_t kNoTriangle = 0xffffffffu;
constexpr float kGuardBand = 32768.0f;  // samples

// Projects a clip-space point (OpenGL convention, NDC z in -1..1) to a buffer of
// width x height samples. NDC y up becomes sample y down.
ScreenVertex to_screen(const glm::vec4& clip, int width, int height);

// Twice the signed screen area of abc (sample units², y down): > 0 when abc
// appears counter-clockwise to the viewer (a front face of a CCW mesh).
float screen_area2(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c);

// Perspective-correct barycentric weights (sum 1, each in [0, 1]) of point p
// (sample units) in triangle abc; p is expected inside or on the triangle and
// is clamped onto it otherwise. Degenerate triangles give (1/3, 1/3, 1/3).
glm::vec3 perspective_barycentrics(const ScreenVertex& a, const ScreenVertex& b,
                                   const ScreenVertex& c, glm::vec2 p);

class Rasterizer {
 public:
  // Sizes the buffers (samples); keeps their memory when the size is unchanged.
  void resize(int width, int height);
  // Every sample: depth 1 (far plane), id kNoTriangle.
  void clear();
  // Draws triangle abc with `id` (any value but kNoTriangle).
  void draw(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c,
            std::uint32_t id);

  int width() const { return width_; }
  int height() const { return height_; }
  // Row-major, width * height entries, row 0 at the top.
  const std::vector<float>& depth() const { return depth_; }
  const std::vector<std::uint32_t>& ids() const { return ids_; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<float> depth_;
  std::vector<std::uint32_t> ids_;
};

}  // namespace fba::player
