// glTF face reader/writer on tinygltf. Based on: the glTF 2.0 specification
// (accessors, node TRS/matrix world transforms, GLB container, images in
// buffer views); the extras layout is our own (see the header).
#include "player/io/gltf_face.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <tiny_gltf.h>

#include "codec/atomic_file.h"
#include "player/io/gltf_model.h"
#include "player/io/image_file.h"
#include "player/gltf/gltf_writer.h"

namespace fba::player {
namespace {

namespace tg = tinygltf;

bool load_image_cb(tg::Image* image, const int index, std::string* err, std::string* /*warn*/, int /*req_w*/,
                   int /*req_h*/, const unsigned char* bytes, int size, void* /*user*/) {
  Image decoded;
  const Status st = decode_image(bytes, static_cast<size_t>(size), "image " + std::to_string(index), &decoded);
  if (!st) {
    if (err) *err += st.message + "\n";
    return false;
  }
  image->width = decoded.width;
  image->height = decoded.height;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image = std::move(decoded.rgba);
  return true;
}

struct AccessorView {
  const std::uint8_t* base = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int component_type = 0;
  int components = 0;
  bool normalized = false;
};

int component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

Status view_accessor(const tg::Model& model, int index, const std::string& ctx, AccessorView* out) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    return Status::error(Errc::kSyntax, ctx + ": accessor " + std::to_string(index) + " does not exist");
  const tg::Accessor& acc = model.accessors[static_cast<size_t>(index)];
  if (acc.sparse.isSparse) return Status::error(Errc::kUnsupported, ctx + ": sparse accessors are not supported");
  if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model.bufferViews.size()))
    return Status::error(Errc::kSyntax, ctx + ": accessor " + std::to_string(index) + " has no buffer view");
  const tg::BufferView& bv = model.bufferViews[static_cast<size_t>(acc.bufferView)];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model.buffers.size()))
    return Status::error(Errc::kSyntax, ctx + ": buffer view " + std::to_string(acc.bufferView) + " has no buffer");
  const tg::Buffer& buf = model.buffers[static_cast<size_t>(bv.buffer)];
  const int csize = component_size(acc.componentType);
  const int ncomp = tg::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type));
  if (csize == 0 || ncomp <= 0) return Status::error(Errc::kSyntax, ctx + ": bad accessor component type");
  const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(ncomp);
  const size_t stride = bv.byteStride ? bv.byteStride : elem;
  if (stride < elem) return Status::error(Errc::kSyntax, ctx + ": byteStride smaller than the element");
  if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
    return Status::error(Errc::kSyntax, ctx + ": buffer view " + std::to_string(acc.bufferView) + " exceeds its buffer");
  if (acc.count > 0) {
    const size_t need_end = acc.byteOffset + (acc.count - 1) * stride + elem;
    if (acc.byteOffset > bv.byteLength || (acc.count - 1) > (bv.byteLength / stride + 1) || need_end > bv.byteLength)
      return Status::error(Errc::kSyntax, ctx + ": accessor " + std::to_string(index) + " exceeds its buffer view");
  }
  out->base = buf.data.data() + bv.byteOffset + acc.byteOffset;
  out->stride = stride;
  out->count = acc.count;
  out->component_type = acc.componentType;
  out->components = ncomp;
  out->normalized = acc.normalized;
  return Status::success();
}

double read_component(const std::uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    default: return 0;
  }
}

glm::dmat4 local_matrix(const tg::Node& node) {
  if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());
  glm::dmat4 m(1.0);
  if (node.translation.size() == 3)
    m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) {
    const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // w, x, y, z
    m = m * glm::mat4_cast(glm::normalize(q));
  }
  if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

const tg::Value* mpeg4_extras(const tg::Value& extras) {
  if (!extras.IsObject() || !extras.Has("mpeg4")) return nullptr;
  const tg::Value& v = extras.Get("mpeg4");
  return v.IsObject() ? &v : nullptr;
}

