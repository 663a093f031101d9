// Geometry-based placement of missing MPEG-4 feature points on a face in the
// MPEG-4 frame (+X left, +Y up, +Z front).
//
// The pieces are reusable on their own (midline, openings, loop extremes,
// front projection, profile search); place_missing_fps() chains them. Points
// the face already declares are never moved; every placed point records the
// rule that placed it (PlacementReport), e.g. "max x of the left eye loop".
//
// Rules (skin mesh; W = eye width |3.7 - 3.11|, x0 = midline):
//  - openings: boundary loops of the skin (mesh_topology). Mouth = the
//    midline loop (centroid within 10% of the face width from x0) with the
//    highest centroid z, not the mesh's longest loop (the neck or mask border);
//    eyes = the best mirrored pair of off-midline loops above it.
//  - eye corners 3.7/3.11, 3.8/3.12 = x extremes of the eye loops; eyelids
//    3.1..3.4 = loop vertices of the upper/lower chain nearest the corners'
//    mid x; 3.9/3.10 (lower outer lid) and 3.13/3.14 (upper outer lid) =
//    front projection 0.3 W below / above them, 3.13/3.14 at most 60% of the
//    way up to the brow 4.3/4.4 and never on the brow's vertex; pupils 3.5/3.6 = front-most
//    vertex of the eyeball mesh, else the eye loop centroid (explicit point).
//  - inner lip 2.2..2.9 = mouth loop: corners 2.4/2.5 = x extremes, 2.2/2.3 =
//    upper/lower chain vertex nearest x0, 2.6..2.9 = chain vertex nearest the
//    mid x. Without a mouth loop: the stomion (deepest midline-profile point
//    between the two lip bulges) is 2.2 = 2.3, corners at x0 +- 0.4 ES0
//    (mouth width ~0.8 x pupil distance), 2.6..2.9 at their mid x.
//  - nose tip 9.3 = front-most midline vertex between eyes and mouth;
//    9.15 = where the midline profile below 9.3 turns from the columella
//    (|dz/dy| > 1) to the lip (else the deepest profile point above 8.1);
//    alae 9.1/9.2 at the inner eye corners' x (nose width ~ intercanthal
//    width), halfway between 9.3 and 9.15 in y; 9.4/9.5 at 60% of that x at
//    9.15's height; nose-bone edges 9.6/9.7 at half the intercanthal x at the
//    inner corners' height.
//  - outer lip: 8.1 = front-most midline vertex between 2.2 and 9.15; 8.2 =
//    midline projection 1.2 x (8.1.y - 2.2.y) below 2.3; corners 8.3/8.4 =
//    projection 4% of the inner mouth width outside 2.4/2.5; 8.5..8.8 = the
//    outer chord midpoints displaced like the inner contour; Cupid's bow
//    8.9/8.10 at x0 -+ 20% of the half mouth width at 8.1's height.
//  - chin: 2.1 = support point of the midline vertices below the mouth in
//    direction (0, -1, 1); 2.10 = front-most midline vertex between 8.2 and
//    2.1 (lower half); 2.11/2.12 at half the mouth half-width, halfway
//    between 2.10 and 2.1; jaw corners 2.13/2.14 = lateral-most vertex behind
//    the eye corners in the slice at 2.1 + 30% of (9.15 - 2.1).
//  - ears 10.7/10.8 (lobe contact) = lateral-most vertex behind the outer eye
//    corners (z < 3.7.z - 0.3 ES0) in the slice halfway between 9.15 and 9.3
//    in y (the mesh border on a face mask).
//  - eyebrows 4.1..4.6: a local maximum of z (the brow ridge) scanning up
//    from 0.25 W to 1.2 W above the eye, at the inner corner x, the mid x
//    (4.1..4.4: the highest maximum, not a lid-fold bump) and the outer
//    corner + 0.15 W (4.5/4.6: the first maximum, the brow's low tail);
//    fallback 0.55 W above the eye.
//  - cheeks 5.1/5.2 at the pupil x, 40% of the way from the lip corner's
//    height to 9.15 (Song's Xface FDP: 41%); cheekbones 5.3/5.4 at pupil x + 0.1 ES0, at 9.3's height.
//  - hairline 11.1 by the rule of facial thirds (hairline - glabella =
//    glabella - subnasale, glabella = midpoint of 4.1/4.2), clamped to the
//    top of the mesh; 11.2/11.3 at 4.6/4.5 x, 15% of the forehead lower.
//  - 7.1 (top of the spine, head pivot): explicit point at x0, the mean of
//    10.7/10.8 in z, 0.3 ENS0 below them.
// "Front projection" of (x, y): the skin vertex of largest z among those
// within r = 1.5% of the face width in the XY plane (r doubled up to 3 times,
// then the nearest in XY), always among vertices at most 20% of the mesh width
// behind the front-most surface at (x, y) (so a sparse head's back vertices
// never win). Surface points always bind to a skin vertex.
//
// Based on: the FP definitions (shared/spec §3), the paper's use of boundary
// loops for openings (§4.3.1), and textbook facial proportions (neoclassical
// canons: facial thirds, nose width = intercanthal width).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/face/mesh_topology.h"
#include "fba/standard/status.h"

namespace fba {

// x of the face's symmetry plane: the mean midpoint of declared left/right FP
// pairs, else the centre of the skin's bounding box in x.
double midline_x(const Face& face);

struct FaceOpenings {
  int mouth = -1;  // index into MeshTopology::boundary_loops, -1 if none
  int eye_left = -1;
  int eye_right = -1;
};

// Classifies the skin's boundary loops (rules in the header comment).
FaceOpenings find_openings(const Mesh& skin, const MeshTopology& topo, double x0);

// A boundary loop split at its x extremes into an upper and a lower chain
// (both run from the min-x vertex to the max-x vertex, inclusive).
struct LoopChains {
  std::uint32_t min_x = 0, max_x = 0;  // canonical vertex ids
  std::vector<std::uint32_t> upper, lower;
};
LoopChains split_loop(const Mesh& mesh, const BoundaryLoop& loop);

// Vertex of `chain` whose x is nearest to `x`.
std::uint32_t nearest_in_x(const Mesh& mesh, const std::vector<std::uint32_t>& chain, double x);

// Front projection of (x, y) onto the mesh (see above). -1 for an empty mesh.
int project_front(const Mesh& mesh, glm::vec2 xy, float radius);

// Removes the triangles whose three vertices all lie in one of `contours`
// (vertex lists), opening eyes and mouth closed by triangles spanning them.
// Returns the number of triangles removed. Indices out of range are ignored.
size_t cut_openings(Mesh* mesh, const std::vector<std::vector<std::uint32_t>>& contours);

struct PlacedFp {
  FpId id;
  std::string rule;  // how it was placed
};

struct PlacementReport {
  std::vector<PlacedFp> placed;
  std::vector<std::string> notes;  // e.g. "no mouth opening: inner lip from the profile"
};

// The FPs the sample faces must declare: FAPU, the paper's muscles (Tables 1,
// 2), the jaw (2.1, 2.3, 2.10-2.14, 8.x, 10.7, 10.8) and the head pivot 7.1.
const std::vector<FpId>& required_sample_fps();

// Places every missing FP of required_sample_fps() (and 3.13/3.14, 9.4/9.5)
// that the rules above can place. Errors: kInvalidMesh when the face has no
// skin mesh or it has no vertices; kMissingFeaturePoint when no eye pair can
// be found (neither declared 3.7/3.11/3.8/3.12 nor two eye loops), naming the points.
Status place_missing_fps(Face* face, PlacementReport* report);

}  // namespace fba
