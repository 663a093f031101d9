// Rasterizer: exact coverage of shared edges (every sample of a tiled area
// covered exactly once), depth test order independence, perspective-correct
// interpolation, projection conventions; camera framing.
#include "player/render/rasterizer.h"

#include <cstdio>
#include <random>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "player/render/camera.h"
#include "tests/support/random_seed.h"

namespace fba::player {
namespace {

ScreenVertex sv(float x, float y, float z = 0.5f, float inv_w = 1.0f) {
  ScreenVertex v;
  v.x = x;
  v.y = y;
  v.z = z;
  v.inv_w = inv_w;
  v.valid = true;
  return v;
}

// Coverage of one triangle alone: 1 where drawn.
std::vector<int> coverage(int w, int h, const ScreenVertex& a, const ScreenVertex& b,
                          const ScreenVertex& c) {
  Rasterizer r;
  r.resize(w, h);
  r.clear();
  r.draw(a, b, c, 7);
  std::vector<int> out(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = r.ids()[i] == 7 ? 1 : 0;
  return out;
}

// A jittered grid triangulated in both windings, with vertices snapped to
// sample centres and edges in every direction: each sample inside the grid
// must be covered by exactly one triangle.
TEST(Rasterizer, SharedEdgesCoverEachSampleOnce) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  const int w = 64, h = 48, n = 6;  // n x n cells over [0,w] x [0,h]
  std::vector<glm::vec2> grid((n + 1) * (n + 1));
  std::uniform_real_distribution<float> jitter(-3.0f, 3.0f);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      glm::vec2 p(i * float(w) / n, j * float(h) / n);
      const bool border = i == 0 || j == 0 || i == n || j == n;
      if (!border) {
        p += glm::vec2(jitter(rng), jitter(rng));
        // Sometimes land exactly on a sample centre or a half-pixel line.
        if (rng() % 3 == 0) p = glm::floor(p) + 0.5f;
      }
      grid[j * (n + 1) + i] = p;
    }
  std::vector<int> total(static_cast<std::size_t>(w) * h, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const glm::vec2 p00 = grid[j * (n + 1) + i], p10 = grid[j * (n + 1) + i + 1];
      const glm::vec2 p01 = grid[(j + 1) * (n + 1) + i], p11 = grid[(j + 1) * (n + 1) + i + 1];
      const bool flip = rng() & 1;  // diagonal direction
      const bool cw = rng() & 1;    // winding
      auto add = [&](glm::vec2 a, glm::vec2 b, glm::vec2 c) {
        const auto cov = cw ? coverage(w, h, sv(a.x, a.y), sv(c.x, c.y), sv(b.x, b.y))
                            : coverage(w, h, sv(a.x, a.y), sv(b.x, b.y), sv(c.x, c.y));
        for (std::size_t k = 0; k < total.size(); ++k) total[k] += cov[k];
      };
      if (flip) {
        add(p00, p10, p11);
        add(p00, p11, p01);
      } else {
        add(p00, p10, p01);
        add(p10, p11, p01);
      }
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_EQ(total[y * w + x], 1) << "sample " << x << "," << y;
}

// Reference coverage: the documented rule evaluated sample by sample (fixed
// point 1/256, inside when every edge function is > 0, or == 0 on an edge with
// dy > 0 or dy == 0 and dx < 0, after orienting the triangle positively).
bool reference_covers(ScreenVertex a, ScreenVertex b, ScreenVertex c, int x, int y) {
  auto fx = [](float v) { return static_cast<long long>(std::lround(v * 256.0f)); };
  long long ax = fx(a.x), ay = fx(a.y), bx = fx(b.x), by = fx(b.y), cx = fx(c.x), cy = fx(c.y);
  auto orient = [](long long x0, long long y0, long long x1, long long y1, long long px, long long py) {
    return (x1 - x0) * (py - y0) - (y1 - y0) * (px - x0);
  };
  long long area = orient(ax, ay, bx, by, cx, cy);
  if (area == 0) return false;
  if (area < 0) std::swap(bx, cx), std::swap(by, cy);
  const long long px = x * 256LL + 128, py = y * 256LL + 128;
  auto inside = [&](long long x0, long long y0, long long x1, long long y1) {
    const long long e = orient(x0, y0, x1, y1, px, py);
    const bool owns = (y1 - y0) > 0 || ((y1 - y0) == 0 && (x1 - x0) < 0);
    return e > 0 || (e == 0 && owns);
  };
  return inside(bx, by, cx, cy) && inside(cx, cy, ax, ay) && inside(ax, ay, bx, by);
}

TEST(Rasterizer, MatchesSampleBySampleReference) {
  FBA_RANDOM_SEED(seed);
  std::mt19937 rng(seed);
  const int w = 40, h = 30;
  for (int trial = 0; trial < 400; ++trial) {
    // Small, large (mostly off-buffer) and snapped-to-grid triangles.
    const float range = trial % 4 == 0 ? 3000.0f : 60.0f;
    std::uniform_real_distribution<float> u(-range / 2 + 20, range / 2 + 20);
    ScreenVertex v[3];
    for (auto& p : v) {
      p = sv(u(rng), u(rng));
      if (trial % 3 == 0) p.x = std::floor(p.x) + 0.5f, p.y = std::floor(p.y);
    }
    const auto cov = coverage(w, h, v[0], v[1], v[2]);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(cov[y * w + x] == 1, reference_covers(v[0], v[1], v[2], x, y))
            << "trial " << trial << " sample " << x << "," << y;
  }
}

TEST(Rasterizer, CoversSampleCentresOnly) {
  // A thin triangle along the left border: only sample centres (x + 0.5,
  // y + 0.5) strictly inside it are covered, whatever the bounding box holds.
  const auto cov = coverage(4, 4, sv(0, 0), sv(0, 4), sv(1.4f, 4));
  int count = 0;
  for (int v : cov) count += v;
  // Centres (0.5, y+0.5) inside the right triangle x <= 1.4 * y / 4.
  int expected = 0;
  for (int y = 0; y < 4; ++y) expected += (0.5f <= 1.4f * (y + 0.5f) / 4.0f) ? 1 : 0;
  EXPECT_EQ(count, expected);
}

TEST(Rasterizer, NearestWinsInAnyOrder) {
  for (int order = 0; order < 2; ++order) {
    Rasterizer r;
    r.resize(16, 16);
    r.clear();
    const ScreenVertex a = sv(0, 0, 0.3f), b = sv(16, 0, 0.3f), c = sv(0, 16, 0.3f);
    const ScreenVertex d = sv(0, 0, 0.6f), e = sv(16, 0, 0.6f), f = sv(0, 16, 0.6f);
    if (order == 0) {
      r.draw(a, b, c, 1);
      r.draw(d, e, f, 2);
    } else {
      r.draw(d, e, f, 2);
      r.draw(a, b, c, 1);
    }
    EXPECT_EQ(r.ids()[0], 1u);
    EXPECT_FLOAT_EQ(r.depth()[0], 0.3f);
    EXPECT_EQ(r.ids()[15 * 16 + 15], kNoTriangle);
    EXPECT_FLOAT_EQ(r.depth()[15 * 16 + 15], 1.0f);
  }
}

TEST(Rasterizer, DepthInterpolatesLinearly) {
  Rasterizer r;
  r.resize(8, 8);
  r.clear();
  // Depth rises with x: 0.1 at x = 0, 0.9 at x = 8.
  r.draw(sv(0, 0, 0.1f), sv(8, 0, 0.9f), sv(0, 8, 0.1f), 1);
  r.draw(sv(8, 0, 0.9f), sv(8, 8, 0.9f), sv(0, 8, 0.1f), 2);
  for (int x = 0; x < 8; ++x)
    EXPECT_NEAR(r.depth()[3 * 8 + x], 0.1f + 0.8f * (x + 0.5f) / 8.0f, 1e-5f) << x;
}

TEST(Rasterizer, SkipsInvalidAndDegenerate) {
  Rasterizer r;
  r.resize(8, 8);
  r.clear();
  ScreenVertex bad = sv(4, 4);
  bad.valid = false;
  r.draw(sv(0, 0), sv(8, 0), bad, 1);
  r.draw(sv(0, 0), sv(4, 4), sv(8, 8), 2);  // collinear
  for (auto id : r.ids()) EXPECT_EQ(id, kNoTriangle);
  // Huge but valid triangles are clipped to the buffer, not a crash.
  r.draw(sv(-30000, -30000), sv(30000, -30000), sv(0, 30000), 3);
  for (auto id : r.ids()) EXPECT_EQ(id, 3u);
}

TEST(Rasterizer, ToScreenConventions) {
  // NDC (-1, 1) is the top-left corner, (1, -1) the bottom-right.
  const ScreenVertex tl = to_screen(glm::vec4(-2, 2, 0, 2), 100, 50);
  EXPECT_TRUE(tl.valid);
  EXPECT_FLOAT_EQ(tl.x, 0.0f);
  EXPECT_FLOAT_EQ(tl.y, 0.0f);
  EXPECT_FLOAT_EQ(tl.z, 0.5f);
  EXPECT_FLOAT_EQ(tl.inv_w, 0.5f);
  const ScreenVertex br = to_screen(glm::vec4(1, -1, 1, 1), 100, 50);
  EXPECT_FLOAT_EQ(br.x, 100.0f);
  EXPECT_FLOAT_EQ(br.y, 50.0f);
  EXPECT_FLOAT_EQ(br.z, 1.0f);
  EXPECT_FALSE(to_screen(glm::vec4(0, 0, 0, -1), 10, 10).valid);
  EXPECT_FALSE(to_screen(glm::vec4(0, 0, 0, 0), 10, 10).valid);
  EXPECT_FALSE(to_screen(glm::vec4(1e6f, 0, 0, 1), 10, 10).valid);
}

TEST(Rasterizer, PerspectiveCorrectBarycentrics) {
  // A triangle in 3D seen through a perspective camera; the barycentrics at the
  // projection of a known 3D point must give back that point's weights.
  const glm::mat4 vp = glm::perspective(glm::radians(40.0f), 1.0f, 0.1f, 100.0f) *
                       glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0), glm::vec3(0, 1, 0));
  const glm::vec3 A(-1, -1, 1), B(1.5f, -1, -3), C(0, 1.2f, 0);
  auto proj = [&](glm::vec3 p) { return to_screen(vp * glm::vec4(p, 1), 200, 200); };
  const ScreenVertex a = proj(A), b = proj(B), c = proj(C);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int k = 0; k < 50; ++k) {
    float s = u(rng), t = u(rng);
    if (s + t > 1) s = 1 - s, t = 1 - t;
    const glm::vec3 want(1 - s - t, s, t);
    const glm::vec3 P = want.x * A + want.y * B + want.z * C;
    const ScreenVertex p = proj(P);
    const glm::vec3 got = perspective_barycentrics(a, b, c, glm::vec2(p.x, p.y));
    EXPECT_NEAR(got.x, want.x, 1e-4f);
    EXPECT_NEAR(got.y, want.y, 1e-4f);
    EXPECT_NEAR(got.z, want.z, 1e-4f);
  }
  // Front faces of a CCW mesh have positive screen area.
  EXPECT_GT(screen_area2(proj({0, 0, 0}), proj({1, 0, 0}), proj({0, 1, 0})), 0.0f);
  EXPECT_LT(screen_area2(proj({0, 0, 0}), proj({0, 1, 0}), proj({1, 0, 0})), 0.0f);
}

