// How a half of the orbicularis oculi closes its lid (docs/muscles.md): the lid margin slides
// across the eye to meet the other lid along its whole length, and the lid
// corners stay.
//
// Waters' sphincter pulls every vertex radially towards the epicentre EP
// (fba/muscles/sphincter_muscle.h). For a lid half that radial pull draws the
// lid's outer and inner ends towards the middle of the eye as much as it closes
// the middle, it pulls the lid's front and back skin (a lid with thickness:
// Song) to different depths, and its falloff cos(ρ·π/2) is smaller at the
// margin's ends than at its middle; so the lid rim folds long before the lids
// meet, and when the middles meet the ends are still apart (a slit of eyeball
// shows). Moving each vertex towards the eye line by its distance from it
// instead folds as soon as the upper lid passes the line (the skin above the
// margin overtakes it). On faces whose eye corners lie deep in the socket
// (Song: 8 units behind the lid margins) the ellipse's own axis u, towards the
// outer corner, also tilts in depth, so it is no eye line in the front view.
//
// Here the eye line is the line through the two corners in the front view
// (x, y), s in [−1, 1] along it (corner to corner), y the height across it
// towards the lid (front view, perpendicular to the line):
//  - the margin is modelled as the parabola y = h(s) = H·(1 − s²) through the
//    corners and the lid FP (3.1..3.4);
//  - every vertex of the half with y > 0 moves across the eye, towards the
//    other lid, by g·min(y, h(s)): above the margin g is Waters' falloff
//    normalised to the margin point below the vertex, g = min(1, cos(ρ·π/2) /
//    cos(ρm·π/2)) (ρ, ρm: elliptic radii of the vertex and of that margin
//    point), which falls to 0 at the ellipsoid's rim; on and below the modelled
//    margin (the lid's rim, its thickness, a margin lower than the parabola
//    near a corner) g = 1 and the vertex moves by its own height y. So a
//    contraction that moves the lid FP by k·h(s_FP) moves every margin point
//    by k·h(s): when both lids' FPs meet, their margins meet along their length
//    (both parabolas vanish at the same corners); the skin above the margin
//    never overtakes it (g <= 1); nothing crosses the eye line before the FP
//    reaches it (k <= 1: min(y, h) never exceeds y), so the triangles at the
//    corners (h = 0, they stay) do not fold;
//  - a vertex on the other side of the eye line (y <= 0, beside a corner)
//    does not move; one nearer the other lid than EP is (beside a corner that
//    lies below EP's level: Song's inner corners) is also drawn along the eye
//    line towards EP, by the least share (<= 1) of its motion that makes the
//    pull point towards EP, so the pull never points away from the eye's
//    centre (the sphincter's direction rule).
#pragma once

#include <glm/vec3.hpp>

#include "fba/muscles/sphincter_muscle.h"

namespace fba {

// The eye opening of one lid, front view (model units).
struct EyelidMargin {
  glm::dvec3 centre{0.0};  // midpoint of the corners (z: theirs)
  glm::dvec3 along{1, 0, 0};   // unit, z = 0: from the corner at s = −1 to the one at s = +1
  glm::dvec3 across{0, 1, 0};  // unit, z = 0, perpendicular to along: towards this lid
  double half_width = 0.0;     // half the corners' distance in the front view (> 0 when valid)
  double height = 0.0;         // H: the parabola's height at s = 0 (> 0 when valid)
};

// The margin through the corners `corner_a`, `corner_b` and the lid FP
// `lid_fp` (front view). Invalid (half_width or height 0) when the corners
// coincide in the front view or the FP does not lie between them, off the line.
EyelidMargin make_eyelid_margin(const glm::dvec3& corner_a, const glm::dvec3& corner_b, const glm::dvec3& lid_fp);

// Displacement of neutral p per unit contraction of a lid half with zone
// ellipsoid `m` and margin `margin`: g·min(y, h(s))·(−across + λ·along) as
// above for ρ < 1 and y > 0, else zero (and zero for an invalid margin). Its
// component towards EP is positive for every moved vertex. The lid FP moves by h(s_FP) per unit.
glm::dvec3 lid_closing_displacement(const SphincterMuscle& m, const EyelidMargin& margin, const glm::dvec3& p);

}  // namespace fba
