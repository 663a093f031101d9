// Based on: shared/spec/mpeg4-bap.md §2 (H-Anim hierarchy; a reduced LOA hangs a
// joint on its nearest present ancestor, so a body parent must be an H-Anim
// ancestor).
#include "fba/body/body.h"

#include <cmath>

#include "fba/body/hanim.h"
#include "fba/standard/fap_frame.h"

namespace fba {

int Body::find_joint(const std::string& n) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

Status check_body(Body* body) {
  auto bad = [&](const std::string& what) {
    return Status::error(Errc::kInvalidMesh, "body '" + body->name + "': " + what);
  };
  if (body->joints.empty()) return bad("no joints");
  if (body->joints.size() > kNumHanimJoints) return bad("more joints than H-Anim has");
  std::array<bool, kNumHanimJoints> seen{};
  int roots = 0;
  for (std::size_t i = 0; i < body->joints.size(); ++i) {
    BodyJoint& j = body->joints[i];
    j.hanim = find_hanim_joint(j.name);
    if (j.hanim < 0) return bad("joint '" + j.name + "' is not an H-Anim joint");
    if (seen[static_cast<std::size_t>(j.hanim)]) return bad("joint '" + j.name + "' twice");
    seen[static_cast<std::size_t>(j.hanim)] = true;
    if (!std::isfinite(j.centre.x) || !std::isfinite(j.centre.y) || !std::isfinite(j.centre.z))
      return bad("joint '" + j.name + "' has a non-finite centre");
    if (j.parent < 0) {
      ++roots;
      continue;
    }
    if (j.parent >= static_cast<int>(i)) return bad("joint '" + j.name + "' comes before its parent");
    const int ph = body->joints[static_cast<std::size_t>(j.parent)].hanim;
    if (!hanim_is_ancestor(ph, j.hanim) || ph == j.hanim)
      return bad("joint '" + j.name + "': parent '" + body->joints[static_cast<std::size_t>(j.parent)].name +
                 "' is not an H-Anim ancestor of it");
  }
  if (roots != 1) return bad("the skeleton must have exactly one root");
  std::array<bool, kNumBaps + 1> mapped{};
  for (const BodyExtensionBap& e : body->extension_baps) {
    const std::string what = "extension BAP " + std::to_string(e.bap);
    if (e.bap <= kNumBapsV31 || e.bap > kNumBaps) return bad(what + ": not an extension BAP (187..296)");
    if (mapped[static_cast<std::size_t>(e.bap)]) return bad(what + " given twice");
    mapped[static_cast<std::size_t>(e.bap)] = true;
    if (e.joint < 0 || e.joint >= static_cast<int>(body->joints.size())) return bad(what + ": joint index out of range");
    const float len = std::sqrt(e.axis.x * e.axis.x + e.axis.y * e.axis.y + e.axis.z * e.axis.z);
    if (!std::isfinite(len) || std::abs(len - 1.0f) > 1e-3f) return bad(what + ": the axis is not a unit vector");
  }
  if (body->skin.size() != body->meshes.meshes.size()) return bad("skin weights: one set per mesh needed");
  for (std::size_t m = 0; m < body->skin.size(); ++m) {
    const Mesh& mesh = body->meshes.meshes[m];
    const SkinWeights& s = body->skin[m];
    const std::string where = "mesh '" + mesh.name + "'";
    if (s.joints.size() != mesh.positions.size() || s.weights.size() != mesh.positions.size())
      return bad(where + ": one skin weight entry per vertex needed");
    for (std::size_t v = 0; v < s.joints.size(); ++v) {
      const glm::vec3& p = mesh.positions[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return bad(where + ": vertex " + std::to_string(v) + " is not finite");
      float sum = 0.0f;
      for (int k = 0; k < kMaxInfluences; ++k) {
        const float w = s.weights[v][k];
        if (!std::isfinite(w) || w < 0.0f) return bad(where + ": vertex " + std::to_string(v) + ": bad weight");
        if (s.joints[v][static_cast<std::size_t>(k)] >= body->joints.size())
          return bad(where + ": vertex " + std::to_string(v) + ": joint index out of range");
        sum += w;
      }
      if (std::abs(sum - 1.0f) > 1e-3f)
        return bad(where + ": vertex " + std::to_string(v) + ": weights sum to " + std::to_string(sum));
    }
  }
  return Status::success();
}

}  // namespace fba
