#include "fba/muscles/skin_plane.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fba {

std::vector<glm::dvec3> welded_area_normals(const Mesh& skin, const MeshTopology& topo) {
  std::vector<glm::dvec3> normal(topo.num_vertices, glm::dvec3(0.0));
  for (const glm::uvec3& t : skin.triangles) {
    const glm::dvec3 a(skin.positions[t.x]), b(skin.positions[t.y]), c(skin.positions[t.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);  // length 2 x area: area weighting
    for (std::uint32_t v : {t.x, t.y, t.z}) normal[topo.canon(v)] += n;
  }
  return normal;
}

// Based on: the mean of unit vertex normals (each the area-weighted normal of
// the triangles around the welded vertex), weighted by the field's delta
// length there, so that the skin the muscle moves most decides the plane
// whatever the triangles' sizes (weighting by triangle area let cgal-head's
// large cheek triangles tilt the plane up by 13°: 63 + corrector 0.44).
glm::dvec3 field_skin_normal(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                             const std::vector<glm::vec3>& deltas) {
  const std::vector<glm::dvec3> normal = welded_area_normals(skin, topo);
  glm::dvec3 sum(0.0);
  for (size_t i = 0; i < vertices.size() && i < deltas.size(); ++i) {
    const glm::dvec3 n = normal[topo.canon(vertices[i])];
    const double nl = glm::length(n);
    if (nl > 0.0) sum += glm::length(glm::dvec3(deltas[i])) * (n / nl);
  }
  const double l = glm::length(sum);
  return l > 0.0 ? sum / l : glm::dvec3(0.0);
}

// Based on: Rodrigues' rotation formula, v' = v cos t + (k x v) sin t +
// k (k . v)(1 - cos t), about the unit axis k = unit(v x normal): turning v
// about it by t > 0 moves it towards +normal, so a delta pointing into the
// skin (v . normal < 0) turns by +t, one pointing out of it by -t.
void turn_field_into_plane(const glm::dvec3& normal, double max_angle, std::vector<glm::vec3>* deltas) {
  const double nl = glm::length(normal);
  if (!(nl > 0.0) || !(max_angle > 0.0)) return;
  const glm::dvec3 n = normal / nl;
  for (glm::vec3& d : *deltas) {
    const glm::dvec3 v(d);
    const double vl = glm::length(v);
    const glm::dvec3 axis = glm::cross(v, n);
    const double al = glm::length(axis);
    if (!(vl > 0.0) || !(al > 1e-9 * vl)) continue;
    const glm::dvec3 k = axis / al;
    const double out_of_plane = std::asin(std::clamp(glm::dot(v, n) / vl, -1.0, 1.0));
    const double t = -std::copysign(std::min(std::abs(out_of_plane), max_angle), out_of_plane);
    const double c = std::cos(t), s = std::sin(t);
    d = glm::vec3(v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c));
  }
}

}  // namespace fba