struct PendingFp {
  FpId id;
  int gltf_mesh;
  int primitive;
  long long vertex;
};

}  // namespace

double gltf_component(const std::uint8_t* p, int component_type, bool normalized) {
  return read_component(p, component_type, normalized);
}

Status read_gltf_face(const std::string& path, Face* face, std::vector<std::string>* warnings) {
  tg::TinyGLTF loader;
  loader.SetImageLoader(load_image_cb, nullptr);
  tg::Model model;
  if (Status st = load_gltf_model(&loader, path, lower_extension(path) == ".glb", &model, warnings); !st) return st;

  Face result;
  result.name = std::filesystem::path(path).stem().string();
  // Textures: glTF texture index -> Face texture index (decoded once per image).
  std::vector<int> face_texture_of_image(model.images.size(), -1);
  auto texture_for = [&](int gltf_texture) -> int {
    if (gltf_texture < 0 || gltf_texture >= static_cast<int>(model.textures.size())) return -1;
    const int src = model.textures[static_cast<size_t>(gltf_texture)].source;
    if (src < 0 || src >= static_cast<int>(model.images.size())) return -1;
    int& slot = face_texture_of_image[static_cast<size_t>(src)];
    if (slot >= 0) return slot;
    const tg::Image& im = model.images[static_cast<size_t>(src)];
    if (im.width <= 0 || im.height <= 0 || im.component != 4 || im.bits != 8 ||
        im.image.size() != static_cast<size_t>(im.width) * static_cast<size_t>(im.height) * 4)
      return -1;
    Image img;
    img.width = im.width;
    img.height = im.height;
    img.rgba = im.image;
    slot = static_cast<int>(result.textures.size());
    result.textures.push_back(std::move(img));
    return slot;
  };

  std::vector<int> roots;
  int scene_index = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
  if (scene_index >= static_cast<int>(model.scenes.size())) scene_index = -1;
  if (scene_index >= 0) {
    roots = model.scenes[static_cast<size_t>(scene_index)].nodes;
  } else {
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const tg::Node& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && c < static_cast<int>(model.nodes.size())) is_child[static_cast<size_t>(c)] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
  }

  // (gltf mesh, primitive) -> Face mesh of its first instance.
  std::vector<std::vector<int>> face_mesh_of(model.meshes.size());
  for (size_t m = 0; m < model.meshes.size(); ++m) face_mesh_of[m].assign(model.meshes[m].primitives.size(), -1);

  struct Item {
    int node;
    glm::dmat4 parent;
    int depth;
  };
  std::vector<Item> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::dmat4(1.0), 0});
  size_t visited = 0;
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (item.node < 0 || item.node >= static_cast<int>(model.nodes.size()))
      return Status::error(Errc::kSyntax, path + ": node " + std::to_string(item.node) + " does not exist");
    if (item.depth > 64 || ++visited > 100000)
      return Status::error(Errc::kSyntax, path + ": node hierarchy too deep or cyclic");
    const tg::Node& node = model.nodes[static_cast<size_t>(item.node)];
    const glm::dmat4 world = item.parent * local_matrix(node);
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.push_back({*c, world, item.depth + 1});
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(model.meshes.size()))
      return Status::error(Errc::kSyntax, path + ": node '" + node.name + "' uses mesh " + std::to_string(node.mesh) + " that does not exist");
    const tg::Mesh& gm = model.meshes[static_cast<size_t>(node.mesh)];
    const glm::dmat3 normal_matrix = glm::inverseTranspose(glm::dmat3(world));
    const bool mirrored = glm::determinant(glm::dmat3(world)) < 0;
    const tg::Value* mx = mpeg4_extras(gm.extras);
    if (!mx) mx = mpeg4_extras(node.extras);
    for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const tg::Primitive& prim = gm.primitives[pi];
      const std::string ctx = path + ": mesh " + std::to_string(node.mesh) + " ('" + gm.name + "') primitive " + std::to_string(pi);
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        if (warnings) warnings->push_back(ctx + ": not triangles (mode " + std::to_string(mode) + "), skipped");
        continue;
      }
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) return Status::error(Errc::kSyntax, ctx + ": no POSITION");
      AccessorView pv;
      if (Status st = view_accessor(model, pos_it->second, ctx + ": POSITION", &pv); !st) return st;
      if (pv.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT || pv.components != 3)
        return Status::error(Errc::kSyntax, ctx + ": POSITION must be float VEC3");
      Mesh mesh;
      mesh.name = !gm.name.empty() ? gm.name : (!node.name.empty() ? node.name : "mesh" + std::to_string(node.mesh));
      if (gm.primitives.size() > 1) mesh.name += "_" + std::to_string(pi);
      mesh.positions.resize(pv.count);
      for (size_t v = 0; v < pv.count; ++v) {
        const std::uint8_t* p = pv.base + v * pv.stride;
        glm::dvec4 q(read_component(p, pv.component_type, false), read_component(p + 4, pv.component_type, false),
                     read_component(p + 8, pv.component_type, false), 1.0);
        mesh.positions[v] = glm::vec3(world * q);
      }
      if (auto n_it = prim.attributes.find("NORMAL"); n_it != prim.attributes.end()) {
        AccessorView nv;
        if (Status st = view_accessor(model, n_it->second, ctx + ": NORMAL", &nv); !st) return st;
        if (nv.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT && nv.components == 3 && nv.count == pv.count) {
          mesh.normals.resize(nv.count);
          for (size_t v = 0; v < nv.count; ++v) {
            const std::uint8_t* p = nv.base + v * nv.stride;
            glm::dvec3 n(read_component(p, nv.component_type, false), read_component(p + 4, nv.component_type, false),
                         read_component(p + 8, nv.component_type, false));
            n = normal_matrix * n;
            const double len = glm::length(n);
            mesh.normals[v] = len > 0 && std::isfinite(len) ? glm::vec3(n / len) : glm::vec3(0, 0, 1);
          }
        } else if (warnings) {
          warnings->push_back(ctx + ": NORMAL ignored (not float VEC3 per vertex)");
        }
      }
      if (auto t_it = prim.attributes.find("TEXCOORD_0"); t_it != prim.attributes.end()) {
        AccessorView tv;
        if (Status st = view_accessor(model, t_it->second, ctx + ": TEXCOORD_0", &tv); !st) return st;
        const int ct = tv.component_type;
        const bool ok_type = ct == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                             ((ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) && tv.normalized);
        if (ok_type && tv.components == 2 && tv.count == pv.count) {
          const int cs = component_size(ct);
          mesh.uvs.resize(tv.count);
          for (size_t v = 0; v < tv.count; ++v) {
            const std::uint8_t* p = tv.base + v * tv.stride;
            mesh.uvs[v] = glm::vec2(read_component(p, ct, true), read_component(p + cs, ct, true));
          }
        } else if (warnings) {
          warnings->push_back(ctx + ": TEXCOORD_0 ignored (unsupported type or count)");
        }
      }
      std::vector<std::uint32_t> idx;
      if (prim.indices >= 0) {
        AccessorView iv;
        if (Status st = view_accessor(model, prim.indices, ctx + ": indices", &iv); !st) return st;
        if (iv.components != 1 || (iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                   iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                   iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
          return Status::error(Errc::kSyntax, ctx + ": indices must be unsigned byte/short/int scalars");
        idx.resize(iv.count);
        for (size_t i = 0; i < iv.count; ++i) {
          const double d = read_component(iv.base + i * iv.stride, iv.component_type, false);
          if (d >= static_cast<double>(pv.count))
            return Status::error(Errc::kSyntax, ctx + ": index " + std::to_string(static_cast<long long>(d)) +
                                                    " out of range (" + std::to_string(pv.count) + " vertices)");
          idx[i] = static_cast<std::uint32_t>(d);
        }
      } else {
        idx.resize(pv.count);
        for (size_t i = 0; i < pv.count; ++i) idx[i] = static_cast<std::uint32_t>(i);
      }
      auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        if (mirrored) std::swap(b, c);
        mesh.triangles.emplace_back(a, b, c);
      };
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (size_t i = 0; i + 2 < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < idx.size(); ++i)
          (i % 2 == 0) ? add(idx[i], idx[i + 1], idx[i + 2]) : add(idx[i + 1], idx[i], idx[i + 2]);
      } else {
        for (size_t i = 1; i + 1 < idx.size(); ++i) add(idx[0], idx[i], idx[i + 1]);
      }
      // Material.
      if (prim.material >= 0 && prim.material < static_cast<int>(model.materials.size())) {
        const tg::Material& mat = model.materials[static_cast<size_t>(prim.material)];
        const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
        if (f.size() == 4) mesh.base_color = glm::vec4(f[0], f[1], f[2], f[3]);
        mesh.texture = texture_for(mat.pbrMetallicRoughness.baseColorTexture.index);
      }
      // Role.
      if (mx && mx->Has("role")) {
        const tg::Value& r = mx->Get("role");
        const auto role = r.IsString() ? parse_mesh_role(r.Get<std::string>()) : std::nullopt;
        if (!role) return Status::error(Errc::kSyntax, ctx + ": extras.mpeg4.role is not a known role");
        mesh.role = *role;
      } else {
        mesh.role = MeshRole::kOther;  // guessed from the name by load_face() when no mesh has a role
      }
      if (mx && mx->Has("follows")) {
        const tg::Value& fw = mx->Get("follows");
        if (fw.IsString() && fw.Get<std::string>() == "skin") mesh.follows = Attachment::kSkin;
        else if (fw.IsString() && fw.Get<std::string>() == "head") mesh.follows = Attachment::kHead;
        else return Status::error(Errc::kSyntax, ctx + ": extras.mpeg4.follows must be \"head\" or \"skin\"");
      }
      if (face_mesh_of[static_cast<size_t>(node.mesh)][pi] < 0)
        face_mesh_of[static_cast<size_t>(node.mesh)][pi] = static_cast<int>(result.meshes.size());
      result.meshes.push_back(std::move(mesh));
    }
  }
  if (result.meshes.empty()) return Status::error(Errc::kInvalidMesh, path + ": no triangle meshes in the scene");

  // Feature points bound to vertices (mesh extras).
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    const tg::Value* mx = mpeg4_extras(model.meshes[m].extras);
    if (!mx || !mx->Has("feature_points")) continue;
    const tg::Value& fps = mx->Get("feature_points");
    const std::string ctx = path + ": mesh '" + model.meshes[m].name + "'";
    if (!fps.IsObject()) return Status::error(Errc::kSyntax, ctx + ": extras.mpeg4.feature_points must be an object");
    for (const std::string& key : fps.Keys()) {
      const auto id = parse_fp_id(key);
      if (!id) return Status::error(Errc::kOutOfRange, ctx + ": '" + key + "' is not a feature point");
      const tg::Value& v = fps.Get(key);
      long long prim = 0, vertex = -1;
      if (v.IsInt() || v.IsNumber()) {
        vertex = static_cast<long long>(v.GetNumberAsDouble());
      } else if (v.IsObject() && v.Has("vertex")) {
        vertex = static_cast<long long>(v.Get("vertex").GetNumberAsDouble());
        if (v.Has("primitive")) prim = static_cast<long long>(v.Get("primitive").GetNumberAsDouble());
      } else {
        return Status::error(Errc::kSyntax, ctx + ": feature point " + key + ": expected a vertex index");
      }
      if (prim < 0 || prim >= static_cast<long long>(face_mesh_of[m].size()) || face_mesh_of[m][static_cast<size_t>(prim)] < 0)
        return Status::error(Errc::kOutOfRange, ctx + ": feature point " + key + ": primitive " + std::to_string(prim) +
                                                    " is not in the scene");
      const int fm = face_mesh_of[m][static_cast<size_t>(prim)];
      const Mesh& mesh = result.meshes[static_cast<size_t>(fm)];
      if (vertex < 0 || vertex >= static_cast<long long>(mesh.positions.size()))
        return Status::error(Errc::kOutOfRange, ctx + ": feature point " + key + ": vertex " + std::to_string(vertex) +
                                                    " of " + std::to_string(mesh.positions.size()));
      FeaturePoint fp;
      fp.mesh = fm;
      fp.vertex = static_cast<int>(vertex);
      fp.position = mesh.positions[static_cast<size_t>(vertex)];
      result.set_fp(*id, fp);
    }
  }
  // Explicit positions (scene extras), world frame.
  if (scene_index >= 0) {
    const tg::Value* sx = mpeg4_extras(model.scenes[static_cast<size_t>(scene_index)].extras);
    if (sx && sx->Has("feature_points")) {
      const tg::Value& fps = sx->Get("feature_points");
      const std::string ctx = path + ": scene extras";
      if (!fps.IsObject()) return Status::error(Errc::kSyntax, ctx + ": feature_points must be an object");
      for (const std::string& key : fps.Keys()) {
        const auto id = parse_fp_id(key);
        if (!id) return Status::error(Errc::kOutOfRange, ctx + ": '" + key + "' is not a feature point");
        const tg::Value& v = fps.Get(key);
        const tg::Value* p = v.IsObject() && v.Has("position") ? &v.Get("position") : nullptr;
        if (!p || !p->IsArray() || p->ArrayLen() != 3 || !p->Get(0).IsNumber() || !p->Get(1).IsNumber() || !p->Get(2).IsNumber())
          return Status::error(Errc::kSyntax, ctx + ": feature point " + key + ": expected {\"position\": [x, y, z]}");
        FeaturePoint fp;
        fp.position = glm::vec3(p->Get(0).GetNumberAsDouble(), p->Get(1).GetNumberAsDouble(), p->Get(2).GetNumberAsDouble());
        if (!std::isfinite(fp.position.x) || !std::isfinite(fp.position.y) || !std::isfinite(fp.position.z))
          return Status::error(Errc::kOutOfRange, ctx + ": feature point " + key + ": position is not finite");
        if (!result.has_fp(*id)) result.set_fp(*id, fp);
      }
    }
  }
  *face = std::move(result);
  return Status::success();
}

