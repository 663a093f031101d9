// Based on: the checks listed in body_check.h (issue 17's conform requirements).
#include "player/playback/body_check.h"

#include <cmath>

#include <glm/common.hpp>

#include "player/playback/playback.h"

namespace fba::player {

BodyCheck check_body_stream(const std::string& stream, const BodyRig& rig, double bound) {
  BodyCheck out;
  const Body& body = rig.body();
  for (std::size_t m = 0; m < body.skin.size(); ++m)
    for (std::size_t v = 0; v < body.skin[m].weights.size(); ++v) {
      const glm::vec4& w = body.skin[m].weights[v];
      if (std::abs(w.x + w.y + w.z + w.w - 1.0f) > 1e-4f) {
        out.checked = true;
        out.message = "body mesh '" + body.meshes.meshes[m].name + "' vertex " + std::to_string(v) + ": skin weights do not sum to 1";
        return out;
      }
    }
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& m : body.meshes.meshes)
    for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  Playback pb;
  if (Status s = pb.open(stream); !s.ok()) {
    out.message = s.message;
    return out;
  }
  if (!pb.has_bap()) return out;
  out.checked = true;
  BodyPose pose;
  BodyPositions pos;
  FapValues fv;
  std::int64_t n = 0;
  while (pb.next(&fv, &n)) {
    rig.pose(pb.bap_values(), &pose);
    rig.skin(pose, &pos);
    for (std::size_t m = 0; m < pos.size(); ++m)
      for (std::size_t v = 0; v < pos[m].size(); ++v) {
        const glm::vec3 p = pos[m][v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          out.message = "body frame " + std::to_string(n) + ": mesh '" + body.meshes.meshes[m].name + "' vertex " + std::to_string(v) + " is not finite";
          return out;
        }
        const glm::vec3 outside = glm::max(glm::max(lo - p, p - hi), glm::vec3(0.0f));
        const double d = glm::length(outside);
        out.max_excursion = std::max(out.max_excursion, d);
        if (d > bound) {
          out.message = "body frame " + std::to_string(n) + ": mesh '" + body.meshes.meshes[m].name + "' vertex " + std::to_string(v) +
                        " is " + std::to_string(d) + " m outside the neutral body's box";
          return out;
        }
      }
    ++out.frames;
  }
  if (!pb.status().ok()) {
    out.message = pb.status().message;
    return out;
  }
  out.ok = true;
  out.message = "ok";
  return out;
}

}  // namespace fba::player
