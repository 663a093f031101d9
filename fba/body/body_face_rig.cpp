// Based on: see body_face_rig.h (morph then skin with merged weights; the
// head-rotation rule).
#include "fba/body/body_face_rig.h"

#include <algorithm>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "fba/body/hanim.h"
#include "fba/mapping/build_rig.h"

namespace fba {

namespace {

bool any_set(const BapValues& values, const std::vector<int>& baps) {
  for (const int b : baps)
    if (values[static_cast<std::size_t>(b - 1)] != 0) return true;
  return false;
}

}  // namespace

std::vector<int> head_baps(BapConvention convention) {
  std::vector<int> out;
  for (const char* name : {"skullbase", "vc1", "vc2", "vc3", "vc4", "vc5", "vc6", "vc7"}) {
    const JointBaps jb = joint_rotation_baps(find_hanim_joint(name), convention);
    for (int i = 0; i < jb.count; ++i) out.push_back(jb.baps[static_cast<std::size_t>(i)]);
  }
  return out;
}

bool baps_turn_head(const BapValues& values, BapConvention convention) { return any_set(values, head_baps(convention)); }

Status BodyFaceRig::init(const Body& body, BapConvention convention, const BapUnits& units, const RigOptions& options) {
  if (Status s = body_rig_.init(body, convention, units); !s.ok()) return s;
  body_ = &body;
  if (Status s = extract_body_head(body, &head_); !s.ok()) return s;
  if (Status s = build_rig(head_.face, options, &rig_); !s.ok())
    return Status::error(s.code, "body '" + body.name + "': head: " + s.message);
  skullbase_ = body.find_joint("skullbase");
  head_baps_ = head_baps(convention);
  const std::size_t nj = body.joints.size();
  // The face joints as merged joints.
  face_joints_.clear();
  merged_of_rig_joint_.fill(-1);
  const std::array<std::pair<int, const char*>, 3> extra = {
      {{kJointJaw, "skullbase"}, {kJointEyeL, "l_eyeball_joint"}, {kJointEyeR, "r_eyeball_joint"}}};
  for (const auto& [rj, parent] : extra) {
    BodyFaceJoint fj;
    fj.name = rig_.joints[static_cast<std::size_t>(rj)].name;
    fj.rig_joint = rj;
    fj.parent = body.find_joint(parent);
    if (fj.parent < 0) fj.parent = skullbase_;
    fj.pivot = rig_.joints[static_cast<std::size_t>(rj)].pivot;
    merged_of_rig_joint_[static_cast<std::size_t>(rj)] = static_cast<int>(nj + face_joints_.size());
    face_joints_.push_back(fj);
  }
  // Merged weights.
  std::vector<bool> head_joint(nj, false);
  for (std::size_t j = 0; j < nj; ++j) {
    const std::string& n = body.joints[j].name;
    head_joint[j] = n == "skullbase" || n == "l_eyeball_joint" || n == "r_eyeball_joint";
  }
  skin_ = body.skin;
  truncated_ = 0;
  max_dropped_ = 0.0f;
  for (std::size_t fm = 0; fm < head_.body_mesh.size(); ++fm) {
    const std::size_t bm = static_cast<std::size_t>(head_.body_mesh[fm]);
    const MeshSkin& ms = rig_.skins[fm];
    for (std::size_t v = 0; v < head_.body_vertex[fm].size(); ++v) {
      const std::size_t bv = head_.body_vertex[fm][v];
      SkinInfluence face_inf;
      if (ms.single_joint >= 0) {
        face_inf.joint = {static_cast<std::uint8_t>(ms.single_joint), 0, 0, 0};
        face_inf.weight = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
      } else {
        face_inf = ms.influences[v];
      }
      std::vector<std::pair<float, std::uint16_t>> inf;  // (weight, merged joint)
      auto add = [&](std::uint16_t j, float w) {
        if (w <= 0.0f) return;
        for (auto& e : inf)
          if (e.second == j) {
            e.first += w;
            return;
          }
        inf.emplace_back(w, j);
      };
      for (int k = 0; k < kMaxInfluences; ++k) {
        const std::uint16_t j = skin_[bm].joints[bv][static_cast<std::size_t>(k)];
        const float w = skin_[bm].weights[bv][k];
        if (!head_joint[j]) {
          add(j, w);
          continue;
        }
        for (int f = 0; f < 4; ++f) {
          const int rj = face_inf.joint[static_cast<std::size_t>(f)];
          const int mj = rj == kJointHead ? -1 : merged_of_rig_joint_[static_cast<std::size_t>(rj)];
          add(mj < 0 ? j : static_cast<std::uint16_t>(mj), w * face_inf.weight[f]);
        }
      }
      std::sort(inf.begin(), inf.end(), [](const auto& l, const auto& r) { return l.first > r.first; });
      if (inf.size() > kMaxInfluences) {
        ++truncated_;
        float dropped = 0.0f, all = 0.0f;
        for (std::size_t k = 0; k < inf.size(); ++k) (k >= kMaxInfluences ? dropped : all) += inf[k].first;
        max_dropped_ = std::max(max_dropped_, dropped / (all + dropped));
        inf.resize(kMaxInfluences);
      }
      float sum = 0.0f;
      for (const auto& e : inf) sum += e.first;
      std::array<std::uint16_t, kMaxInfluences> js{};
      glm::vec4 ws(0.0f);
      for (std::size_t k = 0; k < inf.size(); ++k) {
        js[k] = inf[k].second;
        ws[static_cast<int>(k)] = inf[k].first / sum;
      }
      skin_[bm].joints[bv] = js;
      skin_[bm].weights[bv] = ws;
    }
  }
  return Status::success();
}

BodyFaceFrame BodyFaceRig::make_frame() const {
  BodyFaceFrame f;
  f.face = fba::make_frame(rig_);
  f.head_morphed = make_positions(rig_);
  f.morphed.resize(body_->meshes.meshes.size());
  for (std::size_t m = 0; m < f.morphed.size(); ++m) f.morphed[m] = body_->meshes.meshes[m].positions;
  f.positions = f.morphed;
  f.skinning.resize(num_joints());
  return f;
}

void BodyFaceRig::animate(const FapValues& faps, const BapValues& baps, BodyFaceFrame* f) const {
  // The face rig posed as fba::animate does (the fold limiter judges the face
  // rig's own skin, jaw open), and the morph of its weights, computed once.
  fba::animate(rig_, faps, &f->face, &f->head_morphed);
  for (std::size_t fm = 0; fm < head_.body_mesh.size(); ++fm) {
    auto& dst = f->morphed[static_cast<std::size_t>(head_.body_mesh[fm])];
    const auto& src = f->head_morphed[fm];
    const auto& map = head_.body_vertex[fm];
    for (std::size_t v = 0; v < map.size(); ++v) dst[map[v]] = src[v];
  }
  // Skeleton, with the FAP head rotation on skullbase unless the BAPs turn the head.
  f->head_from_faps = skullbase_ >= 0 && !any_set(baps, head_baps_);
  f->fap_head = f->head_from_faps ? f->face.pose.joints[kJointHead].rotation : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  body_rig_.pose(baps, &f->body, f->head_from_faps ? skullbase_ : -1, f->fap_head);
  const std::size_t nj = body_->joints.size();
  std::copy(f->body.skinning.begin(), f->body.skinning.end(), f->skinning.begin());
  for (std::size_t k = 0; k < face_joints_.size(); ++k) {
    const BodyFaceJoint& fj = face_joints_[k];
    const JointPose& jp = f->face.pose.joints[static_cast<std::size_t>(fj.rig_joint)];
    const glm::mat4 local = glm::translate(glm::mat4(1.0f), fj.pivot + jp.translation) * glm::mat4_cast(jp.rotation) *
                            glm::translate(glm::mat4(1.0f), -fj.pivot);
    f->skinning[nj + k] = f->body.skinning[static_cast<std::size_t>(fj.parent)] * local;
  }
  // Skin.
  for (std::size_t m = 0; m < f->morphed.size(); ++m) linear_blend_skin(f->morphed[m], skin_[m], f->skinning, &f->positions[m]);
}

}  // namespace fba
