// The glTF writer core (see the header for what is written and why).
//
// Based on: the glTF 2.0 specification §3.6.2 (buffer views, 4-byte
// alignment), §3.6.2.3 (sparse accessors: no bufferView means implicit zeros,
// strictly increasing indices), §3.7.2.1 (POSITION min/max, unit NORMAL),
// §3.8-3.9 (textures, samplers, materials), §4.4 (GLB).
#include "player/gltf/gltf_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <glm/geometric.hpp>

#include "player/render/png.h"

namespace fba::player {
namespace {

namespace tg = tinygltf;

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Component-wise min/max of v (plus the origin when `with_zero`).
void bounds(const glm::vec3* v, std::size_t count, bool with_zero, std::vector<double>* lo, std::vector<double>* hi) {
  for (int c = 0; c < 3; ++c) {
    double l = with_zero ? 0.0 : std::numeric_limits<double>::infinity();
    double h = with_zero ? 0.0 : -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < count; ++i) {
      l = std::min(l, double(v[i][c]));
      h = std::max(h, double(v[i][c]));
    }
    if (count == 0 && !with_zero) l = h = 0.0;
    (*lo)[static_cast<std::size_t>(c)] = l;
    (*hi)[static_cast<std::size_t>(c)] = h;
  }
}

}  // namespace

GltfBuilder::GltfBuilder(std::string generator, std::size_t max_bytes) : max_bytes_(max_bytes) {
  model.buffers.resize(1);
  model.asset.version = "2.0";
  model.asset.generator = std::move(generator);
}

int GltfBuilder::add_view(const void* data, std::size_t size, int target) {
  std::vector<unsigned char>& buf = model.buffers[0].data;
  const std::size_t offset = (buf.size() + 3) & ~std::size_t{3};
  if (over_ || offset + size > max_bytes_) {
    over_ = true;
  } else {
    buf.resize(offset + size);
    if (size > 0) std::memcpy(buf.data() + offset, data, size);
  }
  tg::BufferView view;
  view.buffer = 0;
  view.byteOffset = over_ ? 0 : offset;
  view.byteLength = size;
  view.target = target;
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size() - 1);
}

int GltfBuilder::add_accessor(int view, int component, int type, std::size_t count, std::vector<double> lo,
                              std::vector<double> hi) {
  tg::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(lo);
  a.maxValues = std::move(hi);
  model.accessors.push_back(std::move(a));
  return static_cast<int>(model.accessors.size() - 1);
}

int GltfBuilder::add_vec3(const std::vector<glm::vec3>& v, int target) {
  std::vector<double> lo(3, 0.0), hi(3, 0.0);
  bounds(v.data(), v.size(), v.empty(), &lo, &hi);
  const int view = add_view(v.data(), v.size() * sizeof(glm::vec3), target);
  return add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, v.size(), lo, hi);
}

int GltfBuilder::add_target(std::size_t n, const std::uint32_t* index, const glm::vec3* deltas, std::size_t count) {
  const bool wide = n > 65536;
  const std::size_t index_size = wide ? 4 : 2;
  std::vector<double> lo(3, 0.0), hi(3, 0.0);
  bounds(deltas, count, count < n, &lo, &hi);
  if (count == 0 || count * (index_size + sizeof(glm::vec3)) < n * sizeof(glm::vec3)) {
    static const std::uint32_t kZeroIndex = 0;
    static const glm::vec3 kZeroDelta{0.0f};
    if (count == 0) {
      index = &kZeroIndex;
      deltas = &kZeroDelta;
      count = 1;
    }
    int index_view;
    if (wide) {
      index_view = add_view(index, count * 4, 0);
    } else {
      scratch16_.resize(count);
      for (std::size_t i = 0; i < count; ++i) scratch16_[i] = static_cast<std::uint16_t>(index[i]);
      index_view = add_view(scratch16_.data(), count * 2, 0);
    }
    const int value_view = add_view(deltas, count * sizeof(glm::vec3), 0);
    const int acc = add_accessor(-1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n, lo, hi);
    tg::Accessor& a = model.accessors[static_cast<std::size_t>(acc)];
    a.sparse.isSparse = true;
    a.sparse.count = static_cast<int>(count);
    a.sparse.indices.bufferView = index_view;
    a.sparse.indices.byteOffset = 0;
    a.sparse.indices.componentType = wide ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    a.sparse.values.bufferView = value_view;
    a.sparse.values.byteOffset = 0;
    return acc;
  }
  scratch3_.assign(n, glm::vec3(0.0f));
  for (std::size_t i = 0; i < count; ++i) scratch3_[index[i]] = deltas[i];
  return add_vec3(scratch3_, TINYGLTF_TARGET_ARRAY_BUFFER);
}

