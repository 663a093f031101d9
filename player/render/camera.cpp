// Based on: the standard look-at / perspective matrices (glm::lookAt,
// glm::perspective); the framing distance is the smallest distance at which
// every corner of the margin-scaled box projects inside the view frustum.
#include "player/render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace fba::player {
namespace {

bool finite(const glm::vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

Status frame_face(const fba::Face& face, const CameraOptions& options, int width, int height,
                  Camera* out) {
  if (width <= 0 || height <= 0)
    return Status::error(Errc::kInvalidArgument, "camera: image size must be positive");
  if (!(options.fov_y_deg > 0.0 && options.fov_y_deg < 120.0))
    return Status::error(Errc::kInvalidArgument, "camera: field of view must be in (0, 120) degrees");
  if (!(options.margin > 0.0 && options.margin < 100.0))
    return Status::error(Errc::kInvalidArgument, "camera: margin must be in (0, 100)");
  if (!std::isfinite(options.yaw_deg) || !std::isfinite(options.pitch_deg))
    return Status::error(Errc::kInvalidArgument, "camera: yaw and pitch must be finite");

  // Points to frame: the feature points, or every vertex when there are too few.
  std::vector<glm::vec3> points;
  if (options.frame_box) {
    if (!finite(options.box_lo) || !finite(options.box_hi))
      return Status::error(Errc::kInvalidArgument, "camera: the framing box must be finite");
    points = {options.box_lo, options.box_hi};
  }
  for (const auto& fp : face.fps)
    if (!options.frame_box && fp && finite(fp->position)) points.push_back(fp->position);
  if (!options.frame_box && points.size() < 3) {
    points.clear();
    for (const auto& m : face.meshes)
      for (const auto& p : m.positions)
        if (finite(p)) points.push_back(p);
  }
  if (points.empty()) return Status::error(Errc::kInvalidMesh, "camera: the face has no vertex to frame");

  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::vec3 centre = 0.5f * (lo + hi);
  glm::vec3 half = 0.5f * (hi - lo) * static_cast<float>(options.margin);
  // A flat or degenerate box still needs a size: use its largest extent.
  const float largest = std::max({half.x, half.y, half.z, 1e-6f});
  half = glm::max(half, glm::vec3(largest * 0.05f));

  const double pitch = glm::radians(std::clamp(options.pitch_deg, -85.0, 85.0));
  const double yaw = glm::radians(options.yaw_deg);
  const glm::vec3 back(static_cast<float>(std::sin(yaw) * std::cos(pitch)),
                       static_cast<float>(std::sin(pitch)),
                       static_cast<float>(std::cos(yaw) * std::cos(pitch)));  // target -> eye
  const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
  const glm::vec3 up = glm::cross(back, right);

  const double aspect = static_cast<double>(width) / height;
  const double tan_y = std::tan(glm::radians(options.fov_y_deg) / 2.0);
  const double tan_x = tan_y * aspect;
  double distance = 0.0;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner(i & 1 ? half.x : -half.x, i & 2 ? half.y : -half.y,
                           i & 4 ? half.z : -half.z);
    const double x = glm::dot(corner, right), y = glm::dot(corner, up), z = glm::dot(corner, back);
    distance = std::max({distance, z + std::abs(x) / tan_x, z + std::abs(y) / tan_y});
  }

  // Depth range: everything of the face (hair, shoulders) must fit between near and far.
  double radius = 0.0;
  for (const auto& m : face.meshes)
    for (const auto& p : m.positions)
      if (finite(p)) radius = std::max(radius, static_cast<double>(glm::length(p - centre)));
  radius = std::max(radius, static_cast<double>(glm::length(half)));

  out->target = centre;
  out->eye = centre + back * static_cast<float>(distance);
  out->near_plane = static_cast<float>(std::max(distance - 1.05 * radius, distance * 0.02));
  out->far_plane = static_cast<float>(distance + 1.05 * radius);
  out->view = glm::lookAt(out->eye, out->target, up);
  out->projection = glm::perspective(static_cast<float>(glm::radians(options.fov_y_deg)),
                                     static_cast<float>(aspect), out->near_plane, out->far_plane);
  out->view_projection = out->projection * out->view;
  return Status::success();
}

}  // namespace fba::player
