// Based on: the view boxes described in body_view.h (heights from the body's joints).
#include "player/render/body_view.h"

#include <algorithm>
#include <limits>

#include <glm/common.hpp>

namespace fba::player {

std::optional<BodyView> parse_body_view(std::string_view text) {
  if (text == "body") return BodyView::kBody;
  if (text == "upper") return BodyView::kUpper;
  if (text == "face") return BodyView::kFace;
  return std::nullopt;
}

Status frame_body_view(const Body& body, BodyView view, CameraOptions* options) {
  float y_min = -std::numeric_limits<float>::max(), x_half = std::numeric_limits<float>::max();
  const int root = body.find_joint("HumanoidRoot");
  const int skull = body.find_joint("skullbase");
  if (view == BodyView::kUpper)
    y_min = (root >= 0 ? body.joints[static_cast<std::size_t>(root)].centre.y : body.joints[0].centre.y) - 0.20f;
  if (view == BodyView::kFace) {
    if (skull < 0) return Status::error(Errc::kInvalidMesh, "body '" + body.name + "' has no skullbase joint for --view face");
    y_min = body.joints[static_cast<std::size_t>(skull)].centre.y - 0.04f;
    x_half = 0.12f;
  }
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& m : body.meshes.meshes)
    for (const auto& p : m.positions)
      if (p.y >= y_min && std::abs(p.x) <= x_half) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
  if (lo.x > hi.x) return Status::error(Errc::kInvalidMesh, "body '" + body.name + "': the view selects no vertex");
  options->frame_box = true;
  options->box_lo = lo;
  options->box_hi = hi;
  options->margin = view == BodyView::kBody ? 1.1 : 1.2;
  return Status::success();
}

}  // namespace fba::player
