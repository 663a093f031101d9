// glTF 2.0 animation export on the shared writer core (player/gltf/gltf_writer.h).
//
// Based on: the glTF 2.0 specification: §3.7.2.2 morph targets (POSITION
// deltas need min/max), §3.7.3 skins (jointMatrix = globalTransform(joint) ·
// inverseBindMatrix; the skinned mesh node's own transform is ignored, so mesh
// nodes stay at the root with none), §3.11 animations (LINEAR weights and
// translation, slerp rotation, strictly increasing input times). The mapping
// of Rig joints to nodes is the one fba/rig/rig.h states. Morph weights in [0, 1]:
// a glTF viewer computes p0 + Σ_t u_t T_t; with T_t = s_t · D_f (s_t > 0 the
// positive target of field f, s_t < 0 the negative one) and u_t = max(0, w_f / s_t),
// Σ_t u_t T_t = w_f · D_f exactly (only one of a field's two targets is non-zero
// at a key), and linear interpolation of u between keys is linear
// interpolation of w_f, so the file plays as before at and between keys.
#include "player/gltf/gltf_export.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "codec/atomic_file.h"
#include "fba/eval/fap_fidelity.h"
#include "fba/mapping/fap_mapping.h"
#include "player/gltf/gltf_writer.h"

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

