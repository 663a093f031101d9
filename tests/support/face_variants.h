// Face variants: new test faces made from a sample face, for the muscle
// recognition evaluation (issue 5, like the paper's Fig. 10/11 but stricter).
//
// Two independent operations, composed by make_face_variants():
//   - a smooth random non-rigid shape change (deform_face): a random per-axis
//     scale plus a sum of Gaussian displacement bumps, applied to every mesh and
//     every feature point. Skin meshes bend with the field; rigid parts (eyes,
//     teeth, tongue, kOther meshes) move rigidly with the field at their centroid
//     (an eyeball must stay a sphere). The bumps are small against their width,
//     so the map stays orientation-preserving (|J - I| < 1): no triangle flips.
//   - remeshing of the skin meshes (MeshRole::kSkin) into a vertex class:
//     decimation by half-edge collapse (least quadric error first, so the dense
//     detail of lips, nose and eyes is kept and flat cheeks go first;
//     feature-point vertices, UV-seam vertices and the shape of mouth/eye
//     openings are kept; no collapse that flips or degenerates a triangle or
//     breaks manifoldness) and 1-to-4 midpoint subdivision (old vertices kept in
//     place and first, so FP vertex indices survive; the surface is unchanged,
//     so seams and openings stay closed and no ripple is added).
// Feature points are carried: an FP on a skin vertex keeps pointing at that
// (possibly renumbered) vertex; FPs on other meshes or at explicit positions
// keep their reference and get the deformed position. Mesh roles, names,
// colours and textures are copied unchanged.
//
// Based on: Garland & Heckbert 1997 (quadric error metrics; here for
// half-edge collapses, cost = vᵀ(Q_u + Q_v)v at the kept vertex v) with the
// link condition of Dey et al. (manifold-preserving collapse); linear 1-to-4
// subdivision.
//
// Units: model units (the face's own); amplitudes are relative to the skin's
// bounding-box diagonal. Everything is deterministic for a given seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/rig/fold_test.h"
#include "fba/standard/status.h"

namespace fba {

// Vertex classes of the evaluation (by total skin vertex count).
enum class VertexClass : std::uint8_t { kUnder1000, k1000To4000, kOver4000 };
constexpr int kNumVertexClasses = 3;

VertexClass vertex_class_of(int skin_vertices);
const char* to_string(VertexClass c);  // "<1000", "1000-4000", ">4000"

// Total vertex count of the face's kSkin meshes.
int skin_vertex_count(const Face& face);

struct ShapeChangeOptions {
  double scale_range = 0.08;   // each axis scaled by 1 + U(-r, r)
  int bumps = 6;               // number of Gaussian bumps
  double bump_width = 0.30;    // Gaussian sigma, fraction of the skin's bbox diagonal
  double bump_amplitude = 0.025;  // max bump displacement, fraction of the bbox diagonal
};

// Applies the seeded random shape change. Errors: kInvalidMesh when the face has
// no skin vertex. out may not alias in.
Status deform_face(const Face& in, std::uint64_t seed, const ShapeChangeOptions& options, Face* out);

// Decimates the skin meshes until their total vertex count is <= target (or no
// valid collapse is left: then *reached = false). Unused vertices are removed.
Status decimate_skin(const Face& in, int target_vertices, Face* out, bool* reached = nullptr);

// One level of 1-to-4 subdivision of every skin mesh (vertices x ~4).
Status subdivide_skin(const Face& in, Face* out);

// Brings the face into the vertex class: decimates to ~70% of the class bound
// (<1000: 850 vertices) or subdivides until inside it. Errors: kInvalidMesh
// when the class cannot be reached (e.g. too many locked vertices to go under 1000).
Status remesh_to_class(const Face& in, VertexClass target, Face* out);

struct FaceVariant {
  std::string name;      // "<base>/<class>/<k> seed <s>"
  std::string base;      // the base face's name
  VertexClass vertex_class = VertexClass::k1000To4000;
  std::uint64_t seed = 0;  // seed of its shape change (0: the unchanged remeshed base)
  Face face;
};

// Variants of `base`: for each vertex class, the remeshed face unchanged plus
// `per_class - 1` shape changes seeded from `seed` (seed of variant k is
// seed * 1000 + class * 100 + k, recorded in FaceVariant::seed). Errors: those
// of remesh_to_class / deform_face, naming the base face.
Status make_face_variants(const Face& base, int per_class, std::uint64_t seed,
                          const ShapeChangeOptions& options, std::vector<FaceVariant>* out);

// count_flipped_triangles (the fold test between two meshes): fba/rig/fold_test.h.

}  // namespace fba
