// Mouth cut: opens a mouth that is closed in the mesh (the upper and lower lip
// share the vertices of the mouth line, as on cgal-head), so that the jaw and
// the lip FAPs act on separate lips.
//
// Steps (open_closed_mouth):
//  1. Detection (mouth_closed_in_mesh): no short boundary loop (at most 3 mouth
//     widths long) passes within a quarter mouth width of the mouth centre
//     ½(2.2 + 2.3), as for the face regions' mouth loop (fba/muscles/influence_zone.h).
//     The lips then share the vertices of the mouth line (cgal-head: 2.2 = 2.3,
//     2.7 = 2.9) or are bridged by triangles.
//  2. The mouth line (find_mouth_line): a path of mesh edges from the left lip
//     corner (2.4, else 8.3; +X) to the right one (2.5, else 8.4) through the
//     inner-lip FPs shared by both lips (waypoints), each stretch a shortest
//     edge path (Dijkstra) whose edge cost grows with the distance from the FP
//     mouth line (the polyline through the corners and the midpoints of the
//     inner-lip FP pairs), restricted to the front of the face around the mouth.
//     Path vertices farther than kMouthLineTolerance × the mouth width from
//     the FP mouth line are then pulled vertically to that distance (a move
//     that would turn a triangle by more than 45° is halved, up to 3 times), so
//     the mesh's lip line and the FP lip line, which the face regions and the
//     evaluation use, agree (cgal-head: 14 vertices, at most 0.1 model units =
//     0.03 MW0; a structured mesh has no edge row exactly on the FP line, and
//     the zig-zag of the nearest path looked torn at the corners when opened).
//  3. The cut (cut_along_path): every path vertex except the two corners is
//     split; the triangles on the lower side of the path get the new vertices
//     (copies carry normals and UVs), so the mesh gets a mouth opening (a
//     boundary loop) between the corners.
//  4. The lower-lip FPs (2.3, 2.8, 2.9, 8.2, 8.7, 8.8) on path vertices are
//     moved to the lower side's vertices.
// Steps 2-4 apply when 2.2 and 2.3 share a vertex (the lips are welded along
// the mouth line). When they have vertices of their own, the lips are bridged
// by triangles across the mouth (MediaPipe's canonical mesh): those triangles
// (a vertex labelled upper lip and one lower lip by the face regions,
// fba/muscles/influence_zone.h) are removed instead. Such bridges are removed from an
// open mouth too: Song has a strip of 24 triangles joining its lips in front of
// the opening deeper in its mouth, which hung like fangs across the opened mouth.
//
// Width of the opening: zero to the eye, but not bit-identical. MeshTopology
// welds vertices with bit-identical positions (UV seams), which would close a
// cut of exactly zero width again; so the lower side is moved down by
// kMouthCutGap × the mouth width (1e-3: 0.05 mm on a 5 cm mouth), which every
// later stage (topology, remeshing, shape changes, glTF round trips) keeps apart.
//
// Units: model units. Everything is deterministic.
//
// Based on: Dijkstra's shortest path over mesh edges; the standard vertex split
// along an edge path of a manifold mesh (the triangle fan of each interior path
// vertex is split by its two path edges into an upper and a lower fan).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/face/mesh_topology.h"
#include "fba/standard/status.h"

namespace fba {

// Lower side offset, as a fraction of the mouth width (corner to corner).
constexpr double kMouthCutGap = 1e-3;
// Largest vertical distance of a cut vertex from the FP mouth line, fraction of
// the mouth width (well inside the 0.02 MW0 either side of the FP line that the
// muscle evaluation leaves unclaimed).
constexpr double kMouthLineTolerance = 0.005;

// True when the mouth of face.meshes[mesh] is closed in the mesh (step 1).
// False when the face lacks the mouth FPs (2.2, 2.3, a corner per side).
bool mouth_closed_in_mesh(const Face& face, int mesh, const MeshTopology& topo);

// Step 2: the mouth line as canonical vertex ids (of `topo`), left corner
// first, right corner last, at least 3 vertices. Errors: kMissingFeaturePoint
// (no 2.4/8.3 or 2.5/8.4, no 2.2/2.3), kInvalidMesh when no edge path joins
// the corners near the FP mouth line or it would run along the mesh border.
Status find_mouth_line(const Face& face, int mesh, const MeshTopology& topo, std::vector<std::uint32_t>* path);

struct PathCut {
  int edges = 0;                      // path edges cut (= path length - 1)
  std::vector<std::uint32_t> lower;   // vertex ids the lower side now uses at the path (copies or moved originals)
  std::vector<std::uint32_t> upper;   // vertex ids the upper side still uses at the path
  std::vector<std::uint32_t> group;   // per entry of `lower` then `upper`: its canonical path vertex (of the old topo)
};

// Step 3: splits `mesh` along `path` (canonical ids of `topo`, built on this
// mesh; corners = first and last, not split). The lower side is the side whose
// triangles lie towards -Y; its vertices are moved by `lower_offset` (model
// units). Vertices used by the lower side only are moved in place, the others
// copied (appended; position, normal and UV carried). Errors: kInvalidMesh
// when a path vertex lies on the mesh border or its triangle fan is not split
// in exactly two by the path (non-manifold), naming the vertex; the mesh is
// unchanged on error.
Status cut_along_path(Mesh* mesh, const MeshTopology& topo, const std::vector<std::uint32_t>& path,
                      const glm::vec3& lower_offset, PathCut* out);

// Steps 1-4 (or the bridge removal) on the skin mesh that holds 2.2 (else the
// first kSkin mesh). Nothing is done (note left empty) when the face has no
// skin mesh, lacks the mouth FPs or its mouth is already open. Otherwise *note
// (optional) says what was done: "mouth closed in the mesh: cut along N edges
// ..." / "... removed N triangles between the lips ...", or why the mouth was
// not opened (the face is then unchanged). Errors: only kInvalidMesh from
// build_topology (a triangle index out of range).
Status open_closed_mouth(Face* face, std::string* note);

}  // namespace fba
