// Based on: visibility-buffer rendering (Burns & Hunt, "The Visibility Buffer",
// JCGT 2013): rasterize triangle ids, shade afterwards, which gives
// multisample anti-aliasing with one shade per triangle per pixel; Lambert
// diffuse + Blinn-Phong highlight (Blinn 1977) with a key and a fill light;
// area-weighted vertex normals; sRGB transfer function (IEC 61966-2-1).
#include "player/render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "fba/face/mesh_topology.h"

namespace fba::player {
namespace {

enum MaterialKind : int {
  kKindPlain = 0,    // colour (× texture)
  kKindPaintedEye,   // sclera / iris / pupil around the gaze axis
  kKindMouthPart,    // teeth, tongue: darkened with depth behind the lips
};

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linear_to_srgb(float c) {
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}
glm::vec3 srgb(int r, int g, int b) {
  return {srgb_to_linear(r / 255.0f), srgb_to_linear(g / 255.0f), srgb_to_linear(b / 255.0f)};
}

// Transfer-function tables, built once (function-local statics: immutable after
// first use, thread-safe initialisation).
struct SrgbTables {
  std::array<float, 256> to_linear{};
  static constexpr int kOutSize = 4096;
  std::array<std::uint8_t, kOutSize> to_srgb{};
  SrgbTables() {
    for (int i = 0; i < 256; ++i) to_linear[i] = srgb_to_linear(i / 255.0f);
    for (int i = 0; i < kOutSize; ++i)
      to_srgb[i] = static_cast<std::uint8_t>(
          std::lround(std::clamp(linear_to_srgb(i / float(kOutSize - 1)), 0.0f, 1.0f) * 255.0f));
  }
};
const SrgbTables& tables() {
  static const SrgbTables t;
  return t;
}

// Index into SrgbTables::to_srgb for a linear value (clamped to 0..1; NaN -> 0).
inline int srgb_index(float linear) {
  const float c = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f;
  return static_cast<int>(c * (SrgbTables::kOutSize - 1) + 0.5f);
}

// Colours of the built-in materials (sRGB picks, converted to linear).
}  // namespace

struct Renderer::Palette {
  glm::vec3 skin = srgb(222, 170, 146);
  glm::vec3 teeth = srgb(236, 230, 214);
  glm::vec3 tongue = srgb(196, 96, 102);
  glm::vec3 inner_mouth = srgb(58, 16, 20);
  glm::vec3 sclera = srgb(236, 232, 226);
  glm::vec3 iris = srgb(92, 64, 40);
  glm::vec3 iris_rim = srgb(46, 32, 22);
  glm::vec3 pupil = srgb(12, 10, 10);
};

namespace {

// Painted eye: half-angles (cosines) from the gaze axis. An adult eyeball is
// ~24 mm across with an ~11.7 mm iris (half-angle ~29°); the pupil is drawn at 11°.
constexpr float kIrisCos = 0.8746f;   // cos 29°
constexpr float kPupilCos = 0.9816f;  // cos 11°
constexpr float kEdgeSoftness = 0.006f;  // cosine band blended across each boundary

// Lights, in camera space (x right, y up, z towards the viewer), towards the light.
const glm::vec3 kKeyCamera = glm::normalize(glm::vec3(-0.45f, 0.55f, 0.75f));
const glm::vec3 kFillCamera = glm::normalize(glm::vec3(0.65f, 0.0f, 0.75f));
constexpr float kAmbient = 0.16f, kKey = 0.85f, kFill = 0.32f;
constexpr float kBackdropDepth = 0.99999f;  // depth of the mouth cavity (1 = far plane, the clear value)

float smooth_step(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Wraps texel index i (any integer) into 0..n-1; the common in-range case
// costs no division.
inline int wrap_index(long i, int n) {
  if (i >= 0 && i < n) return static_cast<int>(i);
  const long m = i % n;
  return static_cast<int>(m < 0 ? m + n : m);
}

glm::vec3 sample_texture(const fba::Image& tex, glm::vec2 uv, const float* to_linear) {
  // Bilinear in linear space, wrapping (glTF's default sampler: REPEAT).
  const float fx = uv.x * tex.width - 0.5f, fy = uv.y * tex.height - 0.5f;
  if (!std::isfinite(fx) || !std::isfinite(fy)) return glm::vec3(0.0f);
  // floor without a libm call (baseline x86-64 has no rounding instruction).
  const float cx = std::clamp(fx, -1e9f, 1e9f), cy = std::clamp(fy, -1e9f, 1e9f);
  long ix = static_cast<long>(cx), iy = static_cast<long>(cy);
  if (static_cast<float>(ix) > cx) --ix;
  if (static_cast<float>(iy) > cy) --iy;
  const float tx = fx - static_cast<float>(ix), ty = fy - static_cast<float>(iy);
  const int x0 = wrap_index(ix, tex.width), x1 = x0 + 1 == tex.width ? 0 : x0 + 1;
  const int y0 = wrap_index(iy, tex.height), y1 = y0 + 1 == tex.height ? 0 : y0 + 1;
  const std::uint8_t* row0 = &tex.rgba[static_cast<std::size_t>(y0) * tex.width * 4];
  const std::uint8_t* row1 = &tex.rgba[static_cast<std::size_t>(y1) * tex.width * 4];
  auto texel = [to_linear](const std::uint8_t* p) {
    return glm::vec3(to_linear[p[0]], to_linear[p[1]], to_linear[p[2]]);
  };
  return glm::mix(glm::mix(texel(row0 + x0 * 4), texel(row0 + x1 * 4), tx),
                  glm::mix(texel(row1 + x0 * 4), texel(row1 + x1 * 4), tx), ty);
}

// Welding key: the position quantized to a grid of `cell` model units (seam
// duplicates are equal or differ by rounding only).
struct PosKey {
  std::int64_t x, y, z;
  bool operator==(const PosKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PosKeyHash {
  std::size_t operator()(const PosKey& k) const {
    return (static_cast<std::size_t>(k.x) * 73856093u) ^ (static_cast<std::size_t>(k.y) * 19349663u) ^
           (static_cast<std::size_t>(k.z) * 83492791u);
  }
};
PosKey key_of(const glm::vec3& p, float cell) {
  auto q = [cell](float v) {
    return std::isfinite(v) ? static_cast<std::int64_t>(std::llround(static_cast<double>(v) / cell)) : 0;
  };
  return {q(p.x), q(p.y), q(p.z)};
}

// True when every edge of the mesh (after welding) is shared by two triangles.
bool is_closed(const fba::Mesh& mesh, const std::vector<std::uint32_t>& weld) {
  std::unordered_map<std::uint64_t, int> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    const std::uint32_t v[3] = {weld[t.x], weld[t.y], weld[t.z]};
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = std::min(v[e], v[(e + 1) % 3]), b = std::max(v[e], v[(e + 1) % 3]);
      ++edges[(static_cast<std::uint64_t>(a) << 32) | b];
    }
  }
  for (const auto& e : edges)
    if (e.second != 2) return false;
  return !edges.empty();
}

}  // namespace

Status Renderer::init(const fba::Face& face, const RenderOptions& options) {
  ready_ = false;
  if (options.width < 1 || options.height < 1 || options.width > 16384 || options.height > 16384)
    return Status::error(Errc::kInvalidArgument, "render: image size must be 1..16384 per side");
  if (options.supersample < 1 || options.supersample > 4)
    return Status::error(Errc::kInvalidArgument, "render: supersample must be 1..4");
  Status s = frame_face(face, options.camera, options.width, options.height, &camera_);
  if (!s) return s;
  face_ = &face;
  options_ = options;

  palette_ = std::make_shared<const Palette>();
  to_linear_ = tables().to_linear.data();
  const Palette& palette = *palette_;
  meshes_.assign(face.meshes.size(), MeshData{});
  materials_.assign(face.meshes.size(), MaterialData{});
  triangle_mesh_.clear();
  std::size_t max_vertices = 0;
  const float lip_z = face.has_fp({8, 1}) ? face.fp_position({8, 1}).z
                      : face.has_fp({2, 2}) ? face.fp_position({2, 2}).z
                                            : 0.0f;
  float mouth_width = 0.0f;
  if (face.has_fp({8, 3}) && face.has_fp({8, 4}))
    mouth_width = glm::length(face.fp_position({8, 3}) - face.fp_position({8, 4}));

  for (std::size_t m = 0; m < face.meshes.size(); ++m) {
    const fba::Mesh& mesh = face.meshes[m];
    const std::size_t nv = mesh.positions.size();
    for (const auto& t : mesh.triangles)
      if (t.x >= nv || t.y >= nv || t.z >= nv)
        return Status::error(Errc::kInvalidMesh, "render: mesh '" + mesh.name +
                                                     "': a triangle indexes past its " +
                                                     std::to_string(nv) + " vertices");
    if (triangle_mesh_.size() + mesh.triangles.size() >= (1u << 31))
      return Status::error(Errc::kInvalidMesh, "render: too many triangles");
    MeshData& md = meshes_[m];
    md.first_triangle = static_cast<std::uint32_t>(triangle_mesh_.size());
    triangle_mesh_.insert(triangle_mesh_.end(), mesh.triangles.size(), static_cast<std::uint32_t>(m));
    md.weld.resize(nv);
    std::unordered_map<PosKey, std::uint32_t, PosKeyHash> first;
    first.reserve(nv);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const float cell = std::max(1e-6f * glm::length(hi - lo), 1e-30f);
    for (std::size_t v = 0; v < nv; ++v)
      md.weld[v] =
          first.emplace(key_of(mesh.positions[v], cell), static_cast<std::uint32_t>(v)).first->second;
    md.closed = is_closed(mesh, md.weld);
    if (!md.closed && mesh.role == MeshRole::kSkin) {
      fba::MeshTopology topo;
      if (fba::build_topology(mesh, &topo))
        for (const auto& loop : topo.boundary_loops) md.loops.push_back(loop.vertices);
      md.loop_boxes.resize(md.loops.size());
    }
    md.normals.resize(nv);
    md.screen.resize(nv);
    md.light.resize(nv);
    max_vertices = std::max(max_vertices, nv);

    MaterialData& mat = materials_[m];
    const bool textured = mesh.texture >= 0 &&
                          static_cast<std::size_t>(mesh.texture) < face.textures.size() &&
                          face.textures[mesh.texture].width > 0 &&
                          face.textures[mesh.texture].rgba.size() ==
                              static_cast<std::size_t>(face.textures[mesh.texture].width) *
                                  face.textures[mesh.texture].height * 4 &&
                          mesh.uvs.size() == nv;
    if (textured) mat.texture = &face.textures[mesh.texture];
    const glm::vec3 base(mesh.base_color);
    switch (mesh.role) {
      case MeshRole::kSkin:
        mat.back_is_inside = true;
        mat.color = textured ? base : palette.skin;
        mat.specular = 0.06f;
        mat.shininess = 12.0f;
        break;
      case MeshRole::kEyeLeft:
      case MeshRole::kEyeRight: {
        mat.color = textured ? base : glm::vec3(1.0f);
        mat.kind = textured ? kKindPlain : kKindPaintedEye;
        mat.specular = 0.45f;
        mat.shininess = 80.0f;
        mat.eye_centre = nv ? 0.5f * (lo + hi) : glm::vec3(0.0f);  // bounding-box centre
        const FpId pupil = mesh.role == MeshRole::kEyeLeft ? FpId{3, 5} : FpId{3, 6};
        mat.eye_axis = glm::vec3(0, 0, 1);
        if (face.has_fp(pupil)) {
          const glm::vec3 d = face.fp_position(pupil) - mat.eye_centre;
          if (glm::length(d) > 1e-6f && d.z > 0.0f) mat.eye_axis = glm::normalize(d);
        }
        break;
      }
      case MeshRole::kTeethUpper:
      case MeshRole::kTeethLower:
      case MeshRole::kTongue:
        mat.color = textured ? base
                    : mesh.role == MeshRole::kTongue ? palette.tongue
                                                     : palette.teeth;
        mat.kind = kKindMouthPart;
        mat.specular = mesh.role == MeshRole::kTongue ? 0.15f : 0.25f;
        mat.shininess = 30.0f;
        mat.lip_z = lip_z;
        mat.depth_scale = mouth_width > 0.0f ? 1.0f / (0.5f * mouth_width) : 0.0f;
        break;
      case MeshRole::kOther:
        mat.color = base;
        mat.specular = 0.05f;
        mat.shininess = 10.0f;
        break;
    }
  }
  accum_.resize(max_vertices);
  find_cavities(face);

  // Lights are fixed to the camera: rotate camera-space directions to model space.
  const glm::mat3 to_model = glm::transpose(glm::mat3(camera_.view));
  key_dir_ = glm::normalize(to_model * kKeyCamera);
  fill_dir_ = glm::normalize(to_model * kFillCamera);
  background_linear_ = srgb(options.background[0], options.background[1], options.background[2]);
  raster_.resize(options.width * options.supersample, options.height * options.supersample);
  ready_ = true;
  return Status::success();
}

void Renderer::find_cavities(const fba::Face& face) {
  cavities_.clear();
  const int skin = face.find_mesh(MeshRole::kSkin);
  if (skin < 0) return;
  const fba::Mesh& mesh = face.meshes[skin];
  fba::MeshTopology topo;
  if (!fba::build_topology(mesh, &topo)) return;
  // The closed boundary loop nearest `centre`, within `max_dist`, no wider than
  // `max_radius` (which excludes a face mask's outer border).
  auto find_loop = [&](glm::vec3 centre, float max_dist, float max_radius) {
    int best = -1;
    float best_dist = 0.0f;
    for (std::size_t i = 0; i < topo.boundary_loops.size(); ++i) {
      const auto& loop = topo.boundary_loops[i];
      if (!loop.closed || loop.vertices.size() < 3) continue;
      glm::vec3 c(0.0f);
      for (auto v : loop.vertices) c += mesh.positions[v];
      c /= static_cast<float>(loop.vertices.size());
      float radius = 0.0f;
      for (auto v : loop.vertices) radius = std::max(radius, glm::length(mesh.positions[v] - c));
      const float dist = glm::length(c - centre);
      if (radius > max_radius || dist > max_dist) continue;
      if (best < 0 || dist < best_dist) best = static_cast<int>(i), best_dist = dist;
    }
    return best;
  };
  auto add = [&](int loop_index, bool eye, float depth) {
    Cavity cav;
    cav.eye = eye;
    cav.mesh = skin;
    cav.loop = topo.boundary_loops[loop_index].vertices;
    cav.depth = depth;
    // Newell normal of the neutral loop; make it point to the front (+Z).
    glm::vec3 n(0.0f);
    for (std::size_t i = 0; i < cav.loop.size(); ++i)
      n += glm::cross(mesh.positions[cav.loop[i]], mesh.positions[cav.loop[(i + 1) % cav.loop.size()]]);
    cav.sign = n.z < 0.0f ? -1.0f : 1.0f;
    cav.screen.resize(cav.loop.size() + 1);
    cav.points.resize(cav.loop.size() + 1);
    cav.first_triangle = static_cast<std::uint32_t>(triangle_mesh_.size());
    triangle_mesh_.insert(triangle_mesh_.end(), cav.loop.size(),
                          static_cast<std::uint32_t>(face.meshes.size() + cavities_.size()));
    cavities_.push_back(std::move(cav));
  };

  // Mouth: the inner-lip loop.
  if (face.has_fp({8, 3}) && face.has_fp({8, 4})) {
    const float mw0 = glm::length(face.fp_position({8, 3}) - face.fp_position({8, 4}));
    bool have_centre = true;
    glm::vec3 centre(0.0f);
    if (face.has_fp({2, 2}) && face.has_fp({2, 3}))
      centre = 0.5f * (face.fp_position({2, 2}) + face.fp_position({2, 3}));
    else if (face.has_fp({8, 1}) && face.has_fp({8, 2}))
      centre = 0.5f * (face.fp_position({8, 1}) + face.fp_position({8, 2}));
    else
      have_centre = false;
    if (have_centre && mw0 > 0.0f) {
      const int loop = find_loop(centre, 0.4f * mw0, 0.8f * mw0);
      if (loop >= 0) add(loop, false, 0.6f * mw0);
    }
  }
  // Eyes, only when the face has no eyeball meshes.
  if (face.find_mesh(MeshRole::kEyeLeft) < 0 && face.find_mesh(MeshRole::kEyeRight) < 0 &&
      face.has_fp({3, 5}) && face.has_fp({3, 6})) {
    const float es0 = glm::length(face.fp_position({3, 5}) - face.fp_position({3, 6}));
    for (FpId pupil : {FpId{3, 5}, FpId{3, 6}}) {
      const int loop = find_loop(face.fp_position(pupil), 0.25f * es0, 0.45f * es0);
      if (loop >= 0) add(loop, true, 0.0f);  // depth set per frame from the loop radius
    }
  }
}

glm::vec3 Renderer::shade(std::uint32_t id, glm::vec2 p, const fba::MeshPositions& positions) const {
  const Palette& palette = *palette_;
  const std::uint32_t global = id >> 1;
  const std::uint32_t m = triangle_mesh_[global];
  if (m >= meshes_.size()) {
    const Cavity& cav = cavities_[m - meshes_.size()];
    const std::size_t k = global - cav.first_triangle;
    const std::size_t nl = cav.loop.size();
    const glm::vec3 w = perspective_barycentrics(cav.screen[k], cav.screen[(k + 1) % nl], cav.screen[nl], p);
    if (!cav.eye) return palette.inner_mouth * (1.0f - 0.75f * w.z);  // darker towards the back
    // Painted eye: planar offset from the opening's centre, in loop radii.
    const glm::vec3 point = w.x * cav.points[k] + w.y * cav.points[(k + 1) % nl] + w.z * cav.points[nl];
    glm::vec3 off = point - cav.centre;
    off -= glm::dot(off, cav.normal) * cav.normal;
    const float r = cav.radius > 0.0f ? glm::length(off) / cav.radius : 0.0f;
    const float iris_r = 0.42f, pupil_r = 0.17f, soft = 0.03f;
    const float in_iris = 1.0f - smooth_step(iris_r - soft, iris_r + soft, r);
    const float in_pupil = 1.0f - smooth_step(pupil_r - soft, pupil_r + soft, r);
    const glm::vec3 iris = glm::mix(palette.iris, palette.iris_rim, smooth_step(iris_r * 0.6f, iris_r, r));
    const glm::vec3 color = glm::mix(glm::mix(palette.sclera, iris, in_iris), palette.pupil, in_pupil);
    // A spherical normal gives the eye its roundness and highlight.
    const glm::vec3 n = glm::normalize(cav.normal + (cav.radius > 0.0f ? off / cav.radius : glm::vec3(0.0f)) * 0.9f);
    const glm::vec3 view = glm::normalize(camera_.eye - point);
    const float key = std::max(0.0f, glm::dot(n, key_dir_));
    const float fill = std::max(0.0f, glm::dot(n, fill_dir_));
    const glm::vec3 h = glm::normalize(key_dir_ + view);
    const float c = std::max(0.0f, glm::dot(n, h));
    const float specular = key > 0.0f ? 0.45f * c / (80.0f - 80.0f * c + c) : 0.0f;
    return color * (kAmbient + kKey * key + kFill * fill) + glm::vec3(specular);
  }
  const MeshData& md = meshes_[m];
  const fba::Mesh& mesh = face_->meshes[m];
  const glm::uvec3 t = mesh.triangles[global - md.first_triangle];
  const MaterialData& mat = materials_[m];

  // The inside of the head (seen through the mouth, eye or neck openings) is
  // dark; other open meshes (hair, brows, throat) are lit on both sides.
  const bool back = (id & 1u) != 0;
  if (back && mat.back_is_inside) return palette.inner_mouth;

  const glm::vec3 w =
      perspective_barycentrics(md.screen[t.x], md.screen[t.y], md.screen[t.z], p);
  glm::vec3 color = mat.color;
  if (mat.texture) {
    const glm::vec2 uv = w.x * mesh.uvs[t.x] + w.y * mesh.uvs[t.y] + w.z * mesh.uvs[t.z];
    color *= sample_texture(*mat.texture, uv, to_linear_);
  }
  if (mat.kind != kKindPaintedEye) {
    // Gouraud: lighting interpolated from the vertices (render() computed it).
    const glm::vec4 l = w.x * md.light[t.x] + w.y * md.light[t.y] + w.z * md.light[t.z];
    return back ? color * l.z + glm::vec3(l.w) : color * l.x + glm::vec3(l.y);
  }

  // Painted eyes are lit per pixel (their highlight is small and sharp).
  const std::vector<glm::vec3>& pos = positions[m].empty() ? mesh.positions : positions[m];
  const glm::vec3 point = w.x * pos[t.x] + w.y * pos[t.y] + w.z * pos[t.z];
  glm::vec3 n = w.x * md.normals[t.x] + w.y * md.normals[t.y] + w.z * md.normals[t.z];
  const float len = glm::length(n);
  n = len > 0.0f ? n / len : glm::vec3(0, 0, 1);
  if (back) n = -n;
  const glm::vec3 view = glm::normalize(camera_.eye - point);
  {
    // Painted on the neutral eyeball, so it turns with the eye.
    const glm::vec3 neutral =
        w.x * mesh.positions[t.x] + w.y * mesh.positions[t.y] + w.z * mesh.positions[t.z];
    const glm::vec3 d = neutral - mat.eye_centre;
    const float dl = glm::length(d);
    const float c = dl > 0.0f ? glm::dot(d / dl, mat.eye_axis) : 0.0f;
    const float in_iris = smooth_step(kIrisCos - kEdgeSoftness, kIrisCos + kEdgeSoftness, c);
    const float in_pupil = smooth_step(kPupilCos - kEdgeSoftness * 0.5f, kPupilCos + kEdgeSoftness * 0.5f, c);
    // Iris darkens towards its rim.
    const float rim = smooth_step(kIrisCos, kIrisCos + 0.06f, c);
    const glm::vec3 iris = glm::mix(palette.iris_rim, palette.iris, rim);
    color = glm::mix(glm::mix(palette.sclera, iris, in_iris), palette.pupil, in_pupil);
  }
  const glm::vec2 l = light(n, view, mat.specular, mat.shininess);
  return color * l.x + glm::vec3(l.y);
}

glm::vec2 Renderer::light(glm::vec3 n, glm::vec3 view, float specular, float shininess) const {
  const float key = std::max(0.0f, glm::dot(n, key_dir_));
  const float fill = std::max(0.0f, glm::dot(n, fill_dir_));
  float spec = 0.0f;
  if (specular > 0.0f && key > 0.0f) {
    // Schlick's rational approximation of cos^n (no pow()).
    const glm::vec3 h = glm::normalize(key_dir_ + view);
    const float c = std::max(0.0f, glm::dot(n, h));
    spec = specular * c / (shininess - shininess * c + c);
  }
  return {kAmbient + kKey * key + kFill * fill, spec};
}

// Based on: a z-buffered rasterizer of triangle ids (player/render/rasterizer.h),
// then shading once per distinct triangle of each pixel (resolve).
Status Renderer::render(const fba::MeshPositions& positions, fba::Image* out) {
  if (Status s = check_positions(positions); !s) return s;
  raster_.clear();
  for (std::size_t m = 0; m < face_->meshes.size(); ++m) {
    const std::vector<glm::vec3>& pos = positions[m].empty() ? face_->meshes[m].positions : positions[m];
    shade_vertices(m, pos);
    draw_mesh(m);
  }
  draw_cavities(positions);
  resolve(positions, out);
  return Status::success();
}

// Errors of render(): not initialised, position sets that do not match the face.
Status Renderer::check_positions(const fba::MeshPositions& positions) const {
  if (!ready_) return Status::error(Errc::kInvalidArgument, "render: renderer not initialised");
  const fba::Face& face = *face_;
  if (positions.size() != face.meshes.size())
    return Status::error(Errc::kInvalidArgument,
                         "render: " + std::to_string(positions.size()) + " position sets for " +
                             std::to_string(face.meshes.size()) + " meshes");
  for (std::size_t m = 0; m < positions.size(); ++m)
    if (!positions[m].empty() && positions[m].size() != face.meshes[m].positions.size())
      return Status::error(Errc::kInvalidArgument,
                           "render: mesh '" + face.meshes[m].name + "' has " +
                               std::to_string(face.meshes[m].positions.size()) + " vertices, got " +
                               std::to_string(positions[m].size()) + " positions");
  return Status::success();
}

// Normals of the deformed mesh m (welded), screen positions and per-vertex lighting.
void Renderer::shade_vertices(std::size_t m, const std::vector<glm::vec3>& pos) {
  const fba::Mesh& mesh = face_->meshes[m];
  MeshData& md = meshes_[m];
  const int sw = raster_.width(), sh = raster_.height();
  // Normals of the deformed surface, accumulated on welded vertices.
  std::fill(accum_.begin(), accum_.begin() + pos.size(), glm::vec3(0.0f));
  for (const auto& t : mesh.triangles) {
    const glm::vec3 n = glm::cross(pos[t.y] - pos[t.x], pos[t.z] - pos[t.x]);  // |n| = 2·area
    accum_[md.weld[t.x]] += n;
    accum_[md.weld[t.y]] += n;
    accum_[md.weld[t.z]] += n;
  }
  const MaterialData& mat = materials_[m];
  for (std::size_t v = 0; v < pos.size(); ++v) {
    const glm::vec3 a = accum_[md.weld[v]];
    const float len = glm::length(a);
    const glm::vec3 n = len > 0.0f ? a / len : glm::vec3(0, 0, 1);
    md.normals[v] = n;
    md.screen[v] = to_screen(camera_.view_projection * glm::vec4(pos[v], 1.0f), sw, sh);
    if (mat.kind == kKindPaintedEye) continue;  // lit per pixel
    // Lighting of both sides, scaled by the mouth parts' occlusion: deeper
    // behind the lips (neutral z) is darker, up to 65% at half a mouth width.
    float occlusion = 1.0f;
    if (mat.kind == kKindMouthPart && mat.depth_scale > 0.0f)
      occlusion = 1.0f - 0.65f * std::clamp((mat.lip_z - mesh.positions[v].z) * mat.depth_scale, 0.0f, 1.0f);
    const glm::vec3 view = glm::normalize(camera_.eye - pos[v]);
    const glm::vec2 front = light(n, view, mat.specular, mat.shininess);
    const glm::vec2 back = light(-n, view, mat.specular, mat.shininess);
    md.light[v] = occlusion * glm::vec4(front, back);
  }
}

// Rasterizes mesh m's triangles (culled: a closed mesh's back faces, an open
// skin's back faces outside its openings) from shade_vertices' screen positions.
void Renderer::draw_mesh(std::size_t m) {
  const fba::Mesh& mesh = face_->meshes[m];
  MeshData& md = meshes_[m];
  for (std::size_t l = 0; l < md.loops.size(); ++l) {
    glm::vec4 box(1e30f, 1e30f, -1e30f, -1e30f);
    for (std::uint32_t v : md.loops[l]) {
      const ScreenVertex& sv = md.screen[v];
      box = glm::vec4(std::min(box.x, sv.x), std::min(box.y, sv.y), std::max(box.z, sv.x), std::max(box.w, sv.y));
    }
    md.loop_boxes[l] = box;
  }
  const bool cull_back = !md.loops.empty();  // open skin: back faces only inside openings
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const glm::uvec3 t = mesh.triangles[i];
    const ScreenVertex &a = md.screen[t.x], &b = md.screen[t.y], &c = md.screen[t.z];
    const bool back = screen_area2(a, b, c) < 0.0f;
    if (back && md.closed) continue;
    if (back && cull_back) {
      const float x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
      const float y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
      bool seen = false;
      for (const glm::vec4& box : md.loop_boxes)
        if (x1 >= box.x && x0 <= box.z && y1 >= box.y && y0 <= box.w) {
          seen = true;
          break;
        }
      if (!seen) continue;
    }
    const std::uint32_t global = md.first_triangle + static_cast<std::uint32_t>(i);
    raster_.draw(a, b, c, (global << 1) | (back ? 1u : 0u));
  }
}

// The cavities, from the deformed loops. Both windings are drawn (seen from
// inside); the skin in front hides them when the opening is closed.
void Renderer::draw_cavities(const fba::MeshPositions& positions) {
  const fba::Face& face = *face_;
  const int sw = raster_.width(), sh = raster_.height();
  for (std::size_t k = 0; k < cavities_.size(); ++k) {
    Cavity& cav = cavities_[k];
    const std::vector<glm::vec3>& pos =
        positions[cav.mesh].empty() ? face.meshes[cav.mesh].positions : positions[cav.mesh];
    const std::size_t nl = cav.loop.size();
    glm::vec3 c(0.0f), n(0.0f);
    for (std::size_t i = 0; i < nl; ++i) {
      cav.points[i] = pos[cav.loop[i]];
      c += cav.points[i];
      n += glm::cross(pos[cav.loop[i]], pos[cav.loop[(i + 1) % nl]]);
    }
    c /= static_cast<float>(nl);
    const float len = glm::length(n);
    n = len > 0.0f ? n * (cav.sign / len) : glm::vec3(0, 0, 1);
    float radius = 0.0f;
    for (std::size_t i = 0; i < nl; ++i) radius = std::max(radius, glm::length(cav.points[i] - c));
    cav.centre = c;
    cav.normal = n;
    cav.radius = radius;
    // Eye caps sit a little behind the lids, a mouth cavity deep behind the lips.
    cav.points[nl] = c - (cav.eye ? 0.25f * radius : cav.depth) * n;
    for (std::size_t i = 0; i <= nl; ++i) {
      cav.screen[i] = to_screen(camera_.view_projection * glm::vec4(cav.points[i], 1.0f), sw, sh);
      // The mouth cavity is a backdrop: drawn at the far end of the depth range,
      // it shows only where the face's own geometry (lips, teeth, tongue, a
      // mouth interior mesh, the inside of the head) leaves the opening empty.
      if (!cav.eye) cav.screen[i].z = kBackdropDepth;
    }
    for (std::size_t i = 0; i < nl; ++i)
      raster_.draw(cav.screen[i], cav.screen[(i + 1) % nl], cav.screen[nl],
                   (cav.first_triangle + static_cast<std::uint32_t>(i)) << 1);
  }
}

// Resolve into *out (sRGB, options_.width x options_.height): shade each
// distinct triangle of a pixel once, weight by its samples.
void Renderer::resolve(const fba::MeshPositions& positions, fba::Image* out) const {
  const int ss = options_.supersample;
  const int sw = raster_.width();
  out->width = options_.width;
  out->height = options_.height;
  out->rgba.resize(static_cast<std::size_t>(out->width) * out->height * 4);
  const std::uint32_t* ids = raster_.ids().data();
  const std::uint8_t* to_srgb = tables().to_srgb.data();
  const int n = ss * ss;
  const float inv_n = 1.0f / static_cast<float>(n);
  std::array<std::uint32_t, 16> group_id{};
  std::array<int, 16> group_count{};
  std::array<glm::vec2, 16> group_sum{};
  for (int py = 0; py < options_.height; ++py) {
    std::uint8_t* row = &out->rgba[static_cast<std::size_t>(py) * out->width * 4];
    for (int px = 0; px < options_.width; ++px) {
      const std::uint32_t* s0 = ids + static_cast<std::size_t>(py * ss) * sw + px * ss;
      // Fast path: one surface (or none) covers the whole pixel.
      bool uniform = true;
      for (int j = 0; j < ss && uniform; ++j)
        for (int i = 0; i < ss; ++i)
          if (s0[j * sw + i] != s0[0]) {
            uniform = false;
            break;
          }
      glm::vec3 c;
      if (uniform) {
        c = s0[0] == kNoTriangle ? background_linear_
                                 : shade(s0[0], glm::vec2((px + 0.5f) * ss, (py + 0.5f) * ss), positions);
      } else {
        int groups = 0;
        for (int j = 0; j < ss; ++j)
          for (int i = 0; i < ss; ++i) {
            const std::uint32_t id = s0[j * sw + i];
            int g = 0;
            while (g < groups && group_id[g] != id) ++g;
            if (g == groups) {
              group_id[g] = id;
              group_count[g] = 0;
              group_sum[g] = glm::vec2(0.0f);
              ++groups;
            }
            ++group_count[g];
            group_sum[g] += glm::vec2(px * ss + i + 0.5f, py * ss + j + 0.5f);
          }
        c = glm::vec3(0.0f);
        for (int g = 0; g < groups; ++g) {
          const glm::vec3 gc = group_id[g] == kNoTriangle
                                   ? background_linear_
                                   : shade(group_id[g], group_sum[g] / float(group_count[g]), positions);
          c += gc * (static_cast<float>(group_count[g]) * inv_n);
        }
      }
      row[px * 4 + 0] = to_srgb[srgb_index(c.x)];
      row[px * 4 + 1] = to_srgb[srgb_index(c.y)];
      row[px * 4 + 2] = to_srgb[srgb_index(c.z)];
      row[px * 4 + 3] = 255;
    }
  }
}

Status render_face(const fba::Face& face, const fba::MeshPositions& positions,
                   const RenderOptions& options, fba::Image* out) {
  Renderer r;
  Status s = r.init(face, options);
  if (!s) return s;
  return r.render(positions, out);
}

}  // namespace fba::player
