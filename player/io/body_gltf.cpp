// Based on: the glTF 2.0 specification (skins, accessors, GLB container).
#include "player/io/body_gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <tiny_gltf.h>

#include "codec/atomic_file.h"
#include "fba/standard/fap_frame.h"
#include "player/gltf/gltf_writer.h"
#include "player/io/gltf_model.h"

namespace fba::player {
namespace {

namespace tg = tinygltf;

// Reads accessor `index` as floats, `comps` per element (float or normalised/plain integers).
Status read_accessor(const tg::Model& model, int index, int comps, std::vector<float>* out, const std::string& ctx) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) return Status::error(Errc::kSyntax, ctx + ": bad accessor");
  const tg::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  if (tg::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)) != comps || a.bufferView < 0)
    return Status::error(Errc::kSyntax, ctx + ": unexpected accessor type");
  const tg::BufferView& v = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const tg::Buffer& b = model.buffers[static_cast<std::size_t>(v.buffer)];
  const int csize = tg::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  if (csize <= 0) return Status::error(Errc::kSyntax, ctx + ": bad component type");
  const std::size_t stride = v.byteStride ? v.byteStride : static_cast<std::size_t>(csize * comps);
  const std::size_t start = v.byteOffset + a.byteOffset;
  if (a.count > 0 && start + stride * (a.count - 1) + static_cast<std::size_t>(csize * comps) > b.data.size())
    return Status::error(Errc::kSyntax, ctx + ": accessor runs past its buffer");
  out->resize(a.count * static_cast<std::size_t>(comps));
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < comps; ++c) {
      const unsigned char* p = b.data.data() + start + i * stride + static_cast<std::size_t>(c * csize);
      float value = 0.0f;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&value, p, 4); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: value = a.normalized ? *p / 255.0f : *p; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t s;
          std::memcpy(&s, p, 2);
          value = a.normalized ? s / 65535.0f : s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          std::uint32_t s;
          std::memcpy(&s, p, 4);
          value = static_cast<float>(s);
          break;
        }
        default: return Status::error(Errc::kSyntax, ctx + ": unsupported component type");
      }
      (*out)[i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] = value;
    }
  return Status::success();
}

// scenes[0].extras.mpeg4.body.extension_baps: [{"bap": N, "joint": NAME, "axis": [x, y, z]}, ...].
Status read_extension_baps(const tg::Value& list, const std::string& path, Body* out) {
  const std::string where = path + ": extras.mpeg4.body.extension_baps";
  if (!list.IsArray()) return Status::error(Errc::kSyntax, where + " is not an array");
  for (std::size_t i = 0; i < list.ArrayLen(); ++i) {
    const tg::Value& e = list.Get(static_cast<int>(i));
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!e.IsObject() || !e.Has("bap") || !e.Get("bap").IsNumber() || !e.Has("joint") || !e.Get("joint").IsString() ||
        !e.Has("axis") || !e.Get("axis").IsArray() || e.Get("axis").ArrayLen() != 3)
      return Status::error(Errc::kSyntax, at + ": needs {\"bap\": 187..296, \"joint\": H-Anim joint name, \"axis\": [x, y, z]}");
    BodyExtensionBap b;
    const double n = e.Get("bap").GetNumberAsDouble();
    b.bap = static_cast<int>(n);
    if (n != b.bap || b.bap <= kNumBapsV31 || b.bap > kNumBaps)
      return Status::error(Errc::kSyntax, at + ": bap " + std::to_string(n) + " is not an extension BAP (187..296)");
    const std::string joint = e.Get("joint").Get<std::string>();
    b.joint = out->find_joint(joint);
    if (b.joint < 0) return Status::error(Errc::kSyntax, at + ": joint '" + joint + "' is not a joint of the body");
    for (int k = 0; k < 3; ++k) {
      const tg::Value& c = e.Get("axis").Get(k);
      if (!c.IsNumber()) return Status::error(Errc::kSyntax, at + ": axis must be 3 numbers");
      b.axis[k] = static_cast<float>(c.GetNumberAsDouble());
    }
    const float len = glm::length(b.axis);
    if (!(len > 1e-6f) || !std::isfinite(len)) return Status::error(Errc::kSyntax, at + ": axis is zero or not finite");
    b.axis /= len;
    out->extension_baps.push_back(b);
  }
  return Status::success();
}

}  // namespace

