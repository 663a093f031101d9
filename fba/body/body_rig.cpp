// Based on: see body_rig.h (LOA mapping, local-axes composition, linear blend
// skinning).
#include "fba/body/body_rig.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "fba/body/hanim.h"

namespace fba {

Status BodyRig::init(const Body& body, BapConvention convention, const BapUnits& units) {
  for (const auto& j : body.joints)
    if (j.hanim < 0 || j.hanim >= kNumHanimJoints)
      return Status::error(Errc::kInvalidArgument, "body rig: run check_body first (joint '" + j.name + "')");
  body_ = &body;
  convention_ = convention;
  metres_per_unit_ = static_cast<float>(units.metres_per_unit);
  // Which body joint stands for each H-Anim joint: itself, else the nearest present ancestor.
  std::vector<int> present(kNumHanimJoints, -1);
  for (std::size_t i = 0; i < body.joints.size(); ++i) present[static_cast<std::size_t>(body.joints[i].hanim)] = static_cast<int>(i);
  target_.assign(kNumHanimJoints, -1);
  for (int h = 0; h < kNumHanimJoints; ++h) {  // parents come first in the H-Anim table
    const int p = hanim_joint(h).parent;
    target_[static_cast<std::size_t>(h)] =
        present[static_cast<std::size_t>(h)] >= 0 ? present[static_cast<std::size_t>(h)]
                                                  : (p >= 0 ? target_[static_cast<std::size_t>(p)] : -1);
  }
  // Terms per body joint: H-Anim joints in table order (ancestors before descendants).
  terms_.assign(body.joints.size(), {});
  for (int h = 0; h < kNumHanimJoints; ++h) {
    const int t = target_[static_cast<std::size_t>(h)];
    if (t < 0) continue;
    const JointBaps jb = joint_rotation_baps(h, convention);
    for (int i = 0; i < jb.count; ++i) {
      const int n = jb.baps[static_cast<std::size_t>(i)];
      terms_[static_cast<std::size_t>(t)].push_back(
          {bap_dof(n, convention).axis, n, static_cast<float>(units.radians_per_unit)});
    }
  }
  // Extension BAPs the body defines: after the joint's standard terms, in increasing number.
  std::vector<BodyExtensionBap> ext = body.extension_baps;
  std::sort(ext.begin(), ext.end(), [](const BodyExtensionBap& x, const BodyExtensionBap& y) { return x.bap < y.bap; });
  mapped_.fill(false);
  for (const BodyExtensionBap& e : ext) {
    if (e.bap <= kNumBapsV31 || e.bap > kNumBaps || e.joint < 0 || e.joint >= static_cast<int>(body.joints.size()))
      return Status::error(Errc::kInvalidArgument, "body rig: run check_body first (extension BAP " + std::to_string(e.bap) + ")");
    terms_[static_cast<std::size_t>(e.joint)].push_back({e.axis, e.bap, static_cast<float>(units.radians_per_unit)});
    mapped_[static_cast<std::size_t>(e.bap - 1)] = true;
  }
  for (int k = 0; k < 3; ++k) {
    translation_baps_[static_cast<std::size_t>(k)] = 0;
    translation_axes_[static_cast<std::size_t>(k)] = glm::vec3(0.0f);
    const BapDof d = bap_dof(181 + k, convention);
    if (d.kind == BapDofKind::kTranslation) {
      translation_baps_[static_cast<std::size_t>(k)] = 181 + k;
      translation_axes_[static_cast<std::size_t>(k)] = d.axis;
    }
  }
  return Status::success();
}

void BodyRig::pose(const BapValues& values, BodyPose* pose) const {
  this->pose(values, pose, -1, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
}

void BodyRig::pose(const BapValues& values, BodyPose* pose, int extra_joint, const glm::quat& extra) const {
  const std::size_t n = body_->joints.size();
  pose->local.resize(n);
  pose->world.resize(n);
  pose->skinning.resize(n);
  glm::vec3 t(0.0f);
  for (int k = 0; k < 3; ++k) {
    const int b = translation_baps_[static_cast<std::size_t>(k)];
    if (b > 0) t += translation_axes_[static_cast<std::size_t>(k)] *
                    (static_cast<float>(values[static_cast<std::size_t>(b - 1)]) * metres_per_unit_);
  }
  for (std::size_t j = 0; j < n; ++j) {
    glm::quat q(1.0f, 0.0f, 0.0f, 0.0f);
    for (const Term& term : terms_[j]) {
      const std::int32_t v = values[static_cast<std::size_t>(term.bap - 1)];
      if (v != 0) q = q * glm::angleAxis(static_cast<float>(v) * term.radians, term.axis);
    }
    if (static_cast<int>(j) == extra_joint) q = q * extra;
    pose->local[j] = q;
    const BodyJoint& joint = body_->joints[j];
    const glm::mat4 r = glm::mat4_cast(q);
    if (joint.parent < 0) {
      pose->world[j] = glm::translate(glm::mat4(1.0f), joint.centre + t) * r;
    } else {
      const BodyJoint& parent = body_->joints[static_cast<std::size_t>(joint.parent)];
      pose->world[j] = pose->world[static_cast<std::size_t>(joint.parent)] *
                       glm::translate(glm::mat4(1.0f), joint.centre - parent.centre) * r;
    }
    pose->skinning[j] = pose->world[j] * glm::translate(glm::mat4(1.0f), -joint.centre);
  }
}

void linear_blend_skin(const std::vector<glm::vec3>& src, const SkinWeights& sw, const std::vector<glm::mat4>& skinning,
                       std::vector<glm::vec3>* out) {
  auto& dst = *out;
  dst.resize(src.size());
  for (std::size_t v = 0; v < src.size(); ++v) {
    const glm::vec4 p(src[v], 1.0f);
    glm::vec3 acc(0.0f);
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = sw.weights[v][k];
      if (w == 0.0f) continue;
      acc += w * glm::vec3(skinning[sw.joints[v][static_cast<std::size_t>(k)]] * p);
    }
    dst[v] = acc;
  }
}

void BodyRig::skin(const BodyPose& pose, BodyPositions* out) const {
  const auto& meshes = body_->meshes.meshes;
  out->resize(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m)
    linear_blend_skin(meshes[m].positions, body_->skin[m], pose.skinning, &(*out)[m]);
}

std::vector<int> BodyRig::missing_joints() const {
  std::vector<int> out;
  std::vector<bool> present(kNumHanimJoints, false);
  for (const auto& j : body_->joints) present[static_cast<std::size_t>(j.hanim)] = true;
  for (int h = 0; h < kNumHanimJoints; ++h)
    if (!present[static_cast<std::size_t>(h)] && joint_rotation_baps(h, convention_).count > 0) out.push_back(h);
  return out;
}

std::vector<int> BodyRig::unmapped_extension_baps(const BapValues& values) const {
  std::vector<int> out;
  for (int n = kNumBapsV31 + 1; n <= kNumBaps; ++n)
    if (values[static_cast<std::size_t>(n - 1)] != 0 && !mapped_[static_cast<std::size_t>(n - 1)]) out.push_back(n);
  return out;
}

}  // namespace fba
