// The brow zone: the skin the brow muscles (ZoneCut::kAboveEyes: frontalis,
// corrugator) may move, and how their fields meet the upper lids.
//
// The face regions (fba/face/face_regions.h) label as upper lid a band above
// the eye line as wide as the eye and as high as 1.1 times its fold FP
// (3.13/3.14): beside the eye corners and above the fold that band takes skin
// that belongs to the brow (Song's inner brow 4.1 sits 2 units above the band,
// 4 above its lid's fold line). The lid itself is the skin between the lid
// margin and the fold line through the eye corners and the fold FP, modelled
// like the margin (fba/muscles/eyelid_closure.h) as a parabola in the front
// view: it contains the recognition harness's lid polygon, whose top edges
// are the straight lines corner - fold FP (tests/support/muscle_recognition.cpp),
// and stays above the margin near the corners, where those lines cut it: a
// brow raised by frontalis stretches the skin between the brow and that line,
// the lid below it and the eye opening stay.
#pragma once

#include <vector>

#include "fba/face/face.h"
#include "fba/face/face_regions.h"
#include "fba/face/mesh_topology.h"

namespace fba {

// Per skin vertex, 1 when the vertex carries an upper-lid label but lies
// outside that lid proper: beyond its eye's corners along the corner line, or
// above the fold parabola, in the front view (x, y), through the outer corner,
// the fold FP and the inner corner (3.7, 3.13, 3.11 left; 3.12, 3.14, 3.8
// right). The
// fold FP is lowered to at most kLidBrowShare (0.7) of the way from the lid
// line ½(3.1 + 3.3) up to the brow's middle FP 4.3/4.4 (placed FPs can put the
// fold on the brow). An eye without its corners, lid or fold FPs adds nothing
// (its lid band stays the brow muscles' cut). Size: skin.positions.size().
std::vector<char> brow_skin_in_lid_band(const Face& face, const Mesh& skin, const FaceRegions& regions);


// Per skin vertex, 1 when it lies on or above the brow line in the front view:
// the polyline through the brow FPs 4.6, 4.4, 4.2, 4.1, 4.3, 4.5 (x
// ascending; beyond its ends, the end FP's height). Empty when a brow FP is
// missing.
std::vector<char> above_brow_line(const Face& face, const Mesh& skin);

// Ramps a brow muscle's field between the lid and the brow: every zone vertex's
// delta is scaled by s = g_cut / (g_cut + g_brow), g_cut the shortest edge path
// through the zone from `cut` (the lid skin below its fold line), g_brow from
// the zone's vertices above the brow line (s = 1 there, and where no path from
// the cut arrives). So the brow and the skin above it move fully, the skin
// between the brow and the lid's fold line stretches evenly (linearly: the
// least stretch a ramp over that gap can have; skin pulled away from the cut
// cannot fold), and the lid does not move.
void ramp_field_to_brow(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                        const std::vector<std::uint32_t>& cut, const std::vector<char>& above_brow,
                        std::vector<glm::vec3>* deltas);


// The share of a brow section a frontalis part raises, at front-view x: the
// parts (inner, major, outer) split the brow at its FPs like hat functions,
// so that contracted together they raise it evenly, and each raises its own
// FP alone (FAPs 31..36 are independent: sadness raises the inner brows and
// lowers the outer ones). The section is centred on the brow FP of the
// insertion's side nearest the insertion in x; the weight is 1 there, falls
// linearly (the least stretch) to 0 at the neighbouring brow FP(s) and stays 1
// lateral of the brow's outer end (4.5/4.6). The inner FP's medial neighbour is
// the other side's inner FP (4.2 for 4.1): the two inner parts share the
// glabella, half each on the midline (with weight 1 medial of 4.1 both moved it
// fully, the glabella rose twice as far as the brows with 31 and 32 together,
// and cgal-head's inner brow FP got only 52% of the field's peak, which sat on
// the midline). Returns an empty vector (no weighting) when a brow FP is
// missing. Size: skin.positions.size().
std::vector<double> brow_section_weights(const Face& face, const Mesh& skin, const glm::dvec3& insertion);


// Turns a brow field's deltas into the skin's tangent plane (the normal of
// the skin's triangles whose centroids lie within `radius`, model units, of
// the vertex, area-weighted; radius <= 0: the vertex's incident triangles),
// by at most 20° (so the pull stays within that angle of Waters' direction),
// keeping their lengths: the scalp slides over the skull, so the forehead and
// brows move along the surface rather than along Waters' chord to the
// attachment, which points into the head on a sloping forehead (MediaPipe
// 4.3: cos 0.82 with FAP 33's axis, the rest left to corrector deformers) and
// out of it past the attachment. The ball keeps the turn from following single
// facets: with the incident triangles alone, neighbouring deltas on a
// subdivided brow ridge turned apart and stretched the skin by 0.9 at a tenth
// of the range (MediaPipe's >4000-vertex variants).
void slide_field_on_skin(const Mesh& skin, const MeshTopology& topo, const std::vector<std::uint32_t>& vertices,
                         double radius, std::vector<glm::vec3>* deltas);

}  // namespace fba