int GltfBuilder::add_floats(const std::vector<float>& v, int type, std::size_t count, bool with_bounds) {
  const int view = add_view(v.data(), v.size() * sizeof(float), 0);
  std::vector<double> lo, hi;
  if (with_bounds) {
    const std::size_t comps = count ? v.size() / count : 1;
    lo.assign(comps, std::numeric_limits<double>::infinity());
    hi.assign(comps, -std::numeric_limits<double>::infinity());
    for (std::size_t c = 0; c < comps; ++c)
      for (std::size_t i = 0; i < count; ++i) {
        lo[c] = std::min(lo[c], double(v[i * comps + c]));
        hi[c] = std::max(hi[c], double(v[i * comps + c]));
      }
  }
  return add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, type, count, lo, hi);
}

Status check_face_meshes(const Face& face) {
  if (face.meshes.empty()) return Status::error(Errc::kInvalidMesh, "the face has no meshes");
  for (const Mesh& mesh : face.meshes) {
    if (mesh.positions.empty()) return Status::error(Errc::kInvalidMesh, "mesh '" + mesh.name + "' has no vertices");
    for (const glm::vec3& p : mesh.positions)
      if (!finite(p)) return Status::error(Errc::kInvalidMesh, "mesh '" + mesh.name + "': non-finite position");
    for (const glm::uvec3& t : mesh.triangles)
      if (t.x >= mesh.positions.size() || t.y >= mesh.positions.size() || t.z >= mesh.positions.size())
        return Status::error(Errc::kInvalidMesh, "mesh '" + mesh.name + "': triangle index past its " +
                                                     std::to_string(mesh.positions.size()) + " vertices");
  }
  return Status::success();
}

Status add_face_textures(const Face& face, GltfBuilder* b, std::vector<int>* texture_of) {
  tg::Model& model = b->model;
  texture_of->assign(face.textures.size(), -1);
  for (std::size_t t = 0; t < face.textures.size(); ++t) {
    const Image& image = face.textures[t];
    if (image.width <= 0 || image.height <= 0) continue;  // nothing to embed
    std::vector<std::uint8_t> png;
    if (Status st = encode_png(image, PngOptions{}, &png); !st)
      return Status::error(st.code, "texture " + std::to_string(t) + ": " + st.message);
    if (model.samplers.empty()) {
      tg::Sampler sampler;
      sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
      sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
      sampler.wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT;
      sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
      model.samplers.push_back(sampler);
    }
    tg::Image img;
    img.name = "texture" + std::to_string(t);
    img.mimeType = "image/png";
    img.bufferView = b->add_view(png.data(), png.size(), 0);
    model.images.push_back(img);
    tg::Texture tex;
    tex.source = static_cast<int>(model.images.size() - 1);
    tex.sampler = 0;
    model.textures.push_back(tex);
    (*texture_of)[t] = static_cast<int>(model.textures.size() - 1);
  }
  return Status::success();
}

Status feature_point_extras(const Face& face, FeaturePointExtras* out) {
  out->mesh.assign(face.meshes.size(), {});
  out->scene.clear();
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = face.fps[static_cast<std::size_t>(d)];
    if (!fp) continue;
    const std::string key = to_string(fp_from_dense_index(d));
    if (fp->mesh >= 0) {
      if (fp->mesh >= static_cast<int>(face.meshes.size()) || fp->vertex < 0 ||
          fp->vertex >= static_cast<int>(face.meshes[static_cast<std::size_t>(fp->mesh)].positions.size()))
        return Status::error(Errc::kInvalidArgument, "feature point " + key + ": mesh " + std::to_string(fp->mesh) +
                                                         " vertex " + std::to_string(fp->vertex) + " does not exist");
      out->mesh[static_cast<std::size_t>(fp->mesh)][key] = tg::Value(fp->vertex);
    } else {
      tg::Value::Object o;
      o["position"] = vec3_value(fp->position);
      out->scene[key] = tg::Value(o);
    }
  }
  return Status::success();
}

