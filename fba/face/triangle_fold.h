// The geometry of the fold test (fba/rig/fold_test.h): which triangles are
// tested, and when a linearly moved triangle first folds. No rig here, so the
// muscle layer (field shaping) uses the same definition as the rig.
//
// A triangle (a, b, c) folds when its normal (b − a) × (c − a) has turned by
// more than 90 degrees from its reference normal n0: n0 · n < 0.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

namespace fba {

// Share of the median edge length under which a triangle is too small to test.
constexpr double kFoldMinEdgeShare = 0.1;

// kFoldMinEdgeShare x the median edge length of the triangles (model units): a
// triangle whose longest edge is shorter is not checked for folds. Allocates.
double fold_min_edge(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles);

// Whether the fold test applies to triangle t at rest (indices in range,
// non-degenerate, longest edge >= min_edge; min_edge 0: every non-degenerate one).
bool fold_checked(const std::vector<glm::vec3>& positions, const glm::uvec3& t, double min_edge);

// Whether a triangle with posed corners a, b, c has folded against the
// reference normal n0 (any length): n0 · ((b − a) × (c − a)) < 0, in float.
bool triangle_folds(const glm::vec3& n0, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// The first fold of a triangle moved linearly by a weight s >= 0: rest edges
// e1, e2 (n0 = e1 × e2) and edge displacements per unit weight h1, h2, so the
// normal is n(s) = (e1 + s·h1) × (e2 + s·h2) and n0 · n(s) = c0 + c1·s + c2·s²
// (c0 = |n0|²). Returns the smallest s > 0 at which that turns negative (the
// exact root), +inf when it never does or the triangle is degenerate (c0 = 0).
double first_fold_weight(const glm::dvec3& e1, const glm::dvec3& e2, const glm::dvec3& h1, const glm::dvec3& h2);

}  // namespace fba
