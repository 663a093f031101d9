// Skin binding: how a non-skin mesh takes the skin's motion (field deltas and
// jaw weight; the rig, fba/rig/rig.h, copies them in add_field and the skinning).
//  - A mesh that follows the skin (kOther + Attachment::kSkin: brows, lashes):
//    each vertex follows its nearest skin vertex with weight 1 (rig.cpp).
//  - A mesh inside the mouth that moves with the head (a mouth bag, kOther
//    following the head): near the lips it takes a share of the lips' motion,
//    so its rim stays behind the lips when they narrow, open or push
//    (bind_to_lips, below).
//
// Each vertex within kReach (0.5 MNS0) of a skin vertex labelled with the lip on
// its own side of the mouth line (FaceRegions::mouth_line) follows with weight
// 1 up to kFull (0.25 MNS0), fading by smoothstep to 0 at kReach. It takes the
// mean motion of that lip's vertices within kSpread (0.7 MNS0) beyond the
// nearest one, weighted (1 - excess/kSpread)^2: a mouth bag is coarser than the
// lips, and one lip vertex's motion next to a neighbour's that stays folds its
// triangles. Measured on Song's bag (rim edges ~2.8 model units = 0.3 MNS0): bound
// to the nearest lip vertex alone, puff_l_cheek at -225 folded a rim triangle;
// with kSpread 0.35 MNS0, viseme ou folded two and the fold limiter held the
// lips back; bound across the mouth line, the bag stretched over the opening in
// viseme oh (its upper rim bound to the lower lip). Any such mesh with a vertex
// in reach is bound (a mouth bag; hair and necks are out of reach).
//
#pragma once

#include <cstdint>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/fapu.h"
#include "fba/face/face_regions.h"

namespace fba {

// Vertex v of a mesh follows skin[k] with weight weight[k] for k in
// [start[v], start[v + 1]); the weights of a vertex sum to 0..1 (0: rigid with
// the head, 1: moves with the skin). start is empty when the mesh is not bound.
struct SkinBinding {
  std::vector<std::uint32_t> start;  // per vertex, plus one past the end
  std::vector<std::uint32_t> skin;   // skin vertices
  std::vector<float> weight;
  bool empty() const { return start.empty(); }
};

// One entry per mesh of the face; bindings for the kOther meshes that follow
// the head and come within reach of the lips, empty entries for the rest (and
// for every mesh when the face has no mouth line or MNS0). Never fails.
std::vector<SkinBinding> bind_to_lips(const Face& face, int skin_mesh, const FaceRegions& regions, const Fapu& fapu);

}  // namespace fba
