// Based on: player/gltf/gltf_export.h (the morph-target plan and its weights)
// and fba/body/body_face_rig.h (merged skin, face joints under body joints).
#include "player/gltf/body_face_export.h"

#include <algorithm>
#include <numeric>

namespace fba::player {

Status body_face_gltf(const BodyFaceRig& rig, const ExportAnimation& keys, BodyFaceGltf* out) {
  const Rig& face = rig.face_rig();
  const BodyHead& head = rig.head();
  const std::size_t num_meshes = rig.body().meshes.meshes.size();
  for (const Pose& p : keys.poses)
    if (p.weights.size() != face.fields.size())
      return Status::error(Errc::kInvalidArgument, "body face export: a pose does not match the face rig");
  BodyFaceGltf g;
  for (const BodyFaceJoint& j : rig.face_joints()) g.joints.push_back({j.name, j.parent, j.pivot});
  g.skin = rig.skin();
  g.targets.assign(num_meshes, {});
  // Targets: per head mesh, planned on the face rig, carried to the body mesh's vertices.
  const auto plan = plan_morph_targets(face, keys.poses.empty() ? nullptr : &keys);
  std::vector<std::vector<const MorphTarget*>> planned(num_meshes);  // per body mesh, in target order
  for (std::size_t fm = 0; fm < plan.size(); ++fm) {
    const std::size_t bm = static_cast<std::size_t>(head.body_mesh[fm]);
    const auto& map = head.body_vertex[fm];
    for (const MorphTarget& t : plan[fm]) {
      const DisplacementField& field = face.fields[static_cast<std::size_t>(t.field)];
      for (const FieldPart& part : field.parts) {
        if (part.mesh != static_cast<int>(fm)) continue;
        std::vector<std::size_t> order(part.vertices.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return map[part.vertices[a]] < map[part.vertices[b]]; });
        BodyFaceGltf::Target bt;
        bt.name = t.name;
        bt.field = field.name;
        bt.scale = t.scale;
        for (std::size_t i : order) {
          bt.vertices.push_back(map[part.vertices[i]]);
          bt.deltas.push_back(glm::vec3(glm::dvec3(part.deltas[i]) * t.scale));
        }
        g.targets[bm].push_back(std::move(bt));
        planned[bm].push_back(&t);
        break;
      }
    }
  }
  // Keys.
  for (const Pose& p : keys.poses) {
    std::vector<std::vector<float>> w(num_meshes);
    for (std::size_t m = 0; m < num_meshes; ++m)
      for (const MorphTarget* t : planned[m]) w[m].push_back(target_weight(*t, p));
    g.weights.push_back(std::move(w));
    std::vector<glm::quat> r;
    std::vector<glm::vec3> t;
    for (const BodyFaceJoint& j : rig.face_joints()) {
      r.push_back(p.joints[static_cast<std::size_t>(j.rig_joint)].rotation);
      t.push_back(p.joints[static_cast<std::size_t>(j.rig_joint)].translation);
    }
    g.rotation.push_back(std::move(r));
    g.translation.push_back(std::move(t));
  }
  *out = std::move(g);
  return Status::success();
}

}  // namespace fba::player
