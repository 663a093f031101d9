// glTF 2.0 animation export on tinygltf (private to this file).
//
// Based on: the glTF 2.0 specification: §3.6.2 buffer views and alignment,
// §3.6.2.3 sparse accessors (no bufferView: implicit zeros, strictly
// increasing indices), §3.7.2.2 morph targets (POSITION deltas need min/max),
// §3.7.3 skins (jointMatrix = globalTransform(joint) · inverseBindMatrix; the
// skinned mesh node's own transform is ignored, so mesh nodes stay at the root
// with none), §3.11 animations (LINEAR weights/translation, slerp rotation,
// strictly increasing input times), §4.4 GLB. The mapping of Rig joints to
// nodes is the one fba/rig/rig.h states.
#include "player/gltf/gltf_export.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <tiny_gltf.h>

#include "codec/atomic_file.h"
#include "fba/mapping/fap_mapping.h"
#include "player/render/png.h"

namespace fba::player {
namespace {

namespace tg = tinygltf;

// The feature point each joint pivots on (fba/rig/rig.h: head about 7.1, jaw on
// the line through 10.8 parallel to X, eyeballs behind the pupils 3.5 / 3.6).
constexpr const char* kJointFeaturePoint[kNumJoints] = {"7.1", "10.8", "3.5", "3.6"};
constexpr const char* kJointPivotNote[kNumJoints] = {
    "head pivot at FP 7.1 (top of the spine)",
    "jaw axis through FP 10.8, parallel to X",
    "left eyeball centre, behind FP 3.5 (left pupil)",
    "right eyeball centre, behind FP 3.6 (right pupil)",
};

// Appends binary data to the model's single buffer and describes it; keeps the
// total under a byte budget (once over, nothing more is copied).
class Builder {
 public:
  explicit Builder(std::size_t max_bytes) : max_bytes_(max_bytes) { model.buffers.resize(1); }

  tg::Model model;

  bool over_budget() const { return over_; }
  std::size_t bytes() const { return model.buffers[0].data.size(); }

  // A buffer view over a copy of `size` bytes, 4-byte aligned. target 0 = none.
  int add_view(const void* data, std::size_t size, int target) {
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

  int add_accessor(int view, int component, int type, std::size_t count, std::vector<double> lo = {},
                   std::vector<double> hi = {}) {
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

  // VEC3 float accessor with min/max (required for POSITION and its targets).
  int add_vec3(const std::vector<glm::vec3>& v, int target) {
    std::vector<double> lo(3, 0.0), hi(3, 0.0);
    bounds(v.data(), v.size(), v.empty(), &lo, &hi);
    const int view = add_view(v.data(), v.size() * sizeof(glm::vec3), target);
    return add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, v.size(), lo, hi);
  }

  // A morph-target POSITION accessor of `n` vertices: `deltas[i]` at vertex
  // `index[i]` (ascending, unique), 0 elsewhere. Sparse when that is smaller
  // (and always when nothing moves: a sparse accessor needs >= 1 entry).
  int add_target(std::size_t n, const std::uint32_t* index, const glm::vec3* deltas, std::size_t count) {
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
      a.sparse.indices.componentType =
          wide ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      a.sparse.values.bufferView = value_view;
      a.sparse.values.byteOffset = 0;
      return acc;
    }
    scratch3_.assign(n, glm::vec3(0.0f));
    for (std::size_t i = 0; i < count; ++i) scratch3_[index[i]] = deltas[i];
    return add_vec3(scratch3_, TINYGLTF_TARGET_ARRAY_BUFFER);
  }

  // Float SCALAR / VECn accessor without a target (animation data, matrices).
  int add_floats(const std::vector<float>& v, int type, std::size_t count, bool with_bounds) {
    const int view = add_view(v.data(), v.size() * sizeof(float), 0);
    std::vector<double> lo, hi;
    if (with_bounds) {
      const std::size_t comps = count ? v.size() / count : 1;
      lo.assign(comps, 0.0);
      hi.assign(comps, 0.0);
      for (std::size_t c = 0; c < comps; ++c) {
        lo[c] = std::numeric_limits<double>::infinity();
        hi[c] = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < count; ++i) {
          lo[c] = std::min(lo[c], double(v[i * comps + c]));
          hi[c] = std::max(hi[c], double(v[i * comps + c]));
        }
      }
    }
    return add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, type, count, lo, hi);
  }

