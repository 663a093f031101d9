// Based on: half-space (edge function) rasterization with fixed-point vertices
// and a tie-break rule for shared edges (Pineda 1988; F. Giesen, "Triangle
// rasterization in practice", 2013); perspective-correct interpolation with
// 1/w (Heckbert & Moreton 1991); the overall shape follows tinyrenderer
// (D. Sokolov): bounding box, barycentric test, z-buffer.
#include "player/render/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fba::player {
namespace {

constexpr int kSubBits = 8;  // fixed point: 1/256 sample
constexpr std::int64_t kOne = std::int64_t{1} << kSubBits;
constexpr std::int64_t kHalf = kOne / 2;

struct FixedPoint {
  std::int64_t x, y;
};

// Round half away from zero (as lround), without the libm call.
inline std::int64_t round_i64(float v) {
  const double d = v;  // exact; float + 0.5f could round to even above 2^23
  return static_cast<std::int64_t>(d >= 0.0 ? d + 0.5 : d - 0.5);
}

FixedPoint to_fixed(const ScreenVertex& v) {
  return {round_i64(v.x * static_cast<float>(kOne)), round_i64(v.y * static_cast<float>(kOne))};
}

// (b - a) x (p - a), exact. In y-down coordinates.
std::int64_t orient2d(FixedPoint a, FixedPoint b, FixedPoint p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// Samples exactly on edge a->b belong to this triangle when the edge "owns"
// them; the opposite direction b->a never does, so shared edges are covered once.
bool owns_edge(FixedPoint a, FixedPoint b) {
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  return dy > 0 || (dy == 0 && dx < 0);
}

// floor / ceil of a double known to be within +-2^62, without a libm call
// (baseline x86-64 has no rounding instruction).
inline std::int64_t floor_i64(double v) {
  const std::int64_t t = static_cast<std::int64_t>(v);
  return static_cast<double>(t) > v ? t - 1 : t;
}
inline std::int64_t ceil_i64(double v) {
  const std::int64_t t = static_cast<std::int64_t>(v);
  return static_cast<double>(t) < v ? t + 1 : t;
}

// Narrows [lo, hi] (lo >= 0) to the t with e + t * step >= 0. `inv` is
// 1 / step: the bound is estimated in double precision, then made exact with
// integer tests (the estimate is off by at most one), so no integer division
// runs per row.
inline void clip_span(std::int64_t e, std::int64_t step, double inv, std::int64_t* lo, std::int64_t* hi) {
  if (step > 0) {
    if (e >= 0) return;  // holds from t = 0 on
    // Smallest t with e + t * step >= 0, i.e. ceil(-e / step).
    std::int64_t t = ceil_i64(std::min(-static_cast<double>(e) * inv, static_cast<double>(*hi + 1)));
    while (t > 0 && e + (t - 1) * step >= 0) --t;
    while (t <= *hi && e + t * step < 0) ++t;
    *lo = std::max(*lo, t);
  } else if (step < 0) {
    if (e < 0) {  // fails from t = 0 on
      *lo = 1;
      *hi = 0;
      return;
    }
    if (e + *hi * step >= 0) return;  // holds up to t = hi
    // Largest t with e + t * step >= 0, i.e. floor(e / -step).
    std::int64_t t = floor_i64(std::min(-static_cast<double>(e) * inv, static_cast<double>(*hi + 1)));
    while (t > 0 && e + t * step < 0) --t;
    while (t < *hi && e + (t + 1) * step >= 0) ++t;
    *hi = std::min(*hi, t);
  } else if (e < 0) {
    *lo = 1;
    *hi = 0;
  }
}

}  // namespace

ScreenVertex to_screen(const glm::vec4& clip, int width, int height) {
  ScreenVertex v;
  // Points on or behind the eye plane (and NaNs) cannot be projected.
  if (!(clip.w > 1e-12f)) return v;
  const float inv_w = 1.0f / clip.w;
  v.x = (clip.x * inv_w * 0.5f + 0.5f) * static_cast<float>(width);
  v.y = (0.5f - clip.y * inv_w * 0.5f) * static_cast<float>(height);
  v.z = clip.z * inv_w * 0.5f + 0.5f;
  v.inv_w = inv_w;
  v.valid = std::abs(v.x) <= kGuardBand && std::abs(v.y) <= kGuardBand && std::isfinite(v.z);
  return v;
}

float screen_area2(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
  // Minus the y-down orientation: counter-clockwise as the viewer sees it.
  return -((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

glm::vec3 perspective_barycentrics(const ScreenVertex& a, const ScreenVertex& b,
                                   const ScreenVertex& c, glm::vec2 p) {
  const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (area == 0.0f || !std::isfinite(area)) return glm::vec3(1.0f / 3.0f);
  // Screen-space weights (linear in x, y), clamped onto the triangle.
  float wa = ((b.x - p.x) * (c.y - p.y) - (b.y - p.y) * (c.x - p.x)) / area;
  float wb = ((c.x - p.x) * (a.y - p.y) - (c.y - p.y) * (a.x - p.x)) / area;
  wa = std::clamp(wa, 0.0f, 1.0f);
  wb = std::clamp(wb, 0.0f, 1.0f - wa);
  const float wc = 1.0f - wa - wb;
  // Attributes are affine in 1/w-weighted space: divide out the depth.
  const glm::vec3 pw(wa * a.inv_w, wb * b.inv_w, wc * c.inv_w);
  const float sum = pw.x + pw.y + pw.z;
  if (!(sum > 0.0f)) return glm::vec3(wa, wb, wc);
  return pw / sum;
}

void Rasterizer::resize(int width, int height) {
  width_ = std::max(width, 0);
  height_ = std::max(height, 0);
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  depth_.resize(n);
  ids_.resize(n);
}

void Rasterizer::clear() {
  std::fill(depth_.begin(), depth_.end(), 1.0f);
  std::fill(ids_.begin(), ids_.end(), kNoTriangle);
}

void Rasterizer::draw(const ScreenVertex& va, const ScreenVertex& vb, const ScreenVertex& vc,
                      std::uint32_t id) {
  if (!va.valid || !vb.valid || !vc.valid || id == kNoTriangle || width_ == 0 || height_ == 0)
    return;
  FixedPoint a = to_fixed(va), b = to_fixed(vb), c = to_fixed(vc);
  float za = va.z, zb = vb.z, zc = vc.z;
  std::int64_t area = orient2d(a, b, c);
  if (area == 0) return;
  if (area < 0) {  // make the winding positive; coverage does not depend on it
    std::swap(b, c);
    std::swap(zb, zc);
    area = -area;
  }

  // Bounding box in samples whose centres (i*kOne + kHalf) may be covered.
  const std::int64_t min_x = std::min({a.x, b.x, c.x}), max_x = std::max({a.x, b.x, c.x});
  const std::int64_t min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
  const auto first = [](std::int64_t v) {  // smallest i with i*kOne + kHalf >= v
    const std::int64_t t = v - kHalf;
    return t >= 0 ? (t + kOne - 1) / kOne : -((-t) / kOne);
  };
  const auto last = [](std::int64_t v) {  // largest i with i*kOne + kHalf <= v
    const std::int64_t t = v - kHalf;
    return t >= 0 ? t / kOne : -((-t + kOne - 1) / kOne);
  };
  const int x0 = static_cast<int>(std::max<std::int64_t>(first(min_x), 0));
  const int x1 = static_cast<int>(std::min<std::int64_t>(last(max_x), width_ - 1));
  const int y0 = static_cast<int>(std::max<std::int64_t>(first(min_y), 0));
  const int y1 = static_cast<int>(std::min<std::int64_t>(last(max_y), height_ - 1));
  if (x0 > x1 || y0 > y1) return;

  // Edge functions at the first sample; the bias turns "> 0, or == 0 on an
  // owned edge" into a plain ">= 0" test.
  const FixedPoint p0{x0 * kOne + kHalf, y0 * kOne + kHalf};
  std::int64_t row_a = orient2d(b, c, p0) - (owns_edge(b, c) ? 0 : 1);
  std::int64_t row_b = orient2d(c, a, p0) - (owns_edge(c, a) ? 0 : 1);
  std::int64_t row_c = orient2d(a, b, p0) - (owns_edge(a, b) ? 0 : 1);
  const std::int64_t bias_b = owns_edge(c, a) ? 0 : 1, bias_c = owns_edge(a, b) ? 0 : 1;
  // Steps per sample in x and y.
  const std::int64_t ax = -(c.y - b.y) * kOne, ay = (c.x - b.x) * kOne;
  const std::int64_t bx = -(a.y - c.y) * kOne, by = (a.x - c.x) * kOne;
  const std::int64_t cx = -(b.y - a.y) * kOne, cy = (b.x - a.x) * kOne;

  // Depth plane z = z0 + dzdx * x + dzdy * y over sample indices (exact for
  // NDC z, which is affine in screen space).
  const float inv_area = 1.0f / static_cast<float>(area);
  const float dzb = (zb - za) * inv_area, dzc = (zc - za) * inv_area;
  const float dzdx = static_cast<float>(bx) * dzb + static_cast<float>(cx) * dzc;
  const float dzdy = static_cast<float>(by) * dzb + static_cast<float>(cy) * dzc;
  const float z00 = za + static_cast<float>(row_b + bias_b) * dzb + static_cast<float>(row_c + bias_c) * dzc;

  const std::int64_t span = x1 - x0;
  const double inv_a = ax ? 1.0 / static_cast<double>(ax) : 0.0;
  const double inv_b = bx ? 1.0 / static_cast<double>(bx) : 0.0;
  const double inv_c = cx ? 1.0 / static_cast<double>(cx) : 0.0;
  for (int y = y0; y <= y1; ++y) {
    // The covered samples of a row are one run: solve e + t * step >= 0 for
    // each edge exactly in integers (t = x - x0) instead of testing every sample.
    std::int64_t lo = 0, hi = span;
    clip_span(row_a, ax, inv_a, &lo, &hi);
    clip_span(row_b, bx, inv_b, &lo, &hi);
    clip_span(row_c, cx, inv_c, &lo, &hi);
    row_a += ay;
    row_b += by;
    row_c += cy;
    if (lo > hi) continue;
    const float z_row = z00 + static_cast<float>(y - y0) * dzdy;
    float* depth_row = depth_.data() + static_cast<std::size_t>(y) * width_ + x0;
    std::uint32_t* id_row = ids_.data() + static_cast<std::size_t>(y) * width_ + x0;
    for (std::int64_t t = lo; t <= hi; ++t) {
      const float z = z_row + static_cast<float>(t) * dzdx;
      if (z < depth_row[t] && z >= 0.0f) {
        depth_row[t] = z;
        id_row[t] = id;
      }
    }
  }
}

}  // namespace fba::player