Status write_gltf_face(const Face& face, const std::string& path, const GltfWriteOptions& options) {
  // The shared writer core (player/gltf/gltf_writer.h) writes what the exporter writes.
  auto fail = [&](Status s) {
    s.message = path + ": " + s.message;
    return s;
  };
  if (Status s = check_face_meshes(face); !s) return fail(Status::error(Errc::kInvalidArgument, s.message));
  FeaturePointExtras fps;
  if (Status s = feature_point_extras(face, &fps); !s) return fail(s);
  GltfBuilder b(options.generator);
  std::vector<int> texture_of;
  if (Status s = add_face_textures(face, &b, &texture_of); !s) return fail(s);
  std::vector<int> nodes;
  for (std::size_t mi = 0; mi < face.meshes.size(); ++mi)
    nodes.push_back(add_face_mesh_node(face.meshes[mi], face_primitive(face, mi, texture_of, &b), fps.mesh[mi], {}, {},
                                       &b));
  add_face_scene(face, std::move(nodes), fps.scene, &b);
  if (b.over_budget()) return fail(Status::error(Errc::kInvalidArgument, "the file would exceed 2 GiB"));
  std::vector<std::uint8_t> bytes;
  if (Status s = serialise_gltf(b, options.binary, &bytes); !s) return fail(s);
  codec::AtomicFile file;
  if (Status st = file.open(path); !st) return st;
  file.write(bytes.data(), bytes.size());
  return file.commit();
}

}  // namespace fba::player