std::vector<glm::vec3> unit_normals(const Mesh& mesh) {
  std::vector<glm::vec3> n = mesh.normals;
  if (n.size() != mesh.positions.size()) {
    Mesh copy = mesh;
    compute_normals(copy);
    n = std::move(copy.normals);
  }
  for (glm::vec3& v : n) {
    const float len = finite(v) ? glm::length(v) : 0.0f;
    v = len > 1e-20f ? v / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
  return n;
}

tg::Primitive face_primitive(const Face& face, std::size_t mi, const std::vector<int>& texture_of, GltfBuilder* b) {
  const Mesh& m = face.meshes[mi];
  const std::size_t n = m.positions.size();
  tg::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = b->add_vec3(m.positions, TINYGLTF_TARGET_ARRAY_BUFFER);
  {
    const std::vector<glm::vec3> normals = unit_normals(m);
    const int view = b->add_view(normals.data(), normals.size() * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["NORMAL"] = b->add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  }
  const bool has_uv = m.uvs.size() == n;
  if (has_uv) {
    const int view = b->add_view(m.uvs.data(), n * sizeof(glm::vec2), TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["TEXCOORD_0"] = b->add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n);
  }
  if (!m.triangles.empty()) {
    int view;
    int component;
    if (n <= 65535) {
      std::vector<std::uint16_t> idx;
      idx.reserve(m.triangles.size() * 3);
      for (const glm::uvec3& t : m.triangles)
        for (int c = 0; c < 3; ++c) idx.push_back(static_cast<std::uint16_t>(t[c]));
      view = b->add_view(idx.data(), idx.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      component = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      view = b->add_view(m.triangles.data(), m.triangles.size() * sizeof(glm::uvec3),
                         TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      component = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    prim.indices = b->add_accessor(view, component, TINYGLTF_TYPE_SCALAR, m.triangles.size() * 3);
  }

  tg::Material mat;
  mat.name = m.name;
  mat.pbrMetallicRoughness.baseColorFactor = {m.base_color.r, m.base_color.g, m.base_color.b, m.base_color.a};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  if (has_uv && m.texture >= 0 && m.texture < static_cast<int>(texture_of.size()) &&
      texture_of[static_cast<std::size_t>(m.texture)] >= 0)
    mat.pbrMetallicRoughness.baseColorTexture.index = texture_of[static_cast<std::size_t>(m.texture)];
  if (m.base_color.a < 1.0f) mat.alphaMode = "BLEND";
  // Hair and other single-layer meshes show both sides. The skin stays
  // single-sided: its back faces (the mouth's inside) are culled, so the teeth
  // and tongue show through an open mouth as in our renderer.
  mat.doubleSided = m.role == MeshRole::kOther;
  b->model.materials.push_back(mat);
  prim.material = static_cast<int>(b->model.materials.size() - 1);
  return prim;
}

int add_face_mesh_node(const Mesh& m, tg::Primitive primitive, const tg::Value::Object& fps,
                       const std::vector<std::string>& target_names, const tg::Value::Object& mpeg4_more,
                       GltfBuilder* b) {
  tg::Model& model = b->model;
  tg::Mesh gm;
  gm.name = m.name;
  const std::size_t targets = primitive.targets.size();
  gm.primitives.push_back(std::move(primitive));
  if (targets > 0) gm.weights.assign(targets, 0.0);
  tg::Value::Object mx = mpeg4_more;
  mx["role"] = tg::Value(std::string(to_string(m.role)));
  if (m.role == MeshRole::kOther) mx["follows"] = tg::Value(std::string(m.follows == Attachment::kSkin ? "skin" : "head"));
  if (!fps.empty()) mx["feature_points"] = tg::Value(fps);
  tg::Value::Object extras;
  extras["mpeg4"] = tg::Value(mx);
  if (!target_names.empty()) extras["targetNames"] = string_array(target_names);
  gm.extras = tg::Value(extras);
  model.meshes.push_back(std::move(gm));

  tg::Node node;
  node.name = m.name;
  node.mesh = static_cast<int>(model.meshes.size() - 1);
  model.nodes.push_back(std::move(node));
  return static_cast<int>(model.nodes.size() - 1);
}

void add_face_scene(const Face& face, std::vector<int> nodes, const tg::Value::Object& scene_fps, GltfBuilder* b) {
  tg::Scene scene;
  scene.name = face.name.empty() ? "face" : face.name;
  scene.nodes = std::move(nodes);
  tg::Value::Object sx;
  sx["version"] = tg::Value(1);
  if (!scene_fps.empty()) sx["feature_points"] = tg::Value(scene_fps);
  tg::Value::Object extras;
  extras["mpeg4"] = tg::Value(sx);
  scene.extras = tg::Value(extras);
  b->model.scenes.push_back(std::move(scene));
  b->model.defaultScene = 0;
}

Status serialise_gltf(GltfBuilder& b, bool binary, std::vector<std::uint8_t>* out) {
  std::ostringstream stream;
  tg::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&b.model, stream, !binary, binary))
    return Status::error(Errc::kIoError, "tinygltf could not serialise the model");
  const std::string bytes = stream.str();
  out->assign(bytes.begin(), bytes.end());
  return Status::success();
}

tg::Value string_array(const std::vector<std::string>& names) {
  tg::Value::Array a;
  a.reserve(names.size());
  for (const std::string& s : names) a.emplace_back(s);
  return tg::Value(std::move(a));
}

tg::Value vec3_value(const glm::vec3& v) {
  return tg::Value(tg::Value::Array{tg::Value(double(v.x)), tg::Value(double(v.y)), tg::Value(double(v.z))});
}

}  // namespace fba::player
