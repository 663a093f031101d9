#include "fba/face/triangle_fold.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace fba {

double fold_min_edge(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles) {
  std::vector<float> edges;
  edges.reserve(3 * triangles.size());
  const size_t n = positions.size();
  for (const glm::uvec3& t : triangles) {
    if (t.x >= n || t.y >= n || t.z >= n) continue;
    edges.push_back(glm::length(positions[t.y] - positions[t.x]));
    edges.push_back(glm::length(positions[t.z] - positions[t.y]));
    edges.push_back(glm::length(positions[t.x] - positions[t.z]));
  }
  if (edges.empty()) return 0.0;
  std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
  return kFoldMinEdgeShare * edges[edges.size() / 2];
}

bool fold_checked(const std::vector<glm::vec3>& p, const glm::uvec3& t, double min_edge) {
  const size_t n = p.size();
  if (t.x >= n || t.y >= n || t.z >= n) return false;
  const glm::vec3 n0 = glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]);
  if (!(glm::dot(n0, n0) > 0.0f)) return false;
  const double longest = std::max({glm::length(p[t.y] - p[t.x]), glm::length(p[t.z] - p[t.y]), glm::length(p[t.x] - p[t.z])});
  return longest >= min_edge;
}

bool triangle_folds(const glm::vec3& n0, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  return glm::dot(n0, glm::cross(b - a, c - a)) < 0.0f;
}

// Based on: n(s) = (e1 + s·h1) × (e2 + s·h2) is quadratic in s; with f(0) = c0 > 0
// the first fold is the smallest positive root of c0 + c1·s + c2·s².
double first_fold_weight(const glm::dvec3& e1, const glm::dvec3& e2, const glm::dvec3& h1, const glm::dvec3& h2) {
  const double kNever = std::numeric_limits<double>::infinity();
  const glm::dvec3 n0 = glm::cross(e1, e2);
  const double c0 = glm::dot(n0, n0), c1 = glm::dot(n0, glm::cross(e1, h2) + glm::cross(h1, e2)),
               c2 = glm::dot(n0, glm::cross(h1, h2));
  if (!(c0 > 0.0)) return kNever;
  double a = kNever;
  if (std::abs(c2) <= 1e-12 * c0) {
    if (c1 < 0.0) a = -c0 / c1;
  } else {
    const double disc = c1 * c1 - 4.0 * c0 * c2;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      const double r1 = (-c1 - sq) / (2.0 * c2), r2 = (-c1 + sq) / (2.0 * c2);
      // c2 > 0: negative between the roots (both of one sign, f(0) = c0 > 0);
      // c2 < 0: negative outside them, 0 lies between.
      if (c2 > 0.0) {
        if (std::min(r1, r2) > 0.0) a = std::min(r1, r2);
      } else {
        a = std::max(r1, r2);
      }
    } else if (c2 < 0.0) {
      a = 0.0;  // cannot happen with c0 > 0; be safe
    }
  }
  return a > 0.0 ? a : kNever;
}

}  // namespace fba
