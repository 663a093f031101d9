// The plane of the skin a muscle field moves, and a field turned into it.
//
// Waters' linear muscle pulls each vertex along the chord towards its
// attachment. Where the attachment lies deep under the skin it moves (the
// nose: levator labii superioris alaeque nasi attaches to the maxilla beside
// the nasal bridge, behind the ala and the tip it lifts), that chord points
// into the face, although the muscle lies in the skin over the bone and draws
// the skin along its surface. These functions turn the field's deltas towards
// one plane, the skin's mean plane under the field: neighbouring deltas,
// which point nearly the same way, turn nearly alike, so the field stays as
// smooth as Waters'. Turning each delta towards its own vertex's tangent
// plane (fba/muscles/brow_zone.h, the frontalis's slide) differs where the
// normals turn sharply (around the nostrils and at the lips) and stretched
// the skin below Song's nose 1.4 at a tenth of FAP 63's range.
// See docs/muscles.md "Levator labii superioris alaeque nasi".
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/face/mesh_topology.h"

namespace fba {

// Area-weighted normals of the welded vertices: per canonical vertex of `topo`,
// the sum of the cross products (b - a) x (c - a) of the skin's triangles
// around it, not normalised (zero on a vertex of no triangle). Size:
// topo.num_vertices. The vertex normal of this file and of brow_zone.h's slide.
std::vector<glm::dvec3> welded_area_normals(const Mesh& skin, const MeshTopology& topo);

// Unit normal of the skin under a field: the mean of the skin's unit vertex
// normals (area-weighted over the triangles around each welded vertex) at the
// field's vertices, weighted by the length of the field's delta there.
// `vertices` and `deltas` are parallel (a FieldPart's), indices into `skin`.
// Returns (0, 0, 0) when the field is empty or the weighted sum vanishes.
glm::dvec3 field_skin_normal(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                             const std::vector<glm::vec3>& deltas);

// Turns every delta towards the plane perpendicular to `normal` by its angle
// out of that plane, at most `max_angle` (radians, >= 0), keeping its length:
// the skin moves along its mean surface. A delta along the normal (no unique
// turn) or zero stays; nothing changes for a zero normal.
void turn_field_into_plane(const glm::dvec3& normal, double max_angle, std::vector<glm::vec3>* deltas);

}  // namespace fba