// Field weights of the default FAP ranges below this count as no motion (the
// joint solve's float noise): no target is made for them.
constexpr float kRangeNoise = 1e-6f;

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Status check_inputs(const Face& face, const Rig& rig, const ExportAnimation* animation, const ExportOptions& options) {
  if (rig.neutral.size() != face.meshes.size() || rig.skins.size() != face.meshes.size())
    return Status::error(Errc::kInvalidArgument, "export: the rig was not built from this face (mesh count)");
  for (std::size_t m = 0; m < face.meshes.size(); ++m)
    if (rig.neutral[m].size() != face.meshes[m].positions.size())
      return Status::error(Errc::kInvalidArgument, "export: the rig was not built from this face (mesh '" +
                                                       face.meshes[m].name + "' vertex count)");
  if (Status s = check_face_meshes(face); !s) return Status::error(s.code, "export: " + s.message);
  for (std::size_t m = 0; m < face.meshes.size(); ++m) {
    const Mesh& mesh = face.meshes[m];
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

// --- Step: plan the morph targets ----------------------------------------------

// The largest positive and negative weight (as magnitudes) each field takes
// with one FAP at a time at +/- its default range (fba/eval/fap_fidelity.h), before
// fold limiting (which only scales weights down).
void default_range_weights(const Rig& rig, std::vector<float>* pos, std::vector<float>* neg) {
  pos->assign(rig.fields.size(), 0.0f);
  neg->assign(rig.fields.size(), 0.0f);
  Pose pose = make_pose(rig);
  for (int n = 3; n <= kNumFaps; ++n)
    for (int sign : {1, -1}) {
      if (sign < 0 && fap_info(n).unidirectional) continue;
      FapValues values;
      values.set(n, double(sign) * fap_default_range(n));
      fap_to_pose(rig, values, &pose);
      for (std::size_t f = 0; f < rig.fields.size() && f < pose.weights.size(); ++f) {
        const float w = pose.weights[f];
        if (!std::isfinite(w)) continue;
        (*pos)[f] = std::max((*pos)[f], w);
        (*neg)[f] = std::max((*neg)[f], -w);
      }
    }
}

}  // namespace

// The targets of every mesh (skinned export). Each field with a part on the
// mesh gives a positive target when it takes positive weights and a negative
// one ("<name>_neg") when it takes negative ones: in the animation, or for a
// rig without one over the FAPs' default ranges; a field the animation never
// moves keeps one target (positive unless the ranges only drive it negative),
// so the rig stays complete. Each target is scaled by the largest weight of its
// sign in the animation and over the default ranges (1 when there is none), so
// every exported weight is in [0, 1] and a target means the same in every
// export of a face unless a stream goes past the default ranges.
std::vector<std::vector<MorphTarget>> plan_morph_targets(const Rig& rig, const ExportAnimation* animation) {
  std::vector<float> range_pos, range_neg;
  default_range_weights(rig, &range_pos, &range_neg);
  std::vector<float> file_pos(rig.fields.size(), 0.0f), file_neg(rig.fields.size(), 0.0f);
  if (animation != nullptr)
    for (const Pose& p : animation->poses)
      for (std::size_t f = 0; f < rig.fields.size(); ++f) {
        const float w = p.weights[f];
        if (!std::isfinite(w)) continue;
        file_pos[f] = std::max(file_pos[f], w);
        file_neg[f] = std::max(file_neg[f], -w);
      }
  std::vector<std::vector<MorphTarget>> targets(rig.neutral.size());
  for (std::size_t f = 0; f < rig.fields.size(); ++f) {
    const float rp = range_pos[f] >= kRangeNoise ? range_pos[f] : 0.0f;
    const float rn = range_neg[f] >= kRangeNoise ? range_neg[f] : 0.0f;
    bool want_pos, want_neg;
    if (animation != nullptr && (file_pos[f] > 0.0f || file_neg[f] > 0.0f)) {
      want_pos = file_pos[f] > 0.0f;
      want_neg = file_neg[f] > 0.0f;
    } else if (animation == nullptr && (rp > 0.0f || rn > 0.0f)) {
      want_pos = rp > 0.0f;
      want_neg = rn > 0.0f;
    } else {  // never moves here: one target
      want_neg = rn > 0.0f && rp == 0.0f;
      want_pos = !want_neg;
    }
    const float sp = std::max(file_pos[f], rp), sn = std::max(file_neg[f], rn);
    const DisplacementField& field = rig.fields[f];
    for (const FieldPart& part : field.parts) {
      if (part.vertices.empty()) continue;
      std::vector<MorphTarget>& list = targets[static_cast<std::size_t>(part.mesh)];
      if (!list.empty() && list.back().field == static_cast<int>(f)) continue;  // one part per mesh counts
      const int fi = static_cast<int>(f);
      if (want_pos) list.push_back({fi, sp > 0.0f ? double(sp) : 1.0, field.name});
      if (want_neg) list.push_back({fi, sn > 0.0f ? -double(sn) : -1.0, field.name + "_neg"});
    }
  }
  return targets;
}

// The exported weight of target t at a pose: in [0, 1] by construction.
float target_weight(const MorphTarget& t, const Pose& pose) {
  const float w = pose.weights[static_cast<std::size_t>(t.field)];
  if (!std::isfinite(w)) return 0.0f;
  return static_cast<float>(std::clamp(double(w) / t.scale, 0.0, 1.0));
}

namespace {

// --- Step: baked frames -------------------------------------------------------

// Baked export: evaluate()'s positions at every key minus the neutral ones.
struct BakedFrames {
  std::vector<std::vector<std::vector<glm::vec3>>> delta;  // [key][mesh] -> dense deltas
  std::vector<bool> moves;                                 // per mesh: some key moves it
};

BakedFrames bake_frames(const Rig& rig, const ExportAnimation& animation) {
  const std::size_t num_meshes = rig.neutral.size();
  BakedFrames baked;
  baked.moves.assign(num_meshes, false);
  MeshPositions positions = make_positions(rig);
  baked.delta.resize(animation.poses.size());
  for (std::size_t k = 0; k < animation.poses.size(); ++k) {
    evaluate(rig, animation.poses[k], &positions);
    baked.delta[k].resize(num_meshes);
    for (std::size_t m = 0; m < num_meshes; ++m) {
      std::vector<glm::vec3>& d = baked.delta[k][m];
      d.resize(positions[m].size());
      for (std::size_t v = 0; v < d.size(); ++v) {
        d[v] = positions[m][v] - rig.neutral[m][v];
        if (d[v] != glm::vec3(0.0f)) baked.moves[m] = true;
      }
    }
  }
  return baked;
}

// --- Step: meshes ----------------------------------------------------------------

// What the mesh step leaves for the animation step.
struct ExportedMeshes {
  std::vector<int> node;                          // glTF node per face mesh
  std::vector<std::vector<MorphTarget>> targets;  // skinned: per mesh, in target order
  std::vector<std::size_t> target_count;          // per mesh
  tg::Value::Object scene_fps;                    // feature points on no vertex
};

void add_skin_attributes(const MeshSkin& skin, std::size_t n, GltfBuilder* b, tg::Primitive* prim) {
  std::vector<std::uint8_t> joints;
  std::vector<float> weights;
  skin_attributes(skin, n, &joints, &weights);
  const int jview = b->add_view(joints.data(), joints.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
  prim->attributes["JOINTS_0"] = b->add_accessor(jview, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, n);
  const int wview = b->add_view(weights.data(), weights.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  prim->attributes["WEIGHTS_0"] = b->add_accessor(wview, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);
}

// The rig targets of one mesh (field deltas × scale); their names and, in
// extras.mpeg4.targets, the field and scale of each.
void add_rig_targets(const Rig& rig, std::size_t mi, std::size_t n, const std::vector<MorphTarget>& targets,
                     GltfBuilder* b, tg::Primitive* prim, std::vector<std::string>* names, tg::Value::Object* mpeg4) {
  std::vector<glm::vec3> scaled;
  tg::Value::Array meaning;
  for (const MorphTarget& t : targets) {
    const DisplacementField& field = rig.fields[static_cast<std::size_t>(t.field)];
    for (const FieldPart& part : field.parts) {
      if (part.mesh != static_cast<int>(mi)) continue;
      scaled.resize(part.deltas.size());
      for (std::size_t i = 0; i < part.deltas.size(); ++i)
        scaled[i] = glm::vec3(glm::dvec3(part.deltas[i]) * t.scale);
      std::map<std::string, int> attr;
      attr["POSITION"] = b->add_target(n, part.vertices.data(), scaled.data(), part.vertices.size());
      prim->targets.push_back(std::move(attr));
      break;
    }
    names->push_back(t.name);
    tg::Value::Object o;
    o["field"] = tg::Value(field.name);
    o["scale"] = tg::Value(t.scale);
    meaning.emplace_back(o);
  }
  if (!meaning.empty()) (*mpeg4)["targets"] = tg::Value(std::move(meaning));
}

// Baked: one target per key (dense deltas freed once written).
void add_baked_targets(std::size_t mi, std::size_t n, BakedFrames* baked, GltfBuilder* b, tg::Primitive* prim,
                       std::vector<std::string>* names) {
  std::vector<std::uint32_t> index;
  std::vector<glm::vec3> delta;
  for (std::size_t k = 0; k < baked->delta.size(); ++k) {
    const std::vector<glm::vec3>& d = baked->delta[k][mi];
    index.clear();
    delta.clear();
    for (std::size_t v = 0; v < n; ++v)
      if (d[v] != glm::vec3(0.0f)) {
        index.push_back(static_cast<std::uint32_t>(v));
        delta.push_back(d[v]);
      }
    std::map<std::string, int> attr;
    attr["POSITION"] = b->add_target(n, index.data(), delta.data(), index.size());
    prim->targets.push_back(std::move(attr));
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05zu", k);
    names->emplace_back(name);
    std::vector<glm::vec3>().swap(baked->delta[k][mi]);  // written: free it
  }
}

Status add_meshes(const Face& face, const Rig& rig, const ExportAnimation* animation, const ExportOptions& options,
                  GltfBuilder* b, ExportedMeshes* out) {
  const std::size_t num_meshes = face.meshes.size();
  const bool skinned = !options.baked;
  FeaturePointExtras fps;
  if (Status s = feature_point_extras(face, &fps); !s) return Status::error(s.code, "export: " + s.message);
  out->scene_fps = fps.scene;
  std::vector<int> texture_of;
  if (Status s = add_face_textures(face, b, &texture_of); !s) return Status::error(s.code, "export: " + s.message);
  if (skinned) out->targets = plan_morph_targets(rig, animation);
  BakedFrames baked;
  if (options.baked) baked = bake_frames(rig, *animation);
  out->node.assign(num_meshes, -1);
  out->target_count.assign(num_meshes, 0);
  for (std::size_t mi = 0; mi < num_meshes; ++mi) {
    const std::size_t n = face.meshes[mi].positions.size();
    tg::Primitive prim = face_primitive(face, mi, texture_of, b);
    std::vector<std::string> names;
    tg::Value::Object mpeg4;
    if (skinned) {
      add_skin_attributes(rig.skins[mi], n, b, &prim);
      add_rig_targets(rig, mi, n, out->targets[mi], b, &prim, &names, &mpeg4);
    } else if (baked.moves[mi]) {
      add_baked_targets(mi, n, &baked, b, &prim, &names);
    }
    out->target_count[mi] = prim.targets.size();
    if (b->over_budget())
      return Status::error(Errc::kInvalidArgument,
                           "export: the file would exceed " + std::to_string(options.max_bytes >> 20) + " MiB");
    out->node[mi] = add_face_mesh_node(face.meshes[mi], std::move(prim), fps.mesh[mi], names, mpeg4, b);
    if (skinned) b->model.nodes[static_cast<std::size_t>(out->node[mi])].skin = 0;
  }
  return Status::success();
}

// --- Step: skeleton --------------------------------------------------------------

// The joint nodes (head the root, the others its children) and skin 0; the
// root joint's node goes to `scene_nodes`. Returns the node of each joint.
std::array<int, kNumJoints> add_skeleton(const Rig& rig, GltfBuilder* b, std::vector<int>* scene_nodes) {
  tg::Model& model = b->model;
  std::array<int, kNumJoints> joint_node{};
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
      scene_nodes->push_back(joint_node[static_cast<std::size_t>(j)]);
  }
  std::vector<float> ibm;
  ibm.reserve(16 * kNumJoints);
  for (int j = 0; j < kNumJoints; ++j) {
    const glm::vec3 p = rig.joints[static_cast<std::size_t>(j)].pivot;
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p.x, -p.y, -p.z, 1};  // column-major T(-pivot)
    ibm.insert(ibm.end(), m, m + 16);
  }
  tg::Skin skin;
  skin.name = "face_rig";
  skin.inverseBindMatrices = b->add_floats(ibm, TINYGLTF_TYPE_MAT4, kNumJoints, false);
  for (int j = 0; j < kNumJoints; ++j) skin.joints.push_back(joint_node[static_cast<std::size_t>(j)]);
  for (int j = 0; j < kNumJoints; ++j)
    if (rig.joints[static_cast<std::size_t>(j)].parent < 0) skin.skeleton = joint_node[static_cast<std::size_t>(j)];
  model.skins.push_back(std::move(skin));
  return joint_node;
}

// --- Step: animation -------------------------------------------------------------

Status add_animation(const Rig& rig, const ExportAnimation& animation, const ExportedMeshes& meshes,
                     const std::array<int, kNumJoints>& joint_node, bool skinned, GltfBuilder* b) {
  const std::size_t keys = animation.poses.size();
  tg::Animation anim;
  anim.name = animation.name.empty() ? "animation" : animation.name;
  std::vector<float> times(keys);
  for (std::size_t k = 0; k < keys; ++k) times[k] = static_cast<float>(double(k) / animation.frame_rate);
  for (std::size_t k = 1; k < keys; ++k)
    if (!(times[k] > times[k - 1]))
      return Status::error(Errc::kInvalidArgument, "export: key times collapse in float (too many frames for the rate)");
  const int input = b->add_floats(times, TINYGLTF_TYPE_SCALAR, keys, true);
  auto add_channel = [&](const std::vector<float>& values, int type, int node, const char* path) {
    tg::AnimationSampler s;
    s.input = input;
    s.interpolation = "LINEAR";
    const std::size_t count = type == TINYGLTF_TYPE_SCALAR ? values.size() : keys;
    s.output = b->add_floats(values, type, count, false);
    anim.samplers.push_back(s);
    tg::AnimationChannel c;
    c.sampler = static_cast<int>(anim.samplers.size() - 1);
    c.target_node = node;
    c.target_path = path;
    anim.channels.push_back(c);
  };
  std::vector<float> values;
  for (std::size_t mi = 0; mi < meshes.node.size(); ++mi) {
    const std::size_t nt = meshes.target_count[mi];
    if (nt == 0) continue;
    values.assign(keys * nt, 0.0f);
    for (std::size_t k = 0; k < keys; ++k) {
      if (skinned) {
        for (std::size_t t = 0; t < nt; ++t) values[k * nt + t] = target_weight(meshes.targets[mi][t], animation.poses[k]);
      } else {
        values[k * nt + k] = 1.0f;
      }
    }
    add_channel(values, TINYGLTF_TYPE_SCALAR, meshes.node[mi], "weights");
  }
  if (skinned) {
    for (int j = 0; j < kNumJoints; ++j) {
      std::vector<float> tr(keys * 3), rot(keys * 4);
      bool moves_t = false, moves_r = false;
      glm::quat previous(1.0f, 0.0f, 0.0f, 0.0f);
      const glm::vec3 rest = joint_translation(rig, j, JointPose{});
      for (std::size_t k = 0; k < keys; ++k) {
        const JointPose& jp = animation.poses[k].joints[static_cast<std::size_t>(j)];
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
    add_channel(rot, TINYGLTF_TYPE_VEC4, meshes.node[0], "rotation");
  }
  b->model.animations.push_back(std::move(anim));
  return Status::success();
}

}  // namespace

Status export_gltf(const Face& face, const Rig& rig, const ExportAnimation* animation, const ExportOptions& options,
                   std::vector<std::uint8_t>* out, std::size_t* morph_targets) {
  if (Status s = check_inputs(face, rig, animation, options); !s) return s;
  const bool skinned = !options.baked;
  GltfBuilder b(options.generator, options.max_bytes);
  ExportedMeshes meshes;
  if (Status s = add_meshes(face, rig, animation, options, &b, &meshes); !s) return s;
  std::vector<int> scene_nodes = meshes.node;
  std::array<int, kNumJoints> joint_node{};
  if (skinned) joint_node = add_skeleton(rig, &b, &scene_nodes);
  if (animation != nullptr)
    if (Status s = add_animation(rig, *animation, meshes, joint_node, skinned, &b); !s) return s;
  if (b.over_budget())
    return Status::error(Errc::kInvalidArgument,
                         "export: the file would exceed " + std::to_string(options.max_bytes >> 20) + " MiB");
  add_face_scene(face, std::move(scene_nodes), meshes.scene_fps, &b);
  if (Status s = serialise_gltf(b, options.binary, out); !s) return Status::error(s.code, "export: " + s.message);
  if (morph_targets != nullptr) {
    *morph_targets = 0;
    for (std::size_t n : meshes.target_count) *morph_targets += n;
  }
  return Status::success();
}

Status write_gltf_export(const Face& face, const Rig& rig, const ExportAnimation* animation, ExportOptions options,
                         const std::string& path, std::size_t* morph_targets) {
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
  if (Status s = export_gltf(face, rig, animation, options, &bytes, morph_targets); !s) {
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
