// Influence zones: which skin vertices a muscle moves. The paper's geometric
// conditions (fba/muscles/linear_muscle.h, fba/muscles/sphincter_muscle.h) cut by the face's
// regions, so that a zone never crosses the mouth or an eye opening.
//
// Based on: Bouzid et al. §4.2 (distance ≤ Rf, cos β ≥ cos α; ellipsoid for
// sphincters), plus the cut the paper lacks (its stated failure on low-poly
// meshes, DESIGN.md prototype findings):
//  1. Regions (fba/face/face_regions.h) label the lips and lids.
//  2. Zone (compute_zone): vertices passing the muscle's conditions and its
//     ZoneCut, then only those connected to the muscle's seed vertex (nearest to
//     IP, or for a sphincter to its ring) by mesh edges whose two ends both pass.
//     Mesh connectivity thus removes islands (inner mouth, the other side of an
//     opening) that distance alone keeps.
//  3. Field shaping (build_rig): the field fades to 0 towards the vertices the
//     cut removed (fade_field_at_cuts: raised cosine over a geodesic band as wide
//     as twice what those vertices would move), and triangles that would
//     still fold at full contraction are relaxed (relax_field_folds).
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/face/face_regions.h"
#include "fba/standard/fapu.h"
#include "fba/muscles/linear_muscle.h"
#include "fba/face/mesh_topology.h"
#include "fba/muscles/muscle_table.h"
#include "fba/muscles/sphincter_muscle.h"

namespace fba {

// True when a vertex with region `r` may belong to a muscle with this cut and side.
bool region_allowed(ZoneCut cut, Side side, Region r);

// Zone of a linear muscle on the skin mesh: ascending vertex indices.
// `also_allowed` (per skin vertex, or null): vertices the muscle may move
// although their region label is not allowed for `cut` (the brow skin inside
// the upper-lid band, fba/muscles/brow_zone.h).
std::vector<std::uint32_t> compute_zone(const Mesh& skin, const MeshTopology& topo, const FaceRegions& regions,
                                        const LinearMuscle& m, ZoneCut cut, Side side,
                                        const std::vector<char>* also_allowed = nullptr);

// Zone of a sphincter (or one half) on the skin mesh: ascending vertex indices.
std::vector<std::uint32_t> compute_zone(const Mesh& skin, const MeshTopology& topo, const FaceRegions& regions,
                                        const SphincterMuscle& m, SphincterHalf half, ZoneCut cut, Side side);

// Flood fill: per canonical vertex id, 1 when it is reachable from a seed's
// canonical vertex through canonical vertices some `candidate` vertex (indexed
// by vertex) maps to; seeds that are no candidate reach nothing.
std::vector<char> connected_canonical(const MeshTopology& topo, const std::vector<char>& candidate,
                                      const std::vector<std::uint32_t>& seeds);

// Shortest paths along mesh edges (model units), per canonical vertex id, from
// `seeds` (distance 0) through the canonical vertices c with allowed[c] != 0
// (seeds need not be allowed); edges are walked only from vertices nearer than
// `max_distance`, so farther ones may stay infinite. Unreached: infinity.
std::vector<double> geodesic_distances(const Mesh& skin, const MeshTopology& topo, const std::vector<char>& allowed,
                                       const std::vector<std::uint32_t>& seeds, double max_distance);

// Fades a field towards its cuts: `cut` are the vertices the muscle's geometry
// reaches but its zone leaves out (a forbidden region, an unconnected island).
// Every zone vertex's delta is scaled by m = ½(1 − cos(π·min(g/width, 1))),
// g = the shortest path along mesh edges (model units) from the nearest cut
// vertex, so the skin stretches over `width` instead of shearing one ring of
// triangles. Vertices no path from a cut reaches keep their delta.
void fade_field_at_cuts(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                        const std::vector<std::uint32_t>& cut, double width, std::vector<glm::vec3>* deltas);

// Carries a field cut at the mouth across the commissure: a muscle that may not
// move `other` (the lip across the opening from its own side) keeps its full
// field on its own side up to the opening's edge, and where the lips join (the
// lip corners, the commissure band no lip label claims) the other lip follows
// with a raised-cosine ramp ½(1 + cos(π·min(g/width, 1))) of its analytic
// delta (`other_deltas` of `other_vertices`), g the shortest edge path from the
// field's vertices through `other`'s vertices, never along an edge joining the
// two lips (a closed mouth's seam, meant to stretch). So the lip corner moves
// fully with the corner muscles, the other lip is carried along near the corner
// only, and the ramp (slope ≤ π/(2·width)) compresses that lip by at most π/4
// of what the corner moves over width. Appends the reached vertices (delta 0
// beyond the ramp is left out) and keeps `vertices` ascending.
void carry_field_across_commissure(const Mesh& skin, const MeshTopology& topo, const FaceRegions& regions,
                                   Region other, const std::vector<std::uint32_t>& other_vertices,
                                   const std::vector<glm::vec3>& other_deltas, double width,
                                   std::vector<std::uint32_t>* vertices, std::vector<glm::vec3>* deltas);

// Relaxes a field (deltas of `vertices`, a zone) until no skin triangle folds
// at weights up to `max_weight`: a triangle folds at weight k when its normal
// turns by more than 90° (n0 · n(k) < 0, n(k) the normal of the triangle moved
// by k·delta; exact, n0 · n(k) is a quadratic in k). While some triangle folds
// at k <= max_weight, the field is scaled down around the folding triangles by
// a smooth dip (at most `max_iterations` passes): every zone vertex within the
// geodesic radius R of a folding triangle's vertex is scaled by
// 1 − 0.2·½(1 + cos(π·g/R)), g its edge-path distance (through the zone) to the
// nearest such vertex, R = twice the largest displacement of those vertices at
// max_weight. Directions are kept; the dip is too shallow for its slope to fold
// anything. `max_weight` is re-derived each pass as full_displacement / max
// |delta| (the weight whose largest displacement is `full_displacement`, model
// units) times `margin`. It stops before the peak falls below 30% of its start
// (the field is shaped, not wiped out). A triangle still folded by a single
// moving vertex (a zone of a few vertices on a coarse mesh, where scaling
// only raises the weight) then has that vertex's delta turned, its length
// kept, by at most 20° until it no longer folds (undone unless fewer
// triangles fold then). Returns the number of folding
// triangles left (0: fold-free). Vertices outside the zone never gain a delta;
// zero-area triangles are ignored.
int relax_field_folds(const MeshTopology& topo, const std::vector<glm::uvec3>& triangles,
                      const std::vector<glm::vec3>& neutral, const std::vector<std::uint32_t>& vertices,
                      double full_displacement, double margin, int max_iterations,
                      std::vector<glm::vec3>* deltas);

// The paper's conditions only (no region cut, no connectivity): for comparison
// and for the evaluation harness.
std::vector<std::uint32_t> paper_zone(const Mesh& skin, const LinearMuscle& m);
std::vector<std::uint32_t> paper_zone(const Mesh& skin, const SphincterMuscle& m);

}  // namespace fba
