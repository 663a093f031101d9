#include "fba/rig/rig.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "fba/rig/skin_binding.h"

namespace fba {

int Rig::find_field(const std::string& name) const {
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return static_cast<int>(i);
  return -1;
}

Pose make_pose(const Rig& rig) {
  Pose p;
  p.weights.assign(rig.fields.size(), 0.0f);
  return p;
}

void reset_pose(Pose* pose) {
  std::fill(pose->weights.begin(), pose->weights.end(), 0.0f);
  pose->joints.fill(JointPose{});
}

MeshPositions make_positions(const Rig& rig) { return rig.neutral; }

int add_field(Rig* rig, DisplacementField field) {
  if (!field.parts.empty() && field.parts[0].mesh == rig->skin_mesh) {
    const FieldPart skin_part = field.parts[0];  // a copy: field.parts grows below
    std::vector<int> slot(rig->neutral[rig->skin_mesh].size(), -1);
    for (size_t i = 0; i < skin_part.vertices.size(); ++i) slot[skin_part.vertices[i]] = static_cast<int>(i);
    for (size_t m = 0; m < rig->skin_bindings.size(); ++m) {
      const SkinBinding& b = rig->skin_bindings[m];
      if (b.empty()) continue;
      FieldPart part;
      part.mesh = static_cast<int>(m);
      for (size_t v = 0; v + 1 < b.start.size(); ++v) {
        glm::vec3 d(0.0f);
        bool any = false;
        for (std::uint32_t k = b.start[v]; k < b.start[v + 1]; ++k) {
          const int s = slot[b.skin[k]];
          if (s < 0) continue;
          d += b.weight[k] * skin_part.deltas[s];
          any = true;
        }
        if (!any) continue;
        part.vertices.push_back(static_cast<std::uint32_t>(v));
        part.deltas.push_back(d);
      }
      if (!part.vertices.empty()) field.parts.push_back(std::move(part));
    }
  }
  rig->fields.push_back(std::move(field));
  return static_cast<int>(rig->fields.size()) - 1;
}

std::array<glm::mat4, kNumJoints> joint_matrices(const Rig& rig, const Pose& pose) {
  std::array<glm::mat4, kNumJoints> m{};
  for (int j = 0; j < kNumJoints; ++j) {
    const Joint& joint = rig.joints[j];
    const JointPose& jp = pose.joints[j];
    const glm::mat4 local = glm::translate(glm::mat4(1.0f), joint.pivot + jp.translation) *
                            glm::mat4_cast(jp.rotation) * glm::translate(glm::mat4(1.0f), -joint.pivot);
    m[j] = joint.parent >= 0 ? m[joint.parent] * local : local;
  }
  return m;
}

namespace {

// Adds the weighted fields of a pose onto out (which holds p0 or more).
void add_fields(const Rig& rig, const Pose& pose, MeshPositions* out) {
  MeshPositions& o = *out;
  const size_t nf = std::min(rig.fields.size(), pose.weights.size());
  for (size_t i = 0; i < nf; ++i) {
    const float w = pose.weights[i];
    if (w == 0.0f) continue;
    for (const FieldPart& part : rig.fields[i].parts) {
      glm::vec3* dst = o[part.mesh].data();
      const std::uint32_t* idx = part.vertices.data();
      const glm::vec3* delta = part.deltas.data();
      const size_t n = part.vertices.size();
      for (size_t k = 0; k < n; ++k) dst[idx[k]] += w * delta[k];
    }
  }
}

// Four floats in one vector register (GCC/Clang vector extension).
using Float4 = float __attribute__((vector_size(16)));
Float4 lanes(const glm::vec3& v) { return Float4{v.x, v.y, v.z, 0.0f}; }
void store(const Float4& v, glm::vec3* out) { *out = glm::vec3(v[0], v[1], v[2]); }
struct Affine4 {
  Float4 c0, c1, c2, c3;  // the columns of M (xyz)
  Float4 operator()(const glm::vec3& p) const { return (c0 * p.x + c1 * p.y) + (c2 * p.z + c3); }
};

// Linear-blend skinning of the morphed positions in out, in place, with the
// joint matrices `mats`. Mesh m < 64 with bit m of `from_neutral` set is read
// from rig.neutral instead (a rigid mesh evaluate did not copy).
void skin_in_place(const Rig& rig, const std::array<glm::mat4, kNumJoints>& mats, std::uint64_t from_neutral,
                   MeshPositions* out) {
  MeshPositions& o = *out;
  std::array<bool, kNumJoints> identity{};
  for (int j = 0; j < kNumJoints; ++j) identity[j] = mats[j] == glm::mat4(1.0f);
  // M·(p, 1) on the xyz rows only, summed in glm's order for mat4·vec4
  // ((c0·x + c1·y) + (c2·z + c3·1)), so results match it bit for bit. The
  // three rows go through one 4-lane vector (GCC/Clang vector extensions:
  // each lane is the scalar IEEE operation, the 4th lane is unused), about
  // half the instructions of the scalar form.
  std::array<Affine4, kNumJoints> aff;
  for (int j = 0; j < kNumJoints; ++j)
    aff[j] = {lanes(glm::vec3(mats[j][0])), lanes(glm::vec3(mats[j][1])), lanes(glm::vec3(mats[j][2])),
              lanes(glm::vec3(mats[j][3]))};
  for (size_t m = 0; m < rig.neutral.size(); ++m) {
    const MeshSkin& sk = rig.skins[m];
    glm::vec3* pos = o[m].data();
    const size_t nv = o[m].size();
    if (sk.single_joint >= 0) {
      if (identity[sk.single_joint]) continue;
      const Affine4 a = aff[sk.single_joint];
      const glm::vec3* src = m < 64 && (from_neutral >> m & 1) ? rig.neutral[m].data() : pos;
      for (size_t v = 0; v < nv; ++v) store(a(src[v]), &pos[v]);
      continue;
    }
    // Blending identical matrices is not exact in float: skip meshes whose
    // joints all stand still, so a neutral pose gives the neutral mesh bit for bit.
    if (identity[kJointHead] && identity[kJointJaw] && identity[kJointEyeL] && identity[kJointEyeR]) continue;
    const SkinInfluence* inf = sk.influences.data();
    for (size_t v = 0; v < nv; ++v) {
      const SkinInfluence& in = inf[v];
      const glm::vec3 p = pos[v];
      if (in.weight[0] == 1.0f) {
        if (!identity[in.joint[0]]) store(aff[in.joint[0]](p), &pos[v]);
        continue;
      }
      Float4 acc = {0.0f, 0.0f, 0.0f, 0.0f};
      for (int k = 0; k < 4; ++k)
        if (in.weight[k] != 0.0f) acc += in.weight[k] * aff[in.joint[k]](p);
      store(acc, &pos[v]);
    }
  }
}

}  // namespace

// Based on: DESIGN.md "The face rig": morph (sparse fields) then linear-blend
// skinning, i.e. glTF's vertex pipeline.
void evaluate(const Rig& rig, const Pose& pose, MeshPositions* out) {
  MeshPositions& o = *out;
  assert(o.size() == rig.neutral.size());
  const std::array<glm::mat4, kNumJoints> mats = joint_matrices(rig, pose);
  const size_t nf = std::min(rig.fields.size(), pose.weights.size());
  // A rigid mesh (one joint) that no weighted field touches is written in one
  // pass, neutral -> skinned, without the copy (eyes, teeth, hair). Meshes past
  // the first 64 always take the copy path.
  std::uint64_t touched = 0;
  for (size_t i = 0; i < nf; ++i)
    if (pose.weights[i] != 0.0f)
      for (const FieldPart& part : rig.fields[i].parts)
        if (part.mesh < 64) touched |= std::uint64_t{1} << part.mesh;
  std::uint64_t direct = 0;
  for (size_t m = 0; m < rig.neutral.size() && m < 64; ++m) {
    const MeshSkin& sk = rig.skins[m];
    if (!(touched >> m & 1) && sk.single_joint >= 0 && mats[sk.single_joint] != glm::mat4(1.0f))
      direct |= std::uint64_t{1} << m;
  }
  for (size_t m = 0; m < rig.neutral.size(); ++m)
    if (!(m < 64 && (direct >> m & 1))) std::copy(rig.neutral[m].begin(), rig.neutral[m].end(), o[m].begin());
  add_fields(rig, pose, out);
  skin_in_place(rig, mats, direct, out);
}

void morph(const Rig& rig, const Pose& pose, MeshPositions* out) {
  MeshPositions& o = *out;
  assert(o.size() == rig.neutral.size());
  for (size_t m = 0; m < rig.neutral.size(); ++m) std::copy(rig.neutral[m].begin(), rig.neutral[m].end(), o[m].begin());
  add_fields(rig, pose, out);
}

void skin_morphed(const Rig& rig, const Pose& pose, MeshPositions* positions) {
  assert(positions->size() == rig.neutral.size());
  skin_in_place(rig, joint_matrices(rig, pose), 0, positions);
}

}  // namespace fba