fba::Face box_face(glm::vec3 lo, glm::vec3 hi) {
  fba::Face f;
  fba::Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  m.triangles.push_back({0, 1, 2});
  f.meshes.push_back(m);
  return f;
}

TEST(Camera, FramesTheBoxInside) {
  const fba::Face f = box_face({-3, -5, -2}, {5, 7, 4});
  for (double yaw : {0.0, 30.0, -70.0}) {
    for (double pitch : {0.0, 20.0}) {
      CameraOptions o;
      o.yaw_deg = yaw;
      o.pitch_deg = pitch;
      Camera cam;
      ASSERT_TRUE(frame_face(f, o, 320, 200, &cam).ok());
      // Every vertex projects inside the image and between near and far; at
      // least one reaches (close to) the margin-scaled border.
      float max_extent = 0;
      for (const auto& p : f.meshes[0].positions) {
        const glm::vec4 clip = cam.view_projection * glm::vec4(p, 1);
        const glm::vec3 ndc = glm::vec3(clip) / clip.w;
        EXPECT_LE(std::abs(ndc.x), 1.0f / 1.3f);
        EXPECT_LE(std::abs(ndc.y), 1.0f / 1.3f);
        EXPECT_GT(ndc.z, -1.0f);
        EXPECT_LT(ndc.z, 1.0f);
        max_extent = std::max({max_extent, std::abs(ndc.x), std::abs(ndc.y)});
      }
      EXPECT_GT(max_extent, 0.5f) << "face framed too small";
    }
  }
  // Front view: +X (face's left) on the image's right, +Y up.
  Camera cam;
  ASSERT_TRUE(frame_face(f, CameraOptions{}, 100, 100, &cam).ok());
  const glm::vec4 l = cam.view_projection * glm::vec4(5, 1, 1, 1);
  const glm::vec4 r = cam.view_projection * glm::vec4(-3, 1, 1, 1);
  EXPECT_GT(l.x / l.w, r.x / r.w);
  EXPECT_GT(cam.eye.z, 4.0f);
  // Positive yaw moves the camera towards +X.
  CameraOptions turned;
  turned.yaw_deg = 40;
  ASSERT_TRUE(frame_face(f, turned, 100, 100, &cam).ok());
  EXPECT_GT(cam.eye.x, cam.target.x);
}

TEST(Camera, RejectsBadInput) {
  Camera cam;
  EXPECT_EQ(frame_face(fba::Face{}, CameraOptions{}, 10, 10, &cam).code, Errc::kInvalidMesh);
  const fba::Face f = box_face({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(frame_face(f, CameraOptions{}, 0, 10, &cam).code, Errc::kInvalidArgument);
  CameraOptions o;
  o.fov_y_deg = 0;
  EXPECT_EQ(frame_face(f, o, 10, 10, &cam).code, Errc::kInvalidArgument);
}

}  // namespace
}  // namespace fba::player