 private:
  // Component-wise min/max of v (plus the origin when `with_zero`).
  static void bounds(const glm::vec3* v, std::size_t count, bool with_zero, std::vector<double>* lo,
                     std::vector<double>* hi) {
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

  std::size_t max_bytes_;
  bool over_ = false;
  std::vector<std::uint16_t> scratch16_;
  std::vector<glm::vec3> scratch3_;
};

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Status check_inputs(const Face& face, const Rig& rig, const ExportAnimation* animation, const ExportOptions& options) {
  if (face.meshes.empty()) return Status::error(Errc::kInvalidArgument, "export: the face has no meshes");
  if (rig.neutral.size() != face.meshes.size() || rig.skins.size() != face.meshes.size())
    return Status::error(Errc::kInvalidArgument, "export: the rig was not built from this face (mesh count)");
  for (std::size_t m = 0; m < face.meshes.size(); ++m) {
    const Mesh& mesh = face.meshes[m];
    if (rig.neutral[m].size() != mesh.positions.size())
      return Status::error(Errc::kInvalidArgument,
                           "export: the rig was not built from this face (mesh '" + mesh.name + "' vertex count)");
    if (mesh.positions.empty())
      return Status::error(Errc::kInvalidMesh, "export: mesh '" + mesh.name + "' has no vertices");
    for (const glm::vec3& p : mesh.positions)
      if (!finite(p)) return Status::error(Errc::kInvalidMesh, "export: mesh '" + mesh.name + "': non-finite position");
    for (const glm::uvec3& t : mesh.triangles)
      if (t.x >= mesh.positions.size() || t.y >= mesh.positions.size() || t.z >= mesh.positions.size())
        return Status::error(Errc::kInvalidMesh, "export: mesh '" + mesh.name + "': triangle index past its " +
                                                     std::to_string(mesh.positions.size()) + " vertices");
    const MeshSkin& skin = rig.skins[m];
    if (skin.single_joint >= kNumJoints ||
        (skin.single_joint < 0 && skin.influences.size() != mesh.positions.size()))
      return Status::error(Errc::kInvalidArgument, "export: mesh '" + mesh.name + "': bad skin in the rig");
    if (skin.single_joint < 0)
      for (const SkinInfluence& in : skin.influences)
        for (int s = 0; s < 4; ++s)
          if (in.joint[static_cast<std::size_t>(s)] >= kNumJoints || !(in.weight[s] >= 0.0f))
            return Status::error(Errc::kInvalidArgument, "export: mesh '" + mesh.name + "': bad skin weight");
  }
  for (const DisplacementField& f : rig.fields)
    for (const FieldPart& part : f.parts) {
      if (part.mesh < 0 || part.mesh >= static_cast<int>(face.meshes.size()) ||
          part.vertices.size() != part.deltas.size())
        return Status::error(Errc::kInvalidArgument, "export: field '" + f.name + "': bad part");
      const std::size_t n = face.meshes[static_cast<std::size_t>(part.mesh)].positions.size();
      for (std::size_t i = 0; i < part.vertices.size(); ++i)
        if (part.vertices[i] >= n || (i > 0 && part.vertices[i] <= part.vertices[i - 1]) || !finite(part.deltas[i]))
          return Status::error(Errc::kInvalidArgument, "export: field '" + f.name + "': bad vertex list");
    }
  if (options.baked && animation == nullptr)
    return Status::error(Errc::kInvalidArgument, "export: --baked needs the animation (drop --no-animation)");
  if (animation != nullptr) {
    if (!(std::isfinite(animation->frame_rate) && animation->frame_rate > 0.0))
      return Status::error(Errc::kInvalidArgument, "export: frame rate must be > 0");
    if (animation->poses.empty()) return Status::error(Errc::kInvalidArgument, "export: the animation has no frames");
    for (const Pose& p : animation->poses)
      if (p.weights.size() != rig.fields.size())
        return Status::error(Errc::kInvalidArgument, "export: a pose does not match the rig (weight count)");
    if (options.baked) {
      std::size_t vertices = 0;
      for (const Mesh& m : face.meshes) vertices += m.positions.size();
      const double estimate = double(animation->poses.size()) * double(vertices) * 12.0;
      if (estimate > double(options.max_bytes))
        return Status::error(Errc::kInvalidArgument,
                             "export: a baked export of " + std::to_string(animation->poses.size()) + " frames needs about " +
                                 std::to_string(static_cast<long long>(estimate / (1 << 20))) + " MiB (limit " +
                                 std::to_string(options.max_bytes >> 20) + " MiB): use --frames or drop --baked");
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

// JOINTS_0 / WEIGHTS_0 of one mesh: the rig's influences, weights renormalised
// to sum to 1 in float, unused slots joint 0 weight 0 (spec §3.7.3.1).
void skin_attributes(const MeshSkin& skin, std::size_t n, std::vector<std::uint8_t>* joints,
                     std::vector<float>* weights) {
  joints->assign(n * 4, 0);
  weights->assign(n * 4, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    if (skin.single_joint >= 0) {
      (*joints)[v * 4] = static_cast<std::uint8_t>(skin.single_joint);
      (*weights)[v * 4] = 1.0f;
      continue;
    }
    const SkinInfluence& in = skin.influences[v];
    // Merge duplicate joints, drop zero weights.
    std::array<int, kNumJoints> slot{-1, -1, -1, -1};
    std::array<double, 4> w{};
    std::array<std::uint8_t, 4> j{};
    int used = 0;
    for (int s = 0; s < 4; ++s) {
      const float ws = in.weight[s];
      if (!(ws > 0.0f)) continue;
      const int joint = in.joint[static_cast<std::size_t>(s)];
      if (slot[static_cast<std::size_t>(joint)] < 0) {
        slot[static_cast<std::size_t>(joint)] = used;
        j[static_cast<std::size_t>(used)] = static_cast<std::uint8_t>(joint);
        ++used;
      }
      w[static_cast<std::size_t>(slot[static_cast<std::size_t>(joint)])] += ws;
    }
    if (used == 0) {  // degenerate: follow the head
      (*joints)[v * 4] = kJointHead;
      (*weights)[v * 4] = 1.0f;
      continue;
    }
    double sum = 0.0;
    for (int s = 0; s < used; ++s) sum += w[static_cast<std::size_t>(s)];
    // Largest weight first, and it takes the rounding remainder.
    int big = 0;
    for (int s = 1; s < used; ++s)
      if (w[static_cast<std::size_t>(s)] > w[static_cast<std::size_t>(big)]) big = s;
    float rest = 0.0f;
    for (int s = 0, out = 1; s < used; ++s) {
      if (s == big) continue;
      const float ws = static_cast<float>(w[static_cast<std::size_t>(s)] / sum);
      (*joints)[v * 4 + static_cast<std::size_t>(out)] = j[static_cast<std::size_t>(s)];
      (*weights)[v * 4 + static_cast<std::size_t>(out)] = ws;
      rest += ws;
      ++out;
    }
    (*joints)[v * 4] = j[static_cast<std::size_t>(big)];
    (*weights)[v * 4] = 1.0f - rest;
  }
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

// Local translation of a joint node at rest plus the pose's translation.
glm::vec3 joint_translation(const Rig& rig, int j, const JointPose& pose) {
  const Joint& joint = rig.joints[static_cast<std::size_t>(j)];
  const glm::vec3 parent = joint.parent >= 0 ? rig.joints[static_cast<std::size_t>(joint.parent)].pivot : glm::vec3(0.0f);
  return joint.pivot - parent + pose.translation;
}

glm::quat unit_quat(const glm::quat& q) {
  const float len = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(len > 1e-20f) || !std::isfinite(len)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return glm::quat(q.w / len, q.x / len, q.y / len, q.z / len);
}

struct MeshTargets {
  std::vector<int> fields;  // rig field per morph target (skinned export)
};

}  // namespace

Status export_gltf(const Face& face, const Rig& rig, const ExportAnimation* animation, const ExportOptions& options,
                   std::vector<std::uint8_t>* out) {
  if (Status s = check_inputs(face, rig, animation, options); !s) return s;
  const std::size_t num_meshes = face.meshes.size();
  const bool skinned = !options.baked;
  const std::size_t keys = animation ? animation->poses.size() : 0;

  Builder b(options.max_bytes);
  tg::Model& model = b.model;
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  tg::Scene scene;
  scene.name = face.name.empty() ? "face" : face.name;

  // Textures, as the face writer stores them (PNG in the buffer).
  std::vector<int> gltf_texture(face.textures.size(), -1);
  if (!face.textures.empty()) {
    tg::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    sampler.wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT;
    sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
    model.samplers.push_back(sampler);
  }
  for (std::size_t t = 0; t < face.textures.size(); ++t) {
    const Image& image = face.textures[t];
    if (image.width <= 0 || image.height <= 0) continue;  // nothing to embed
    std::vector<std::uint8_t> png;
    if (Status st = encode_png(image, PngOptions{}, &png); !st)
      return Status::error(st.code, "export: texture " + std::to_string(t) + ": " + st.message);
    tg::Image img;
    img.name = "texture" + std::to_string(t);
    img.mimeType = "image/png";
    img.bufferView = b.add_view(png.data(), png.size(), 0);
    model.images.push_back(img);
    tg::Texture tex;
    tex.source = static_cast<int>(model.images.size() - 1);
    tex.sampler = 0;
    model.textures.push_back(tex);
    gltf_texture[t] = static_cast<int>(model.textures.size() - 1);
  }

  // Feature points: vertex-bound ones in their mesh's extras, others in the scene's.
  std::vector<tg::Value::Object> mesh_fps(num_meshes);
  tg::Value::Object scene_fps;
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = face.fps[static_cast<std::size_t>(d)];
    if (!fp) continue;
    const std::string key = to_string(fp_from_dense_index(d));
    if (fp->mesh >= 0 && fp->mesh < static_cast<int>(num_meshes) && fp->vertex >= 0 &&
        fp->vertex < static_cast<int>(face.meshes[static_cast<std::size_t>(fp->mesh)].positions.size())) {
      mesh_fps[static_cast<std::size_t>(fp->mesh)][key] = tg::Value(fp->vertex);
    } else {
      tg::Value::Object o;
      o["position"] = vec3_value(fp->position);
      scene_fps[key] = tg::Value(o);
    }
  }

  // Morph targets per mesh.
  std::vector<MeshTargets> targets(num_meshes);
  if (skinned)
    for (std::size_t f = 0; f < rig.fields.size(); ++f)
      for (const FieldPart& part : rig.fields[f].parts)
        if (!part.vertices.empty()) {
          std::vector<int>& list = targets[static_cast<std::size_t>(part.mesh)].fields;
          if (list.empty() || list.back() != static_cast<int>(f)) list.push_back(static_cast<int>(f));
        }
  // Baked: positions of every key, evaluated once per key (all meshes).
  std::vector<std::vector<std::vector<glm::vec3>>> baked_delta;  // [key][mesh] -> dense deltas
  std::vector<bool> baked_moves(num_meshes, false);
  if (options.baked) {
    MeshPositions positions = make_positions(rig);
    baked_delta.resize(keys);
    for (std::size_t k = 0; k < keys; ++k) {
      evaluate(rig, animation->poses[k], &positions);
      baked_delta[k].resize(num_meshes);
      for (std::size_t m = 0; m < num_meshes; ++m) {
        std::vector<glm::vec3>& d = baked_delta[k][m];
        d.resize(positions[m].size());
        for (std::size_t v = 0; v < d.size(); ++v) {
          d[v] = positions[m][v] - rig.neutral[m][v];
          if (d[v] != glm::vec3(0.0f)) baked_moves[m] = true;
        }
      }
    }
  }

  std::vector<std::uint32_t> sparse_index;
  std::vector<glm::vec3> sparse_delta;
  std::vector<int> mesh_node(num_meshes, -1);
  std::vector<std::size_t> mesh_target_count(num_meshes, 0);
  for (std::size_t mi = 0; mi < num_meshes; ++mi) {
    const Mesh& m = face.meshes[mi];
    const std::size_t n = m.positions.size();
    tg::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = b.add_vec3(m.positions, TINYGLTF_TARGET_ARRAY_BUFFER);
    {
      const std::vector<glm::vec3> normals = unit_normals(m);
      const int view = b.add_view(normals.data(), normals.size() * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
      prim.attributes["NORMAL"] = b.add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
    }
    const bool has_uv = m.uvs.size() == n;
    if (has_uv) {
      const int view = b.add_view(m.uvs.data(), n * sizeof(glm::vec2), TINYGLTF_TARGET_ARRAY_BUFFER);
      prim.attributes["TEXCOORD_0"] = b.add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n);
    }
    if (skinned) {
      std::vector<std::uint8_t> joints;
      std::vector<float> weights;
      skin_attributes(rig.skins[mi], n, &joints, &weights);
      const int jview = b.add_view(joints.data(), joints.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
      prim.attributes["JOINTS_0"] = b.add_accessor(jview, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, n);
      const int wview = b.add_view(weights.data(), weights.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
      prim.attributes["WEIGHTS_0"] = b.add_accessor(wview, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);
    }
    if (!m.triangles.empty()) {
      int iview;
      int component;
      if (n <= 65535) {
        std::vector<std::uint16_t> idx;
        idx.reserve(m.triangles.size() * 3);
        for (const glm::uvec3& t : m.triangles)
          for (int c = 0; c < 3; ++c) idx.push_back(static_cast<std::uint16_t>(t[c]));
        iview = b.add_view(idx.data(), idx.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        component = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      } else {
        iview = b.add_view(m.triangles.data(), m.triangles.size() * sizeof(glm::uvec3),
                           TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        component = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      }
      prim.indices = b.add_accessor(iview, component, TINYGLTF_TYPE_SCALAR, m.triangles.size() * 3);
    }

    std::vector<std::string> target_names;
    if (skinned) {
      for (int f : targets[mi].fields) {
        const DisplacementField& field = rig.fields[static_cast<std::size_t>(f)];
        for (const FieldPart& part : field.parts)
          if (part.mesh == static_cast<int>(mi)) {
            std::map<std::string, int> t;
            t["POSITION"] = b.add_target(n, part.vertices.data(), part.deltas.data(), part.vertices.size());
            prim.targets.push_back(std::move(t));
            break;
          }
        target_names.push_back(field.name);
      }
    } else if (baked_moves[mi]) {
      for (std::size_t k = 0; k < keys; ++k) {
        const std::vector<glm::vec3>& d = baked_delta[k][mi];
        sparse_index.clear();
        sparse_delta.clear();
        for (std::size_t v = 0; v < n; ++v)
          if (d[v] != glm::vec3(0.0f)) {
            sparse_index.push_back(static_cast<std::uint32_t>(v));
            sparse_delta.push_back(d[v]);
          }
        std::map<std::string, int> t;
        t["POSITION"] = b.add_target(n, sparse_index.data(), sparse_delta.data(), sparse_index.size());
        prim.targets.push_back(std::move(t));
        char name[32];
        std::snprintf(name, sizeof(name), "frame_%05zu", k);
        target_names.emplace_back(name);
        std::vector<glm::vec3>().swap(baked_delta[k][mi]);  // written: free it
      }
    }
    mesh_target_count[mi] = prim.targets.size();
    if (b.over_budget())
      return Status::error(Errc::kInvalidArgument, "export: the file would exceed " +
                                                       std::to_string(options.max_bytes >> 20) + " MiB");

    tg::Material mat;
    mat.name = m.name;
    mat.pbrMetallicRoughness.baseColorFactor = {m.base_color.r, m.base_color.g, m.base_color.b, m.base_color.a};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    if (has_uv && m.texture >= 0 && m.texture < static_cast<int>(gltf_texture.size()) &&
        gltf_texture[static_cast<std::size_t>(m.texture)] >= 0)
      mat.pbrMetallicRoughness.baseColorTexture.index = gltf_texture[static_cast<std::size_t>(m.texture)];
    if (m.base_color.a < 1.0f) mat.alphaMode = "BLEND";
    // Hair and other single-layer meshes show both sides. The skin stays
    // single-sided: its back faces (the mouth's inside) are culled, so the teeth
    // and tongue show through an open mouth as in our renderer.
    mat.doubleSided = m.role == MeshRole::kOther;
    model.materials.push_back(mat);
    prim.material = static_cast<int>(model.materials.size() - 1);

    tg::Mesh gm;
    gm.name = m.name;
    gm.primitives.push_back(std::move(prim));
    if (mesh_target_count[mi] > 0) gm.weights.assign(mesh_target_count[mi], 0.0);
    tg::Value::Object mx;
    mx["role"] = tg::Value(std::string(to_string(m.role)));
    if (m.role == MeshRole::kOther) mx["follows"] = tg::Value(std::string(m.follows == Attachment::kSkin ? "skin" : "head"));
    if (!mesh_fps[mi].empty()) mx["feature_points"] = tg::Value(mesh_fps[mi]);
    tg::Value::Object extras;
    extras["mpeg4"] = tg::Value(mx);
    if (!target_names.empty()) extras["targetNames"] = string_array(target_names);
    gm.extras = tg::Value(extras);
    model.meshes.push_back(std::move(gm));

    tg::Node node;
    node.name = m.name;
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    if (skinned) node.skin = 0;
    model.nodes.push_back(std::move(node));
    mesh_node[mi] = static_cast<int>(model.nodes.size() - 1);
    scene.nodes.push_back(mesh_node[mi]);
  }
  baked_delta.clear();

  // Joints and the skin.
  std::array<int, kNumJoints> joint_node{};
  if (skinned) {
    for (int j = 0; j < kNumJoints; ++j) {
      const Joint& joint = rig.joints[static_cast<std::size_t>(j)];
      tg::Node node;
      node.name = joint.name ? joint.name : "joint";
      const glm::vec3 t = joint_translation(rig, j, JointPose{});
      node.translation = {t.x, t.y, t.z};
      tg::Value::Object jx;
      jx["feature_point"] = tg::Value(std::string(kJointFeaturePoint[j]));
      jx["pivot"] = vec3_value(joint.pivot);
      jx["note"] = tg::Value(std::string(kJointPivotNote[j]));
      tg::Value::Object extras;
      extras["mpeg4"] = tg::Value(jx);
      node.extras = tg::Value(extras);
      model.nodes.push_back(std::move(node));
      joint_node[static_cast<std::size_t>(j)] = static_cast<int>(model.nodes.size() - 1);
    }
    for (int j = 0; j < kNumJoints; ++j) {
      const int parent = rig.joints[static_cast<std::size_t>(j)].parent;
      if (parent >= 0)
        model.nodes[static_cast<std::size_t>(joint_node[static_cast<std::size_t>(parent)])].children.push_back(
            joint_node[static_cast<std::size_t>(j)]);
      else
        scene.nodes.push_back(joint_node[static_cast<std::size_t>(j)]);
    }
    std::vector<float> ibm;
    ibm.reserve(16 * kNumJoints);
    for (int j = 0; j < kNumJoints; ++j) {
      const glm::vec3 p = rig.joints[static_cast<std::size_t>(j)].pivot;
      // Column-major T(-pivot).
      const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p.x, -p.y, -p.z, 1};
      ibm.insert(ibm.end(), m, m + 16);
    }
    tg::Skin skin;
    skin.name = "face_rig";
    skin.inverseBindMatrices = b.add_floats(ibm, TINYGLTF_TYPE_MAT4, kNumJoints, false);
    for (int j = 0; j < kNumJoints; ++j) skin.joints.push_back(joint_node[static_cast<std::size_t>(j)]);
    for (int j = 0; j < kNumJoints; ++j)
      if (rig.joints[static_cast<std::size_t>(j)].parent < 0) skin.skeleton = joint_node[static_cast<std::size_t>(j)];
    model.skins.push_back(std::move(skin));
  }

  // The animation.
  if (animation != nullptr) {
    tg::Animation anim;
    anim.name = animation->name.empty() ? "animation" : animation->name;
    std::vector<float> times(keys);
    for (std::size_t k = 0; k < keys; ++k) times[k] = static_cast<float>(double(k) / animation->frame_rate);
    for (std::size_t k = 1; k < keys; ++k)
      if (!(times[k] > times[k - 1]))
        return Status::error(Errc::kInvalidArgument, "export: key times collapse in float (too many frames for the rate)");
    const int input = b.add_floats(times, TINYGLTF_TYPE_SCALAR, keys, true);
    auto add_channel = [&](const std::vector<float>& values, int type, int node, const char* path) {
      tg::AnimationSampler s;
      s.input = input;
      s.interpolation = "LINEAR";
      const std::size_t count = type == TINYGLTF_TYPE_SCALAR ? values.size() : keys;
      s.output = b.add_floats(values, type, count, false);
      anim.samplers.push_back(s);
      tg::AnimationChannel c;
      c.sampler = static_cast<int>(anim.samplers.size() - 1);
      c.target_node = node;
      c.target_path = path;
      anim.channels.push_back(c);
    };
    std::vector<float> values;
    for (std::size_t mi = 0; mi < num_meshes; ++mi) {
      const std::size_t nt = mesh_target_count[mi];
      if (nt == 0) continue;
      values.assign(keys * nt, 0.0f);
      for (std::size_t k = 0; k < keys; ++k) {
        if (skinned) {
          const std::vector<float>& w = animation->poses[k].weights;
          for (std::size_t t = 0; t < nt; ++t) {
            const float x = w[static_cast<std::size_t>(targets[mi].fields[t])];
            values[k * nt + t] = std::isfinite(x) ? x : 0.0f;
          }
        } else {
          values[k * nt + k] = 1.0f;
        }
      }
      add_channel(values, TINYGLTF_TYPE_SCALAR, mesh_node[mi], "weights");
    }
    if (skinned) {
      for (int j = 0; j < kNumJoints; ++j) {
        std::vector<float> tr(keys * 3), rot(keys * 4);
        bool moves_t = false, moves_r = false;
        glm::quat previous(1.0f, 0.0f, 0.0f, 0.0f);
        const glm::vec3 rest = joint_translation(rig, j, JointPose{});
        for (std::size_t k = 0; k < keys; ++k) {
          const JointPose& jp = animation->poses[k].joints[static_cast<std::size_t>(j)];
          glm::vec3 t = joint_translation(rig, j, jp);
          if (!finite(t)) t = rest;
          glm::quat q = unit_quat(jp.rotation);
          // Same hemisphere as the previous key, so slerp takes the short way.
          if (k > 0 && glm::dot(q, previous) < 0.0f) q = -q;
          previous = q;
          tr[k * 3] = t.x, tr[k * 3 + 1] = t.y, tr[k * 3 + 2] = t.z;
          rot[k * 4] = q.x, rot[k * 4 + 1] = q.y, rot[k * 4 + 2] = q.z, rot[k * 4 + 3] = q.w;
          if (t != rest) moves_t = true;
          if (q.x != 0.0f || q.y != 0.0f || q.z != 0.0f) moves_r = true;
        }
        const int node = joint_node[static_cast<std::size_t>(j)];
        if (moves_t) add_channel(tr, TINYGLTF_TYPE_VEC3, node, "translation");
        if (moves_r || (j == kJointHead && anim.channels.empty())) add_channel(rot, TINYGLTF_TYPE_VEC4, node, "rotation");
      }
    }
    if (anim.channels.empty()) {  // baked face that never moves: an explicit still key
      // A node with no mesh cannot take weights; animate the first mesh node's
      // (absent) rotation instead: identity, the node's rest state.
      std::vector<float> rot(keys * 4, 0.0f);
      for (std::size_t k = 0; k < keys; ++k) rot[k * 4 + 3] = 1.0f;
      add_channel(rot, TINYGLTF_TYPE_VEC4, mesh_node[0], "rotation");
    }
    model.animations.push_back(std::move(anim));
  }
  if (b.over_budget())
    return Status::error(Errc::kInvalidArgument,
                         "export: the file would exceed " + std::to_string(options.max_bytes >> 20) + " MiB");

  tg::Value::Object sx;
  sx["version"] = tg::Value(1);
  if (!scene_fps.empty()) sx["feature_points"] = tg::Value(scene_fps);
  tg::Value::Object sextras;
  sextras["mpeg4"] = tg::Value(sx);
  scene.extras = tg::Value(sextras);
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  std::ostringstream stream;
  tg::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, !options.binary, options.binary))
    return Status::error(Errc::kIoError, "export: tinygltf could not serialise the model");
  const std::string bytes = stream.str();
  out->assign(bytes.begin(), bytes.end());
  return Status::success();
}

Status write_gltf_export(const Face& face, const Rig& rig, const ExportAnimation* animation, ExportOptions options,
                         const std::string& path) {
  std::string ext;
  if (const std::size_t dot = path.rfind('.'); dot != std::string::npos && path.find('/', dot) == std::string::npos)
    ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".glb")
    options.binary = true;
  else if (ext == ".gltf")
    options.binary = false;
  else
    return Status::error(Errc::kInvalidArgument, path + ": the output must end in .glb or .gltf");
  std::vector<std::uint8_t> bytes;
  if (Status s = export_gltf(face, rig, animation, options, &bytes); !s) {
    s.message = path + ": " + s.message;
    return s;
  }
  codec::AtomicFile file;
  if (Status s = file.open(path); !s) return s;
  file.write(bytes.data(), bytes.size());
  return file.commit();
}

// --- Sampling ----------------------------------------------------------------

double key_stream_position(std::int64_t key, double stream_rate, double fps) {
  return double(key) * stream_rate / fps;
}

void lerp_fap_values(const FapValues& a, const FapValues& b, double t, FapValues* out) {
  *out = a;
  for (int i = 2; i < kNumFaps; ++i) {
    const std::size_t n = static_cast<std::size_t>(i);
    out->value[n] = a.value[n] + t * (b.value[n] - a.value[n]);
  }
}

KeySampler::KeySampler(const Rig& rig, double stream_rate, double fps, ExportAnimation* out)
    : rig_(&rig), stream_rate_(stream_rate), fps_(fps), out_(out), frame_(make_frame(rig)) {
  out_->frame_rate = fps;
}

void KeySampler::emit(const FapValues& values) {
  animate(*rig_, values, &frame_);
  out_->poses.push_back(frame_.pose);
  ++next_key_;
}

void KeySampler::push(const FapValues& values) {
  constexpr double kEps = 1e-9;
  const std::int64_t i = frames_++;
  // Keys at stream positions in (i - 1, i]: between the previous frame and this one.
  for (;;) {
    const double s = key_stream_position(next_key_, stream_rate_, fps_);
    if (s > double(i) + kEps) break;
    const double t = s - double(i - 1);
    if (i == 0 || t >= 1.0 - kEps) {
      emit(values);
    } else {
      lerp_fap_values(previous_, values, std::max(0.0, t), &scratch_);
      emit(scratch_);
    }
  }
  previous_ = values;
}

}  // namespace fba::player
