// The head of a body as a face: the sub-mesh of the body's skin that the head
// joints carry, with the eyeballs, teeth and tongue, in the body's neutral
// frame, so that the face layer (feature-point placement, build_rig) runs on
// it unchanged, and a map from every head vertex back to its body vertex.
//
// Head region: the skin vertices whose skin weight on the head joints
// (skullbase and the eyeball joints, fba/body/hanim.h) is at least
// kHeadRegionWeight; the skin triangles whose three vertices are all in it.
// Every body mesh with a face role other than skin (eye_l, eye_r, teeth_upper,
// teeth_lower, tongue) is taken whole. Units and frame: the body's (metres,
// +X the body's left, +Y up, +Z front), which is the MPEG-4 face frame.
//
// Feature points live on the Body (Body::meshes.fps, vertex indices of the
// body meshes, so a body .glb stores them like a face .glb); the head face
// gets them mapped onto its own vertices (a point on a body vertex outside the
// head becomes an explicit point at its position).
//
// Based on: the FP definitions (shared/spec §3) and fba/face/fp_placement.h
// (the rules, applied to the head as to any face).
#pragma once

#include <cstdint>
#include <vector>

#include "fba/body/body.h"
#include "fba/face/face.h"
#include "fba/face/fp_placement.h"
#include "fba/standard/status.h"

namespace fba {

constexpr float kHeadRegionWeight = 0.5f;

struct BodyHead {
  Face face;                                            // skin first, then the helper meshes
  std::vector<int> body_mesh;                           // per face mesh: index into Body::meshes.meshes
  std::vector<std::vector<std::uint32_t>> body_vertex;  // per face mesh, per vertex: the body vertex
  std::vector<std::uint32_t> skin_triangle;             // per face skin triangle: the body skin triangle
};

// Extracts the head of a body that passed check_body. The face's name is the
// body's. Errors: kInvalidMesh (no skin mesh, no skullbase joint, an empty head region).
Status extract_body_head(const Body& body, BodyHead* out);

// Opens the eyes of a body whose skin is closed over them (MakeHuman's base
// mesh): removes the skin triangles with a vertex inside an eyeball (closer to
// its centre, the mean of its vertices, than 0.98 x its mean radius): the
// skin stretched behind the visible eyeball (MakeHuman: 28 vertices, 112
// triangles per eye); the hole's loop, the lid margin, then bounds the eye
// opening as on a face with eye holes. Returns the number removed (0
// when there are no eyeball meshes or nothing is inside them).
std::size_t open_eye_sockets(Body* body);

// Places the missing feature points of a body's head by geometry (the rules of
// fba/face/fp_placement.h on the extracted head) and stores every FP of the
// head on the body (Body::meshes.fps: body mesh and vertex, or an explicit
// position). Points the body already declares are kept. Steps:
//  1. open_eye_sockets (the eye rules need the openings);
//  2. the stomion 2.2 = 2.3, when not declared: the face rule (the midline
//     profile's second z minimum) is misled on a head with a mouth cavity
//     (MakeHuman's inner lips and mouth bag lie on the midline too) and a
//     philtrum dip, so it is the lowest z minimum of the *outer* midline
//     profile that has a z maximum (the lower lip's bulge) below it, in the window from 9.15 down one ENS0 (9.15 and ENS0 from a
//     first placement on a copy); the corners 2.4/2.5 at x0 +- 0.4 ES0 at its
//     height (the face rule's proportion);
//  3. open_closed_mouth (fba/face/mouth_cut.h) on the head, carried over to
//     the body skin: the lips welded along the mouth line are split (new
//     vertices appended to the body skin with the skin weights of the vertex
//     they were split from; the lower lip's triangles use them), so the jaw
//     and the lip FAPs move the lips apart;
//  4. place_missing_fps for the rest, the inner lip 2.6..2.9 now on the
//     mouth loop (placed on a closed mouth by proportion, they fell on the
//     wrong lip where the lip line curves and pulled lip "fangs" open).
// Errors: those of extract_body_head and place_missing_fps.
Status place_body_fps(Body* body, PlacementReport* report);

}  // namespace fba