Status write_gltf_body(const Body& body_in, const std::string& path, const BodyAnimation* anim, const BodyFaceGltf* face) {
  Body body = body_in;
  if (Status s = check_body(&body); !s.ok()) return Status::error(Errc::kInvalidArgument, s.message);
  const std::size_t nj = body.joints.size();
  const std::size_t nf_joints = face ? face->joints.size() : 0;
  if (face) {
    if (face->skin.size() != body.meshes.meshes.size() || face->targets.size() != body.meshes.meshes.size())
      return Status::error(Errc::kInvalidArgument, "body glTF: the face part needs skin weights and targets per mesh");
    for (const auto& j : face->joints)
      if (j.parent < 0 || j.parent >= static_cast<int>(nj)) return Status::error(Errc::kInvalidArgument, "body glTF: face joint '" + j.name + "' has no body parent");
    for (std::size_t m = 0; m < face->skin.size(); ++m)
      if (face->skin[m].joints.size() != body.meshes.meshes[m].positions.size())
        return Status::error(Errc::kInvalidArgument, "body glTF: face skin weights: one entry per vertex needed");
  }
  GltfBuilder w("fba");
  tg::Scene scene;
  // Joint nodes: the body's, then the face's (children of body joints, extras.mpeg4.face_joint).
  for (std::size_t j = 0; j < nj; ++j) {
    tg::Node n;
    n.name = body.joints[j].name;
    glm::vec3 t = body.joints[j].centre;
    if (body.joints[j].parent >= 0) t -= body.joints[static_cast<std::size_t>(body.joints[j].parent)].centre;
    n.translation = {t.x, t.y, t.z};
    w.model.nodes.push_back(n);
  }
  int root = 0;
  for (std::size_t j = 0; j < nj; ++j) {
    if (body.joints[j].parent >= 0) w.model.nodes[static_cast<std::size_t>(body.joints[j].parent)].children.push_back(static_cast<int>(j));
    else root = static_cast<int>(j);
  }
  for (std::size_t k = 0; k < nf_joints; ++k) {
    const BodyFaceGltf::Joint& fj = face->joints[k];
    tg::Node n;
    n.name = fj.name;
    const glm::vec3 t = fj.pivot - body.joints[static_cast<std::size_t>(fj.parent)].centre;
    n.translation = {t.x, t.y, t.z};
    tg::Value::Object jx;
    jx["face_joint"] = tg::Value(true);
    jx["pivot"] = vec3_value(fj.pivot);
    tg::Value::Object ex;
    ex["mpeg4"] = tg::Value(jx);
    n.extras = tg::Value(ex);
    w.model.nodes.push_back(n);
    w.model.nodes[static_cast<std::size_t>(fj.parent)].children.push_back(static_cast<int>(nj + k));
  }
  scene.nodes.push_back(root);
  // Skin.
  const std::size_t nskin = nj + nf_joints;
  std::vector<float> ibm(nskin * 16, 0.0f);
  for (std::size_t j = 0; j < nskin; ++j) {
    const glm::vec3 c = j < nj ? body.joints[j].centre : face->joints[j - nj].pivot;
    float* m = &ibm[j * 16];
    m[0] = m[5] = m[10] = m[15] = 1.0f;
    m[12] = -c.x, m[13] = -c.y, m[14] = -c.z;
  }
  tg::Skin skin;
  skin.name = "hanim";
  skin.skeleton = root;
  for (std::size_t j = 0; j < nskin; ++j) skin.joints.push_back(static_cast<int>(j));
  skin.inverseBindMatrices = w.add_floats(ibm, TINYGLTF_TYPE_MAT4, nskin, false);
  w.model.skins.push_back(skin);
  FeaturePointExtras fpx;  // the head's feature points, stored as a face .glb stores them
  if (Status s = feature_point_extras(body.meshes, &fpx); !s.ok()) return s;
  // Meshes.
  std::vector<int> mesh_node(body.meshes.meshes.size(), -1);
  for (std::size_t m = 0; m < body.meshes.meshes.size(); ++m) {
    Mesh mesh = body.meshes.meshes[m];
    if (mesh.normals.size() != mesh.positions.size()) compute_normals(mesh);
    const SkinWeights& sw = face ? face->skin[m] : body.skin[m];
    const std::size_t n = mesh.positions.size();
    tg::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = w.add_vec3(mesh.positions, TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["NORMAL"] = w.add_accessor(w.add_view(mesh.normals.data(), n * 12, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
    prim.attributes["JOINTS_0"] = w.add_accessor(w.add_view(sw.joints.data(), n * 8, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n);
    prim.attributes["WEIGHTS_0"] = w.add_accessor(w.add_view(sw.weights.data(), n * 16, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);
    prim.indices = w.add_accessor(w.add_view(mesh.triangles.data(), mesh.triangles.size() * 12, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, mesh.triangles.size() * 3);
    std::vector<std::string> names;
    tg::Value::Array meaning;
    if (face)
      for (const BodyFaceGltf::Target& t : face->targets[m]) {
        std::map<std::string, int> attr;
        attr["POSITION"] = w.add_target(n, t.vertices.data(), t.deltas.data(), t.vertices.size());
        prim.targets.push_back(std::move(attr));
        names.push_back(t.name);
        tg::Value::Object o;
        o["field"] = tg::Value(t.field);
        o["scale"] = tg::Value(t.scale);
        meaning.emplace_back(o);
      }
    tg::Material mat;
    mat.name = mesh.name;
    const glm::vec4 c = mesh.role == MeshRole::kSkin ? glm::vec4(0.80f, 0.55f, 0.45f, 1.0f)
                        : (mesh.role == MeshRole::kEyeLeft || mesh.role == MeshRole::kEyeRight) ? glm::vec4(0.9f, 0.9f, 0.9f, 1.0f)
                        : mesh.role == MeshRole::kTongue ? glm::vec4(0.7f, 0.3f, 0.3f, 1.0f)
                                                         : glm::vec4(0.9f, 0.88f, 0.8f, 1.0f);
    mat.pbrMetallicRoughness.baseColorFactor = {c.r, c.g, c.b, c.a};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    w.model.materials.push_back(mat);
    prim.material = static_cast<int>(w.model.materials.size() - 1);
    tg::Mesh gm;
    gm.name = mesh.name;
    gm.primitives.push_back(prim);
    tg::Value::Object mx;
    mx["role"] = tg::Value(std::string(to_string(mesh.role)));
    if (!fpx.mesh[m].empty()) mx["feature_points"] = tg::Value(fpx.mesh[m]);
    if (!meaning.empty()) mx["targets"] = tg::Value(std::move(meaning));
    tg::Value::Object extras;
    extras["mpeg4"] = tg::Value(mx);
    if (!names.empty()) {
      extras["targetNames"] = string_array(names);
      gm.weights.assign(names.size(), 0.0);
    }
    gm.extras = tg::Value(extras);
    w.model.meshes.push_back(gm);
    tg::Node node;
    node.name = mesh.name;
    node.mesh = static_cast<int>(w.model.meshes.size() - 1);
    node.skin = 0;
    w.model.nodes.push_back(node);
    mesh_node[m] = static_cast<int>(w.model.nodes.size() - 1);
    scene.nodes.push_back(mesh_node[m]);
  }
  if (anim && !anim->local.empty()) {
    const std::size_t nf = anim->local.size();
    if (anim->root.size() != nf || !(anim->frame_rate > 0.0))
      return Status::error(Errc::kInvalidArgument, "body animation: one root position per frame and a positive rate needed");
    if (face && (face->weights.size() != nf || face->rotation.size() != nf || face->translation.size() != nf))
      return Status::error(Errc::kInvalidArgument, "body animation: the face part needs one key per frame");
    std::vector<float> times(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      if (anim->local[f].size() != nj) return Status::error(Errc::kInvalidArgument, "body animation: one rotation per joint needed");
      times[f] = static_cast<float>(static_cast<double>(f) / anim->frame_rate);
    }
    const int ta = w.add_floats(times, TINYGLTF_TYPE_SCALAR, nf, true);
    tg::Animation a;
    a.name = "bap";
    auto add_channel = [&](int node, const char* target, const std::vector<float>& values, int type, std::size_t count) {
      tg::AnimationSampler s;
      s.input = ta;
      s.output = w.add_floats(values, type, count, false);
      s.interpolation = "LINEAR";
      a.samplers.push_back(s);
      tg::AnimationChannel c;
      c.sampler = static_cast<int>(a.samplers.size() - 1);
      c.target_node = node;
      c.target_path = target;
      a.channels.push_back(c);
    };
    // Rotation keys of one node, consecutive keys in one hemisphere (shortest-path interpolation).
    auto rotation_channel = [&](int node, auto&& rotation_at) {
      bool moves = false;
      std::vector<float> q(nf * 4);
      for (std::size_t f = 0; f < nf; ++f) {
        glm::quat r = glm::normalize(rotation_at(f));
        if (f > 0 && glm::dot(r, glm::quat(q[(f - 1) * 4 + 3], q[(f - 1) * 4], q[(f - 1) * 4 + 1], q[(f - 1) * 4 + 2])) < 0.0f) r = -r;
        q[f * 4] = r.x, q[f * 4 + 1] = r.y, q[f * 4 + 2] = r.z, q[f * 4 + 3] = r.w;
        moves |= std::abs(r.w) < 1.0f - 1e-7f;
      }
      if (moves) add_channel(node, "rotation", q, TINYGLTF_TYPE_VEC4, nf);
    };
    for (std::size_t j = 0; j < nj; ++j) rotation_channel(static_cast<int>(j), [&](std::size_t f) { return anim->local[f][j]; });
    std::vector<float> t(nf * 3);
    for (std::size_t f = 0; f < nf; ++f)  // the root has no parent: its translation is its position
      for (int k = 0; k < 3; ++k) t[f * 3 + static_cast<std::size_t>(k)] = anim->root[f][k];
    add_channel(root, "translation", t, TINYGLTF_TYPE_VEC3, nf);
    for (std::size_t k = 0; face && k < nf_joints; ++k) {
      const BodyFaceGltf::Joint& fj = face->joints[k];
      rotation_channel(static_cast<int>(nj + k), [&](std::size_t f) { return face->rotation[f][k]; });
      const glm::vec3 rest = fj.pivot - body.joints[static_cast<std::size_t>(fj.parent)].centre;
      bool moves = false;
      for (std::size_t f = 0; f < nf; ++f) {
        const glm::vec3 v = rest + face->translation[f][k];
        for (int c = 0; c < 3; ++c) t[f * 3 + static_cast<std::size_t>(c)] = v[c];
        moves |= face->translation[f][k] != glm::vec3(0.0f);
      }
      if (moves) add_channel(static_cast<int>(nj + k), "translation", t, TINYGLTF_TYPE_VEC3, nf);
    }
    for (std::size_t m = 0; face && m < body.meshes.meshes.size(); ++m) {
      const std::size_t nt = face->targets[m].size();
      if (nt == 0) continue;
      std::vector<float> wv(nf * nt);
      for (std::size_t f = 0; f < nf; ++f) {
        if (face->weights[f].size() != body.meshes.meshes.size() || face->weights[f][m].size() != nt)
          return Status::error(Errc::kInvalidArgument, "body animation: one weight per morph target and frame needed");
        for (std::size_t i = 0; i < nt; ++i) wv[f * nt + i] = face->weights[f][m][i];
      }
      add_channel(mesh_node[m], "weights", wv, TINYGLTF_TYPE_SCALAR, nf * nt);
    }
    w.model.animations.push_back(a);
  }
  tg::Value::Object map;
  for (const auto& [bone, joint] : body.bone_map) map[bone] = tg::Value(joint);
  tg::Value::Object bx;
  bx["bone_map"] = tg::Value(map);
  if (!body.extension_baps.empty()) {
    tg::Value::Array ext;
    for (const BodyExtensionBap& e : body.extension_baps) {
      tg::Value::Object o;
      o["bap"] = tg::Value(e.bap);
      o["joint"] = tg::Value(body.joints[static_cast<std::size_t>(e.joint)].name);
      o["axis"] = tg::Value(tg::Value::Array{tg::Value(static_cast<double>(e.axis.x)), tg::Value(static_cast<double>(e.axis.y)),
                                             tg::Value(static_cast<double>(e.axis.z))});
      ext.push_back(tg::Value(o));
    }
    bx["extension_baps"] = tg::Value(ext);
  }
  tg::Value::Object sx;
  sx["version"] = tg::Value(1);
  sx["body"] = tg::Value(bx);
  if (!fpx.scene.empty()) sx["feature_points"] = tg::Value(fpx.scene);
  tg::Value::Object sextras;
  sextras["mpeg4"] = tg::Value(sx);
  scene.extras = tg::Value(sextras);
  w.model.scenes.push_back(scene);
  w.model.defaultScene = 0;
  if (w.over_budget()) return Status::error(Errc::kOutOfRange, path + ": the body needs more than 2 GiB of glTF buffer");
  std::vector<std::uint8_t> bytes;
  if (Status s = serialise_gltf(w, std::filesystem::path(path).extension() != ".gltf", &bytes); !s.ok())
    return Status::error(s.code, path + ": " + s.message);
  codec::AtomicFile file;
  if (Status st = file.open(path); !st) return st;
  file.write(bytes.data(), bytes.size());
  return file.commit();
}

Status read_gltf_body(const std::string& path, Body* body, std::vector<std::string>* warnings) {
  tg::TinyGLTF loader;
  tg::Model model;
  if (Status st = load_gltf_model(&loader, path, lower_extension(path) != ".gltf", &model, warnings); !st) return st;
  if (model.skins.empty()) return Status::error(Errc::kUnsupported, path + ": no skin (not a skinned body)");
  const tg::Skin& skin = model.skins[0];
  Body out;
  out.name = std::filesystem::path(path).stem().string();
  out.meshes.name = out.name;
  // Joints: skin order; parents from the node tree.
  std::map<int, int> joint_of_node;
  auto is_face_joint = [&](int node) {
    if (node < 0 || node >= static_cast<int>(model.nodes.size())) return false;
    const tg::Value& ex = model.nodes[static_cast<std::size_t>(node)].extras;
    return ex.IsObject() && ex.Has("mpeg4") && ex.Get("mpeg4").Has("face_joint");
  };
  // Skin joint -> body joint (face joints: -1, their weights go to their parent).
  std::vector<int> body_joint_of_skin(skin.joints.size(), -1);
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    if (!is_face_joint(skin.joints[j])) {
      body_joint_of_skin[j] = static_cast<int>(joint_of_node.size());
      joint_of_node[skin.joints[j]] = body_joint_of_skin[j];
    }
  std::vector<int> node_parent(model.nodes.size(), -1);
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    for (int c : model.nodes[n].children)
      if (c >= 0 && c < static_cast<int>(model.nodes.size())) node_parent[static_cast<std::size_t>(c)] = static_cast<int>(n);
  auto world_t = [&](int node) {
    glm::dvec3 t(0.0);
    for (int n = node; n >= 0; n = node_parent[static_cast<std::size_t>(n)]) {
      const tg::Node& nd = model.nodes[static_cast<std::size_t>(n)];
      if (nd.translation.size() == 3) t += glm::dvec3(nd.translation[0], nd.translation[1], nd.translation[2]);
    }
    return glm::vec3(t);
  };
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    const int node = skin.joints[j];
    if (node < 0 || node >= static_cast<int>(model.nodes.size())) return Status::error(Errc::kSyntax, path + ": skin joint out of range");
    if (body_joint_of_skin[j] < 0) continue;
    const tg::Node& nd = model.nodes[static_cast<std::size_t>(node)];
    for (int n = node; n >= 0; n = node_parent[static_cast<std::size_t>(n)]) {
      const tg::Node& a = model.nodes[static_cast<std::size_t>(n)];
      const bool rot = a.rotation.size() == 4 && (std::abs(a.rotation[3]) < 1.0 - 1e-9);
      const bool scale = a.scale.size() == 3 && (a.scale[0] != 1.0 || a.scale[1] != 1.0 || a.scale[2] != 1.0);
      if (rot || scale || !a.matrix.empty())
        return Status::error(Errc::kUnsupported, path + ": joint '" + nd.name + "': rotated or scaled joint frames are not supported (the bind pose must be the neutral posture)");
    }
    BodyJoint bj;
    bj.name = nd.name;
    bj.centre = world_t(node);
    for (int p = node_parent[static_cast<std::size_t>(node)]; p >= 0; p = node_parent[static_cast<std::size_t>(p)])
      if (joint_of_node.count(p)) {
        bj.parent = joint_of_node[p];
        break;
      }
    out.joints.push_back(bj);
  }
  // Meshes of nodes using skin 0.
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const tg::Node& nd = model.nodes[n];
    if (nd.mesh < 0 || nd.skin != 0) continue;
    const tg::Mesh& gm = model.meshes[static_cast<std::size_t>(nd.mesh)];
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const tg::Primitive& prim = gm.primitives[pi];
      const std::string ctx = path + ": mesh '" + gm.name + "' primitive " + std::to_string(pi);
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) return Status::error(Errc::kUnsupported, ctx + ": only triangles");
      auto attr = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      std::vector<float> pos, nor, jts, wts, idx;
      if (Status s = read_accessor(model, attr("POSITION"), 3, &pos, ctx + " POSITION"); !s.ok()) return s;
      if (Status s = read_accessor(model, attr("JOINTS_0"), 4, &jts, ctx + " JOINTS_0"); !s.ok()) return s;
      if (Status s = read_accessor(model, attr("WEIGHTS_0"), 4, &wts, ctx + " WEIGHTS_0"); !s.ok()) return s;
      if (attr("NORMAL") >= 0)
        if (Status s = read_accessor(model, attr("NORMAL"), 3, &nor, ctx + " NORMAL"); !s.ok()) return s;
      if (prim.indices >= 0)
        if (Status s = read_accessor(model, prim.indices, 1, &idx, ctx + " indices"); !s.ok()) return s;
      Mesh mesh;
      mesh.name = gm.primitives.size() > 1 ? gm.name + "_" + std::to_string(pi) : gm.name;
      const std::size_t nv = pos.size() / 3;
      if (jts.size() != nv * 4 || wts.size() != nv * 4) return Status::error(Errc::kSyntax, ctx + ": JOINTS_0/WEIGHTS_0 count differs from POSITION");
      SkinWeights sw;
      for (std::size_t v = 0; v < nv; ++v) {
        mesh.positions.emplace_back(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]);
        std::array<std::uint16_t, kMaxInfluences> js{};
        glm::vec4 ws;
        for (int k = 0; k < 4; ++k) {
          const float jf = jts[v * 4 + static_cast<std::size_t>(k)];
          if (!(jf >= 0.0f && jf < static_cast<float>(skin.joints.size()))) return Status::error(Errc::kSyntax, ctx + ": joint index out of range at vertex " + std::to_string(v));
          int bj = body_joint_of_skin[static_cast<std::size_t>(jf)];
          for (int up = skin.joints[static_cast<std::size_t>(jf)]; bj < 0 && up >= 0; up = node_parent[static_cast<std::size_t>(up)])
            if (joint_of_node.count(up)) bj = joint_of_node[up];
          if (bj < 0) return Status::error(Errc::kSyntax, ctx + ": a face joint with no body joint above it");
          js[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(bj);
          ws[k] = wts[v * 4 + static_cast<std::size_t>(k)];
        }
        sw.joints.push_back(js);
        sw.weights.push_back(ws);
      }
      if (nor.size() == pos.size())
        for (std::size_t v = 0; v < nv; ++v) mesh.normals.emplace_back(nor[v * 3], nor[v * 3 + 1], nor[v * 3 + 2]);
      if (idx.empty())
        for (std::size_t v = 0; v + 2 < nv; v += 3) idx.insert(idx.end(), {float(v), float(v + 1), float(v + 2)});
      for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
        const glm::uvec3 tri(static_cast<unsigned>(idx[t]), static_cast<unsigned>(idx[t + 1]), static_cast<unsigned>(idx[t + 2]));
        if (tri.x >= nv || tri.y >= nv || tri.z >= nv) return Status::error(Errc::kSyntax, ctx + ": index out of range");
        mesh.triangles.push_back(tri);
      }
      mesh.role = out.meshes.meshes.empty() ? MeshRole::kSkin : MeshRole::kOther;
      if (gm.extras.IsObject() && gm.extras.Has("mpeg4")) {
        const tg::Value& mx = gm.extras.Get("mpeg4");
        if (mx.IsObject() && mx.Has("role") && mx.Get("role").IsString()) {
          const auto role = parse_mesh_role(mx.Get("role").Get<std::string>());
          if (!role) return Status::error(Errc::kSyntax, ctx + ": unknown extras.mpeg4.role");
          mesh.role = *role;
        }
      }
      if (mesh.normals.empty()) compute_normals(mesh);
      if (gm.extras.IsObject() && gm.extras.Has("mpeg4") && gm.extras.Get("mpeg4").Has("feature_points") && pi == 0) {
        const tg::Value& fps = gm.extras.Get("mpeg4").Get("feature_points");
        for (const auto& key : fps.Keys()) {
          const auto id = parse_fp_id(key);
          const tg::Value& v = fps.Get(key);
          if (!id || !v.IsNumber()) return Status::error(Errc::kSyntax, ctx + ": feature point '" + key + "': expected an FP id and a vertex index");
          const double vi = v.GetNumberAsDouble();
          if (!(vi >= 0 && vi < static_cast<double>(nv))) return Status::error(Errc::kOutOfRange, ctx + ": feature point " + key + ": vertex out of range");
          FeaturePoint fp;
          fp.mesh = static_cast<int>(out.meshes.meshes.size());
          fp.vertex = static_cast<int>(vi);
          fp.position = mesh.positions[static_cast<std::size_t>(fp.vertex)];
          out.meshes.set_fp(*id, fp);
        }
      }
      out.meshes.meshes.push_back(std::move(mesh));
      out.skin.push_back(std::move(sw));
    }
  }
  if (out.meshes.meshes.empty()) return Status::error(Errc::kSyntax, path + ": no mesh uses the skin");
  // Bone map (informational).
  if (!model.scenes.empty()) {
    const tg::Value& ex = model.scenes[0].extras;
    if (ex.IsObject() && ex.Has("mpeg4") && ex.Get("mpeg4").Has("body") && ex.Get("mpeg4").Get("body").Has("bone_map")) {
      const tg::Value& map = ex.Get("mpeg4").Get("body").Get("bone_map");
      for (const auto& key : map.Keys())
        if (map.Get(key).IsString()) out.bone_map.emplace_back(key, map.Get(key).Get<std::string>());
    }
    if (ex.IsObject() && ex.Has("mpeg4") && ex.Get("mpeg4").Has("body") && ex.Get("mpeg4").Get("body").Has("extension_baps"))
      if (Status s = read_extension_baps(ex.Get("mpeg4").Get("body").Get("extension_baps"), path, &out); !s.ok()) return s;
    if (ex.IsObject() && ex.Has("mpeg4") && ex.Get("mpeg4").Has("feature_points")) {  // points on no vertex
      const tg::Value& fps = ex.Get("mpeg4").Get("feature_points");
      for (const auto& key : fps.Keys()) {
        const auto id = parse_fp_id(key);
        const tg::Value& v = fps.Get(key);
        const tg::Value* p = v.IsObject() && v.Has("position") ? &v.Get("position") : nullptr;
        if (!id || !p || !p->IsArray() || p->ArrayLen() != 3)
          return Status::error(Errc::kSyntax, path + ": scene feature point '" + key + "': expected {\"position\": [x, y, z]}");
        FeaturePoint fp;
        fp.position = glm::vec3(p->Get(0).GetNumberAsDouble(), p->Get(1).GetNumberAsDouble(), p->Get(2).GetNumberAsDouble());
        if (!std::isfinite(fp.position.x) || !std::isfinite(fp.position.y) || !std::isfinite(fp.position.z))
          return Status::error(Errc::kOutOfRange, path + ": scene feature point " + key + ": position is not finite");
        if (!out.meshes.has_fp(*id)) out.meshes.set_fp(*id, fp);
      }
    }
  }
  if (Status s = check_body(&out); !s.ok()) return Status::error(s.code, path + ": " + s.message);
  *body = std::move(out);
  return Status::success();
}

Status read_gltf_body_animation(const std::string& path, const Body& body, BodyAnimation* out) {
  tg::TinyGLTF loader;
  tg::Model model;
  std::string err, warn;
  const bool ok = std::filesystem::path(path).extension() == ".gltf" ? loader.LoadASCIIFromFile(&model, &err, &warn, path)
                                                                      : loader.LoadBinaryFromFile(&model, &err, &warn, path);
  if (!ok) return Status::error(Errc::kSyntax, path + ": " + err);
  if (model.animations.empty()) return Status::error(Errc::kSyntax, path + ": no animation");
  const tg::Animation& a = model.animations[0];
  std::vector<float> times;
  std::size_t nf = 0;
  BodyAnimation anim;
  for (const auto& c : a.channels) {
    if (c.sampler < 0 || c.sampler >= static_cast<int>(a.samplers.size()) || c.target_node < 0 ||
        c.target_node >= static_cast<int>(model.nodes.size()))
      return Status::error(Errc::kSyntax, path + ": bad animation channel");
    const tg::AnimationSampler& s = a.samplers[static_cast<std::size_t>(c.sampler)];
    if (s.interpolation != "LINEAR") return Status::error(Errc::kUnsupported, path + ": only LINEAR samplers");
    std::vector<float> in;
    if (Status st = read_accessor(model, s.input, 1, &in, path + ": animation input"); !st.ok()) return st;
    if (nf == 0) {
      nf = in.size();
      times = in;
      anim.frame_rate = nf > 1 ? (nf - 1) / static_cast<double>(in.back() - in.front()) : 25.0;
      anim.local.assign(nf, std::vector<glm::quat>(body.joints.size(), glm::quat(1, 0, 0, 0)));
      anim.root.assign(nf, body.joints[0].centre);
    }
    if (in != times) return Status::error(Errc::kUnsupported, path + ": channels with different key times");
    const tg::Value& nx = model.nodes[static_cast<std::size_t>(c.target_node)].extras;
    if (c.target_path == "weights" || (nx.IsObject() && nx.Has("mpeg4") && nx.Get("mpeg4").Has("face_joint"))) continue;  // the face part
    const int j = body.find_joint(model.nodes[static_cast<std::size_t>(c.target_node)].name);
    if (j < 0) return Status::error(Errc::kUnsupported, path + ": channel on a node that is no body joint");
    std::vector<float> v;
    if (c.target_path == "rotation") {
      if (Status st = read_accessor(model, s.output, 4, &v, path + ": rotation output"); !st.ok()) return st;
      if (v.size() != nf * 4) return Status::error(Errc::kSyntax, path + ": rotation keys != times");
      for (std::size_t f = 0; f < nf; ++f) anim.local[f][static_cast<std::size_t>(j)] = glm::quat(v[f * 4 + 3], v[f * 4], v[f * 4 + 1], v[f * 4 + 2]);
    } else if (c.target_path == "translation") {
      if (Status st = read_accessor(model, s.output, 3, &v, path + ": translation output"); !st.ok()) return st;
      if (v.size() != nf * 3 || j != 0) return Status::error(Errc::kUnsupported, path + ": translation only on the root");
      for (std::size_t f = 0; f < nf; ++f) anim.root[f] = glm::vec3(v[f * 3], v[f * 3 + 1], v[f * 3 + 2]);
    } else {
      return Status::error(Errc::kUnsupported, path + ": channel path '" + c.target_path + "'");
    }
  }
  *out = std::move(anim);
  return Status::success();
}

}  // namespace fba::player
