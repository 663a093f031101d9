#include "fba/mapping/fap_mapping.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

#include <glm/geometric.hpp>

#include "fba/rig/fold_limiter.h"
#include "fba/rig/fold_test.h"
#include "fba/face/raised_cosine.h"
#include "fba/standard/high_level_faps.h"

namespace fba {
namespace {

// Fold-free amplitudes, as shares of the FAP's default I range (quantized units
// read as FAPU counts): a muscle drive is kept when the skin's edge stretch stays
// below kMaxStretch up to kMuscleFoldFreeShare of the range and no triangle folds
// (first_fold) up to kFoldFreeMargin x kDeformerFoldFreeShare of it (else the
// deformer serves the FAP); deformers widen by kWidenFactor per step (at most
// kMaxWiden steps) to keep the stretch and no fold up to kDeformerFoldFreeShare,
// and when widening does not avoid the fold, the joined, wider joined and
// relaxed variants are tried (calibrate_side). Beyond a quarter of the range,
// large FAP values fold small-featured meshes and the player's fold limiter
// scales them back (measured in test_fap_mapping, README).
constexpr double kMuscleFoldFreeShare = 0.1;
constexpr double kDeformerFoldFreeShare = 0.25;
constexpr double kMaxStretch = 0.6;
constexpr double kWidenFactor = 1.4;
constexpr double kFoldFreeMargin = 1.05;  // exact fold test up to 1.05 x the fold-free share (float noise, small mesh edits)
constexpr int kMaxWiden = 1;  // wider deformers overlap their neighbours (lead note: lips over-move)
constexpr int kMaxLastResortWiden = 1;
constexpr double kSmallCorrection = 0.2;  // issue 15: a corrector moves the FP by at most 20% of the on-axis target  // when widening once still folds: once more (last resorts)

// clang-format off
// The table of choices: which rig element each FAP drives, for v > 0 and v < 0.
// Muscle names join with '+' (acting together, equal contraction). "deformer" is
// the FP's region deformer along the FAP's axis. "" for v < 0 means the FAP is
// unidirectional or linear in v (joints, tongue). Every muscle drive is
// calibrated and its off-axis pull cancelled (header); a muscle that cannot move
// the FP along the axis on a face falls back to the deformer (the note says so).
const std::array<FapRule, kNumFaps> kFapRules = {{
  {1, "-", ""}, {2, "-", ""},
  {3,  "jaw", ""},                                             // open_jaw: rotation about the 10.8 X axis
  {4,  "deformer", "levator_labii_superioris_l+levator_labii_superioris_r"},  // lower_t_midlip; < 0 raises it
  {5,  "deformer", "mentalis_l+mentalis_r"},                   // raise_b_midlip; the paper's mentalis pulls the lower lip down
  {6,  "risorius_l", "orbicularis_oris"},                      // stretch_l_cornerlip; < 0: the sphincter draws the corner in
  {7,  "risorius_r", "orbicularis_oris"},
  // lower_t_lip_lm; < 0 raises the upper lip: the lip's elevators together. Levator
  // labii superioris (from 3.9, below the pupil) pulls 2.6 up and outwards (cos 0.87 on
  // Song, 0.77 on cgal-head, where it fell back to the deformer); the paper's
  // zygomaticus minor (from the nose wing 9.1) pulls it up and inwards: together
  // nearly vertical (correctors Song 0.56 -> 0.32, MediaPipe 0.47 -> 0.28).
  {8,  "deformer", "levator_labii_superioris_l+zygomaticus_minor_l"},
  {9,  "deformer", "levator_labii_superioris_r+zygomaticus_minor_r"},
  {10, "deformer", "mentalis_l"},                              // raise_b_lip_lm
  {11, "deformer", "mentalis_r"},
  {12, "zygomaticus_major_l", "depressor_anguli_oris_l"},      // raise_l_cornerlip
  {13, "zygomaticus_major_r", "depressor_anguli_oris_r"},
  {14, "jaw", ""},                                             // thrust_jaw: translation
  {15, "jaw", ""},                                             // shift_jaw: translation
  {16, "deformer", "deformer"},                                // push_b_lip (no muscle pushes forward)
  {17, "deformer", "deformer"},                                // push_t_lip
  {18, "deformer", "deformer"},                                // depress_chin
  {19, "orbicularis_oculi_upper_l", "deformer"},               // close_t_l_eyelid; < 0 opens wider
  {20, "orbicularis_oculi_upper_r", "deformer"},
  {21, "orbicularis_oculi_lower_l", "deformer"},               // close_b_l_eyelid
  {22, "orbicularis_oculi_lower_r", "deformer"},
  {23, "eye_l", ""}, {24, "eye_r", ""},                        // eyeball yaw
  {25, "eye_l", ""}, {26, "eye_r", ""},                        // eyeball pitch
  {27, "eye_l", ""}, {28, "eye_r", ""},                        // eyeball thrust (translation)
  {29, "pupil_l", ""}, {30, "pupil_r", ""},                    // pupil dilation: scales the eye's front cap
  {31, "frontalis_inner_l", "corrugator_supercilii_l"},        // raise_l_i_eyebrow; < 0 lowers (corrugator)
  {32, "frontalis_inner_r", "corrugator_supercilii_r"},
  {33, "frontalis_major_l", "deformer"},                       // raise_l_m_eyebrow
  {34, "frontalis_major_r", "deformer"},
  {35, "frontalis_outer_l", "deformer"},                       // raise_l_o_eyebrow
  {36, "frontalis_outer_r", "deformer"},
  {37, "corrugator_supercilii_l", "deformer"},                 // squeeze_l_eyebrow
  {38, "corrugator_supercilii_r", "deformer"},
  {39, "cheek_center_l+cheek_inf_l", "deformer"},              // puff_l_cheek: the paper's cheek muscles
  {40, "cheek_center_r+cheek_inf_r", "deformer"},
  {41, "cheek_sup_l", "deformer"},                             // lift_l_cheek (unidirectional; streams send < 0 too:
  {42, "cheek_sup_r", "deformer"},                             // a muscle does not push, the deformer lowers the cheek)
  {43, "tongue", ""}, {44, "tongue", ""}, {45, "tongue", ""}, {46, "tongue", ""},  // tongue mesh deformers
  {47, "tongue", ""},                                          // tongue_roll: a bending field
  {48, "head", ""}, {49, "head", ""}, {50, "head", ""},        // head pitch, yaw, roll about 7.1
  {51, "deformer", "levator_labii_superioris_l+levator_labii_superioris_r"},  // lower_t_midlip_o
  {52, "deformer", "mentalis_l+mentalis_r"},                   // raise_b_midlip_o
  {53, "risorius_l", "orbicularis_oris"},                      // stretch_l_cornerlip_o
  {54, "risorius_r", "orbicularis_oris"},
  {55, "deformer", "zygomaticus_minor_l"},                     // lower_t_lip_lm_o
  {56, "deformer", "zygomaticus_minor_r"},
  {57, "deformer", "depressor_anguli_oris_l"},                 // raise_b_lip_lm_o
  {58, "deformer", "depressor_anguli_oris_r"},
  {59, "zygomaticus_major_l", "depressor_anguli_oris_l"},      // raise_l_cornerlip_o
  {60, "zygomaticus_major_r", "depressor_anguli_oris_r"},
  {61, "deformer", "nasalis_l"},                               // stretch_l_nose; < 0: nasalis (transverse part) compresses
  {62, "deformer", "nasalis_r"},
  // raise_nose: levator labii superioris alaeque nasi (not in the paper's 31) raises the ala and the tip
  {63, "levator_labii_superioris_alaeque_nasi_l+levator_labii_superioris_alaeque_nasi_r", "deformer"},
  {64, "deformer", "deformer"},                                // bend_nose
  {65, "deformer", "deformer"}, {66, "deformer", "deformer"},  // raise ears
  {67, "deformer", "deformer"}, {68, "deformer", "deformer"},  // pull ears
}};
// clang-format on

// Lip corners drawn in (FAPs 6, 7, 53, 54 at v < 0: rounding, visemes oh, ou,
// CH, RR) also move forward by kCornerForward times their inward motion: the
// lips ride forward over the teeth as they round. Drawn straight in, a corner
// slides into the face's curve (the skin beside it went behind Song's upper
// teeth and showed them through the cheek in viseme ou, tests/test_interior.cpp).
// The FP still moves v x FAPU along the axis; its direction cosine with the
// axis is 1/sqrt(1 + 0.2^2) = 0.981 (the fidelity criterion is 0.95). 0.2 is
// the least that keeps Song's upper teeth behind the skin in viseme ou (0.1
// leaves one vertex out); 0.3 folds the skin beside the corners when ou's
// pushed lips act with it.
constexpr double kCornerForward = 0.2;
double corner_forward(int n) { return n == 6 || n == 7 || n == 53 || n == 54 ? kCornerForward : 0.0; }

const char* axis_name(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

std::vector<std::string> split_plus(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, '+'))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Which region a deformer of this FP may move (the region its FP belongs to).
ZoneCut deformer_cut(FpId fp, Region label) {
  switch (label) {
    case Region::kUpperLip: return ZoneCut::kAboveMouth;
    case Region::kLowerLip: return ZoneCut::kBelowMouth;
    case Region::kUpperLidL:
    case Region::kLowerLidL:
    case Region::kUpperLidR:
    case Region::kLowerLidR: return ZoneCut::kEyelids;
    case Region::kNone: break;
  }
  if (fp.group == 4) return ZoneCut::kAboveEyes;
  if (fp.group == 5) return ZoneCut::kBelowEyes;
  if (fp.group == 9) return ZoneCut::kAboveMouth;
  if (fp == FpId{2, 10} || fp == FpId{2, 1}) return ZoneCut::kBelowMouth;
  return ZoneCut::kNone;
}

// The cut of a deformer that may also move the other lip: the lids stay out.
// Near a lip corner both lips meet, and an FP there (the corners, Song's cheek
// 5.1/5.2 beside them) moved by a deformer cut at the mouth line shears the
// corner's triangles over the short distance to the other lip; moving both
// lips spreads the motion.
ZoneCut joined_cut(ZoneCut cut) {
  return cut == ZoneCut::kAboveMouth || cut == ZoneCut::kBelowMouth || cut == ZoneCut::kBelowEyes ? ZoneCut::kAboveEyes
                                                                                                  : cut;
}

// Radius of an FP's region deformer (model units): a share of the FAPU distance
// of its part of the face, so the bump covers the FP's neighbourhood but not the
// next FP of another FAP.
double deformer_radius(FpId fp, const Face& face, const Fapu& fapu) {
  switch (fp.group) {
    case 2:
      if (fp == FpId{2, 10} || fp == FpId{2, 1}) return 0.5 * fapu.mw0;
      return 0.3 * fapu.mw0;
    case 8: return 0.3 * fapu.mw0;
    case 3: {
      const bool left = fp.index % 2 == 1;
      const FpId outer = left ? FpId{3, 7} : FpId{3, 12}, inner = left ? FpId{3, 11} : FpId{3, 8};
      if (face.has_fp(outer) && face.has_fp(inner))
        return 0.6 * glm::length(face.fp_position(outer) - face.fp_position(inner));
      return 0.3 * fapu.es0;
    }
    case 4: return 0.35 * fapu.es0;
    case 5: return 0.4 * fapu.es0;
    case 9: return 0.3 * fapu.ens0;
    case 10: return 0.4 * fapu.ens0;
    case 6: return 0.4 * fapu.mw0;
    default: return 0.3 * fapu.es0;
  }
}

// An edge joining the upper and the lower lip (or lid) closes an opening in the
// mesh (MediaPipe, cgal-head): it is meant to stretch when the opening opens.
bool crosses_opening(Region a, Region b) {
  auto pair = [&](Region x, Region y) { return (a == x && b == y) || (a == y && b == x); };
  return pair(Region::kUpperLip, Region::kLowerLip) || pair(Region::kUpperLidL, Region::kLowerLidL) ||
         pair(Region::kUpperLidR, Region::kLowerLidR);
}

// Fade of a deformer towards the skin it must not move (Based on: the fold
// test of fba/rig/fold_limiter.h: a field cut hard at a region border compresses
// the border's triangles until they fold). Per canonical vertex: smoothstep of
// the geodesic distance (geodesic_distances: edge paths through the kept
// vertices, never across an opening) to the nearest vertex left out within the radius, over a band of
// that distance at the FP (capped at the radius): 1 at the FP, 0 at the cut.
std::vector<double> cut_fade(const Mesh& m, const MeshTopology& topo, const std::vector<char>& cand,
                             const std::vector<char>& reached, int fp_vertex, double radius) {
  const size_t n = m.positions.size();
  std::vector<char> kept(n, 0), near(n, 0);
  const glm::dvec3 centre = m.positions[fp_vertex];
  for (size_t v = 0; v < n; ++v) {
    const std::uint32_t c = topo.canon(static_cast<std::uint32_t>(v));
    if (cand[v] && reached[c]) kept[c] = 1;
    if (glm::length(glm::dvec3(m.positions[v]) - centre) < 1.2 * radius) near[c] = 1;
  }
  // Seeds: left-out vertices next to kept ones (the cut), distance 0.
  std::vector<std::uint32_t> seeds;
  for (std::uint32_t c = 0; c < n; ++c) {
    if (kept[c] || !near[c] || topo.canon(c) != c) continue;
    for (const std::uint32_t* it = topo.neighbours_begin(c); it != topo.neighbours_end(c); ++it)
      if (kept[*it]) {
        seeds.push_back(c);
        break;
      }
  }
  // Beyond the radius the fade is 1 whatever the distance.
  const std::vector<double> dist = geodesic_distances(m, topo, kept, seeds, radius);
  std::vector<double> fade(n, 1.0);
  const double band = std::min(dist[topo.canon(static_cast<std::uint32_t>(fp_vertex))], radius);
  if (!(band > 0.0) || !std::isfinite(band)) return fade;
  for (size_t c = 0; c < n; ++c) {
    if (!std::isfinite(dist[c])) continue;
    const double x = std::min(1.0, dist[c] / band);
    fade[c] = x * x * (3.0 - 2.0 * x);
  }
  return fade;
}

struct Builder {
  const Face& face;
  const RigOptions& options;
  Rig& rig;

  int fp_vertex(FpId id) const { return rig.fp_vertex[fp_dense_index(id)]; }
  int fp_mesh(FpId id) const { return rig.fp_mesh[fp_dense_index(id)]; }

  glm::dvec3 field_delta_at(int field, int mesh, int vertex) const {
    for (const FieldPart& p : rig.fields[field].parts) {
      if (p.mesh != mesh) continue;
      auto it = std::lower_bound(p.vertices.begin(), p.vertices.end(), static_cast<std::uint32_t>(vertex));
      if (it != p.vertices.end() && *it == static_cast<std::uint32_t>(vertex))
        return glm::dvec3(p.deltas[it - p.vertices.begin()]);
    }
    return glm::dvec3(0.0);
  }
  double field_max(int field) const {
    double m = 0.0;
    for (const FieldPart& p : rig.fields[field].parts)
      for (const glm::vec3& d : p.deltas) m = std::max(m, static_cast<double>(glm::length(d)));
    return m;
  }

  // The FP's deformer along axis a (0..2), created on first use; -1 when the FP has no vertex.
  // join > 0: the variant that reaches across the opening beside its FP, "_j"
  // (or "_j2") in its name: for a lip corner or a cheek FP whose region cut is
  // the mouth, it also moves the other lip; for a brow, the upper lid's margin
  // (a brow pressed far down narrows the eye), and at join 2 both lids (the
  // brow pushes the closed eye's skin down before it; see calibrate_side).
  int deformer(FpId fp, int a, int widen = 0, int join = 0) {
    std::string name = "deform_" + to_string(fp) + "_" + axis_name(a);
    if (widen > 0) name += "_w" + std::to_string(widen);
    if (join > 0) name += join > 1 ? "_j2" : "_j";
    const int existing = rig.find_field(name);
    if (existing >= 0) return existing;
    const int mesh = fp_mesh(fp), vertex = fp_vertex(fp);
    if (mesh < 0 || vertex < 0) return -1;
    const Mesh& m = face.meshes[mesh];
    const glm::dvec3 centre = m.positions[vertex];
    const double radius = deformer_radius(fp, face, rig.fapu) * std::pow(kWidenFactor, widen);
    glm::dvec3 e(0.0);
    e[a] = 1.0;
    DisplacementField f;
    f.name = name;
    f.kind = FieldKind::kDeformer;
    FieldPart part;
    part.mesh = mesh;
    if (mesh == rig.skin_mesh) {
      const Region label = rig.regions.label[vertex];
      const ZoneCut cut = join > 0 ? joined_cut(deformer_cut(fp, label)) : deformer_cut(fp, label);
      const Side side = fp_info(fp).side;
      // Lid margins: lid vertices on the eye's opening (boundary edges, or edges
      // joining the upper and the lower lid of a closed eye).
      const MeshTopology& topo0 = rig.skin_topology;
      auto topo_canon = [&](size_t v) { return topo0.canon(static_cast<std::uint32_t>(v)); };
      std::vector<char> margin;
      if (fp.group == 4) {
        margin.assign(m.positions.size(), 0);
        for (const TopoEdge& edge : topo0.edges) {
          const Region ra = rig.regions.label[edge.a], rb = rig.regions.label[edge.b];
          if ((edge.face_count == 1 && is_lid(ra) && is_lid(rb)) || (is_lid(ra) && is_lid(rb) && crosses_opening(ra, rb)))
            margin[edge.a] = margin[edge.b] = 1;
        }
      }
      // Candidates inside the radius and the FP's region, kept when connected to the FP.
      std::vector<char> cand(m.positions.size(), 0);
      for (size_t v = 0; v < m.positions.size(); ++v) {
        if (glm::length(glm::dvec3(m.positions[v]) - centre) >= radius) continue;
        Region r = rig.regions.label[v];
        bool ok = region_allowed(cut, side, r);
        // A lid's deformer moves its own lid and the skin around it, not the other lid.
        if (cut == ZoneCut::kEyelids) ok = r == label || r == Region::kNone;
        // A brow pressed down pushes the upper lid's skin before it; the lid margin stays.
        if (fp.group == 4 && (r == Region::kUpperLidL || r == Region::kUpperLidR))
          ok = join > 0 || !margin[topo_canon(v)];
        if (fp.group == 4 && join > 1 && (r == Region::kLowerLidL || r == Region::kLowerLidR))
          ok = r == (side == Side::kRight ? Region::kLowerLidR : Region::kLowerLidL);
        cand[v] = ok ? 1 : 0;
      }
      cand[vertex] = 1;
      const MeshTopology& topo = rig.skin_topology;
      const std::vector<char> reached = connected_canonical(topo, cand, {static_cast<std::uint32_t>(vertex)});
      const std::vector<double> fade = cut_fade(m, topo, cand, reached, vertex, radius);
      for (size_t v = 0; v < m.positions.size(); ++v) {
        if (!cand[v] || !reached[topo.canon(static_cast<std::uint32_t>(v))]) continue;
        const double w = raised_cosine_falloff(glm::length(glm::dvec3(m.positions[v]) - centre), radius) *
                         fade[topo.canon(static_cast<std::uint32_t>(v))];
        if (w <= 0.0) continue;
        part.vertices.push_back(static_cast<std::uint32_t>(v));
        part.deltas.push_back(glm::vec3(w * e));
      }
    } else {
      for (size_t v = 0; v < m.positions.size(); ++v) {
        const double w = raised_cosine_falloff(glm::length(glm::dvec3(m.positions[v]) - centre), radius);
        if (w <= 0.0) continue;
        part.vertices.push_back(static_cast<std::uint32_t>(v));
        part.deltas.push_back(glm::vec3(w * e));
      }
    }
    f.parts.push_back(std::move(part));
    return add_field(&rig, std::move(f));
  }

  // Largest relative stretch of the skin's edges per FAPU count under `terms`:
  // max over edges |G(a) − G(b)| / |a − b| with G = Σ gain·D. An edge folds
  // over (a triangle flips) when |v| times this reaches about 1.
  double strain(const std::vector<FapTerm>& terms) {
    const Mesh& skin = face.meshes[rig.skin_mesh];
    const MeshTopology& topo = rig.skin_topology;
    // Accumulate once per canonical vertex (welded copies carry the same delta).
    scratch.assign(skin.positions.size(), glm::dvec3(0.0));
    std::vector<char>& seen = seen_scratch;
    for (const FapTerm& t : terms)
      for (const FieldPart& p : rig.fields[t.field].parts) {
        if (p.mesh != rig.skin_mesh) continue;
        seen.assign(skin.positions.size(), 0);
        for (size_t k = 0; k < p.vertices.size(); ++k) {
          const std::uint32_t c = topo.canon(p.vertices[k]);
          if (seen[c]) continue;
          seen[c] = 1;
          scratch[c] += static_cast<double>(t.gain) * glm::dvec3(p.deltas[k]);
        }
      }
    double worst = 0.0;
    // Edges shorter than the fold test's smallest checked triangle (Song's
    // slivers at the lip corners, fold_min_edge) are not checked either: they
    // stretch by a large ratio over a distance nobody sees.
    if (strain_min_edge < 0.0) strain_min_edge = fold_min_edge(rig.neutral[rig.skin_mesh], rig.triangles[rig.skin_mesh]);
    for (const TopoEdge& e : topo.edges) {
      if (crosses_opening(rig.regions.label[e.a], rig.regions.label[e.b])) continue;
      const double len = glm::length(glm::dvec3(skin.positions[e.a]) - glm::dvec3(skin.positions[e.b]));
      if (!(len > 0.0) || len < strain_min_edge) continue;
      worst = std::max(worst, glm::length(scratch[e.a] - scratch[e.b]) / len);
    }
    return worst;
  }
  std::vector<glm::dvec3> scratch;
  std::vector<char> seen_scratch;
  double strain_min_edge = -1.0;

  // Smallest amplitude a in (0, cap] (FAPU counts) at which the fields
  // Σ gain·D, scaled by a, fold a triangle of any mesh they move, by the fold
  // test of fba/rig/fold_test.h (the one the player applies; no joint moves for
  // a field FAP alone): first_fold_weight, the exact root, of the fold_tested
  // triangles. Returns +inf when nothing folds up to cap.
  double first_fold(const std::vector<FapTerm>& terms, double cap) {
    const double kNever = std::numeric_limits<double>::infinity();
    double first = kNever;
    for (size_t mesh = 0; mesh < rig.neutral.size(); ++mesh) {
      const std::vector<glm::vec3>& p0 = rig.neutral[mesh];
      fold_delta.assign(p0.size(), glm::dvec3(0.0));
      fold_touched.assign(p0.size(), 0);
      bool any = false;
      for (const FapTerm& t : terms)
        for (const FieldPart& p : rig.fields[t.field].parts) {
          if (p.mesh != static_cast<int>(mesh)) continue;
          for (size_t k = 0; k < p.vertices.size(); ++k) {
            fold_delta[p.vertices[k]] += static_cast<double>(t.gain) * glm::dvec3(p.deltas[k]);
            fold_touched[p.vertices[k]] = 1;
            any = true;
          }
        }
      if (!any) continue;
      if (fold_min_edges.size() != rig.neutral.size()) {
        fold_min_edges.clear();
        for (size_t m = 0; m < rig.neutral.size(); ++m) fold_min_edges.push_back(fold_min_edge(rig.neutral[m], rig.triangles[m]));
      }
      for (const glm::uvec3& t : rig.triangles[mesh]) {
        if (!fold_touched[t.x] && !fold_touched[t.y] && !fold_touched[t.z]) continue;
        if (!fold_tested(rig, static_cast<int>(mesh), t, fold_min_edges[mesh])) continue;
        const glm::dvec3 e1 = glm::dvec3(p0[t.y]) - glm::dvec3(p0[t.x]), e2 = glm::dvec3(p0[t.z]) - glm::dvec3(p0[t.x]);
        const glm::dvec3 h1 = fold_delta[t.y] - fold_delta[t.x], h2 = fold_delta[t.z] - fold_delta[t.x];
        const double a = first_fold_weight(e1, e2, h1, h2);
        if (a <= cap) first = std::min(first, a);
      }
    }
    return first;
  }
  bool fold_free(const std::vector<FapTerm>& terms, double amplitude) {
    return !(first_fold(terms, amplitude) <= amplitude);
  }
  std::vector<glm::uvec3> checked_skin_triangles;
  std::vector<glm::dvec3> fold_delta;
  std::vector<char> fold_touched;
  std::vector<double> fold_min_edges;

  // Calibrates one side of a translation FAP: terms that move the FP by `target`
  // (model units per FAPU count). Returns false (with *why) when nothing can.
  // `amplitude` (FAPU counts): the FAP's range; a muscle drive that stretches
  // the skin too much below kMuscleFoldFreeShare of it, or folds a triangle
  // below `fold_free` (FAPU counts, fold_free_counts), is replaced by the
  // deformer; a deformer that does either (kDeformerFoldFreeShare) is widened.
  bool calibrate_side(FpId fp, int axis, const glm::dvec3& target, const std::string& rule, double amplitude,
                      double fold_free_counts, std::vector<FapTerm>* terms, std::string* why) {
    const int mesh = fp_mesh(fp), vertex = fp_vertex(fp);
    const double t_len = glm::length(target);
    // The gain is set on the FAP's axis (e: the axis, towards the target); what
    // else the target asks (a lip corner drawn in also moves forward) and what the
    // muscle pulls off-axis are both left to the FP's other axis deformers.
    glm::dvec3 e(0.0);
    e[axis] = target[axis] < 0.0 ? -1.0 : 1.0;
    const double t_axis = std::abs(target[axis]);
    std::string reason;
    if (rule != "deformer" && !rule.empty()) {
      std::vector<int> fields;
      bool all = true;
      for (const std::string& name : split_plus(rule)) {
        const int f = rig.find_field(name);
        if (f < 0) {
          all = false;
          reason = name + " missing";
        }
        fields.push_back(f);
      }
      if (all) {
        glm::dvec3 d(0.0);
        double peak = 0.0;
        for (int f : fields) {
          d += field_delta_at(f, mesh, vertex);
          peak = std::max(peak, field_max(f));
        }
        const double along = glm::dot(d, e);
        const double len = glm::length(d);
        const double cosine = len > 0.0 ? along / len : 0.0;
        // Usable: the muscle pulls the FP within ~66° of the axis, and the FP
        // gets at least 55% of the field's peak along the axis (so the
        // calibrated muscle moves no vertex much more than the FP).
        if (along > 0.0 && cosine >= 0.4 && along >= 0.55 * peak) {
          const double gain = t_axis / along;
          // The off-axis residual from the FP's own axis deformers (correctors),
          // widened once when the narrow ones fold the skin the muscle alone
          // does not (Song's lip corners drawn in: the corner moves forward
          // under a corrector as narrow as the lip's corner), but only for a
          // small correction (kSmallCorrection of the on-axis target): a
          // muscle that pulls far off the axis is not made usable by wider
          // deformers (MediaPipe's risorius, 80%).
          const glm::dvec3 residual = target - gain * d;
          glm::dvec3 off_axis = residual;
          off_axis[axis] = 0.0;
          const int max_corrector_widen = glm::length(off_axis) <= kSmallCorrection * t_axis ? kMaxWiden : 0;
          for (int cw = 0; cw <= max_corrector_widen; ++cw) {
            terms->clear();
            for (int f : fields) terms->push_back({static_cast<std::uint16_t>(f), static_cast<float>(gain)});
            char buf[96];
            std::snprintf(buf, sizeof buf, " (cos %.2f)", cosine);
            *why = rule + buf;
            for (int a = 0; a < 3; ++a) {
              if (a == axis || std::abs(residual[a]) <= 1e-6 * t_len) continue;
              if (!options.deformers) continue;
              const int df = deformer(fp, a, cw);
              if (df < 0) continue;
              terms->push_back({static_cast<std::uint16_t>(df), static_cast<float>(residual[a])});
              *why += std::string(" + ") + rig.fields[df].name;
            }
            const double st = mesh == rig.skin_mesh ? strain(*terms) * amplitude * kMuscleFoldFreeShare : 0.0;
            const double fold_at = first_fold(*terms, kFoldFreeMargin * fold_free_counts);
            if ((st <= kMaxStretch && std::isinf(fold_at)) || !options.deformers) return true;
            if (cw > 0) continue;
            char sbuf[128];
            if (st > kMaxStretch)
              std::snprintf(sbuf, sizeof sbuf, "%s folds the skin (stretch %.2f)", rule.c_str(), st);
            else
              std::snprintf(sbuf, sizeof sbuf, "%s folds a triangle at %.0f%% of the range", rule.c_str(),
                            100.0 * fold_at / amplitude);
            reason = sbuf;
          }
          terms->clear();
        } else {
          char buf[160];
          std::snprintf(buf, sizeof buf, "%s unusable here (cos %.2f, %.0f%% of its peak)", rule.c_str(), cosine,
                        peak > 0 ? 100.0 * along / peak : 0.0);
          reason = buf;
        }
      }
    }
    if (!options.deformers) {
      *why = reason.empty() ? "deformers off" : reason + ", deformers off";
      return false;
    }
    // Candidates. As before: the FP's deformer, widened once when the skin
    // stretches too much. Then the exact fold test decides (a fold below
    // fold_free_counts is what the player would scale back): the first
    // fold-free of the widest; for a lip corner, a cheek beside it or a brow
    // the one reaching across the opening (joined) and its wider one; the
    // widest widened once more; last the fold-relaxed widest (relaxed_deformer).
    const double fold_free_amplitude = kFoldFreeMargin * fold_free_counts;
    auto use = [&](int df) {
      const glm::dvec3 d = field_delta_at(df, mesh, vertex);
      if (!(d[axis] > 0.0)) return false;
      const double gain = target[axis] / d[axis];
      terms->assign(1, FapTerm{static_cast<std::uint16_t>(df), static_cast<float>(gain)});
      *why = rig.fields[df].name + (reason.empty() ? "" : " [" + reason + "]");
      // What the deformer leaves off-axis (the forward motion the target asks of
      // a lip corner drawn in; a relaxed deformer's turned deltas) from the FP's
      // own axis deformers, as in the muscle path.
      const glm::dvec3 residual = target - gain * d;
      for (int a = 0; a < 3; ++a) {
        if (a == axis || std::abs(residual[a]) <= 1e-6 * t_len) continue;
        const int oa = deformer(fp, a);
        const double da = oa >= 0 ? field_delta_at(oa, mesh, vertex)[a] : 0.0;
        if (!(da > 0.0)) {
          *why += std::string(" (no ") + axis_name(a) + " deformer: off-axis motion left)";
          continue;
        }
        terms->push_back({static_cast<std::uint16_t>(oa), static_cast<float>(residual[a] / da)});
        *why += std::string(" + ") + rig.fields[oa].name;
      }
      return true;
    };
    auto fold_free_now = [&] { return mesh != rig.skin_mesh || fold_free(*terms, fold_free_amplitude); };
    int widest = -1;
    for (int widen = 0; widen <= kMaxWiden; ++widen) {
      const int df = deformer(fp, axis, widen);
      if (df < 0) {
        *why = "FP " + to_string(fp) + " has no vertex";
        return false;
      }
      widest = df;
      if (!use(df)) continue;
      if (mesh != rig.skin_mesh) return true;
      if (strain(*terms) * amplitude * kDeformerFoldFreeShare <= kMaxStretch && fold_free_now()) return true;
    }
    if (use(widest) && fold_free_now()) return true;
    int last = widest;
    const ZoneCut cut = deformer_cut(fp, rig.regions.label[vertex]);
    const int max_join = fp.group == 4 ? 2 : joined_cut(cut) != cut ? 1 : 0;
    for (int join = 1; join <= max_join; ++join)
      for (int widen = kMaxWiden; widen <= kMaxWiden + kMaxLastResortWiden; ++widen) {
        const int df = deformer(fp, axis, widen, join);
        if (df >= 0 && use(df)) {
          if (fold_free_now()) return true;
          if (widen == kMaxWiden && join == 1) last = df;
        }
      }
    for (int widen = kMaxWiden + 1; widen <= kMaxWiden + kMaxLastResortWiden; ++widen) {
      const int df = deformer(fp, axis, widen);
      if (df >= 0 && use(df) && fold_free_now()) return true;
    }
    const int relaxed = relaxed_deformer(last, target[axis] * fold_free_amplitude, vertex, axis);
    if (relaxed >= 0 && use(relaxed) && fold_free_now()) return true;
    use(widest);
    const double at = first_fold(*terms, amplitude);
    if (std::isfinite(at)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " (folds at %.0f%% of the range)", 100.0 * at / amplitude);
      *why += buf;
    }
    return true;
  }

  // A copy of deformer `df` relaxed until it moves no triangle to a fold while
  // its FP moves up to `displacement` (model units, signed) along `axis`
  // (relax_field_folds: raised-cosine dips of the field around the folding
  // triangles, so the field keeps its shape elsewhere); "_f" ("_fn" for a negative displacement) in its
  // name. The FP's own delta may drop (calibrate_side divides by it). -1 when
  // relaxing does not make it fold-free.
  int relaxed_deformer(int df, double signed_displacement, int vertex, int axis) {
    if (df < 0) return -1;
    const float sign = signed_displacement < 0.0 ? -1.0f : 1.0f;
    const double displacement = std::abs(signed_displacement);
    const std::string name = rig.fields[df].name + (sign < 0.0f ? "_fn" : "_f");
    const int existing = rig.find_field(name);
    if (existing >= 0) return existing;
    DisplacementField f;
    f.name = name;
    f.kind = FieldKind::kDeformer;
    FieldPart part = rig.fields[df].parts[0];
    if (part.mesh != rig.skin_mesh) return -1;
    // relax_field_folds checks positive weights: relax the field in the direction it will move.
    for (glm::vec3& d : part.deltas) d *= sign;
    const int fp_axis_sign = sign < 0.0f ? -1 : 1;
    const Mesh& skin = face.meshes[rig.skin_mesh];
    if (checked_skin_triangles.empty()) {
      // The triangles the player's fold test checks (fold_limiter.h); tiny and
      // opening-closing ones (Song's lip corners) become degenerate, which
      // relax_field_folds ignores (it indexes triangles as the topology does).
      const double min_edge = fold_min_edge(rig.neutral[rig.skin_mesh], rig.triangles[rig.skin_mesh]);
      for (const glm::uvec3& t : rig.triangles[rig.skin_mesh])
        checked_skin_triangles.push_back(fold_tested(rig, rig.skin_mesh, t, min_edge)
                                             ? t
                                             : glm::uvec3(t.x));
    }
    for (int pass = 0; pass < 4; ++pass) {
      // relax_field_folds scales by the field's peak; the FP may sit below it
      // after a pass, so ask for the peak's displacement at the FP's weight.
      double peak = 0.0, at_fp = 0.0;
      for (size_t k = 0; k < part.vertices.size(); ++k) {
        peak = std::max(peak, static_cast<double>(glm::length(part.deltas[k])));
        if (part.vertices[k] == static_cast<std::uint32_t>(vertex)) at_fp = fp_axis_sign * part.deltas[k][axis];
      }
      if (!(at_fp > 0.0)) return -1;
      relax_field_folds(rig.skin_topology, checked_skin_triangles, skin.positions, part.vertices,
                        displacement * peak / at_fp, 1.0, 200, &part.deltas);
      std::vector<FapTerm> probe;
      DisplacementField tmp;
      double fp_delta = 0.0;
      for (size_t k = 0; k < part.vertices.size(); ++k)
        if (part.vertices[k] == static_cast<std::uint32_t>(vertex)) fp_delta = fp_axis_sign * part.deltas[k][axis];
      if (!(fp_delta > 0.0)) return -1;
      f.parts.assign(1, part);
      for (glm::vec3& d : f.parts[0].deltas) d *= sign;  // back to +axis at the FP
      const int id = add_field(&rig, f);
      probe.push_back({static_cast<std::uint16_t>(id), static_cast<float>(sign / fp_delta)});
      const bool ok = fold_free(probe, displacement);
      if (ok) return id;
      rig.fields.pop_back();  // not fold-free yet: one more pass
    }
    return -1;
  }
};

// Up to which value (FAPU counts) FAP n on side `sign` must not fold a
// triangle: a quarter of its range (the fidelity test's value, issue 6), or
// what the default visemes and expressions ask for at full intensity when
// that is more (viseme ou stretches the lip corners by -280 MNS, 47% of the
// range), so that they too show without the fold limiter stepping in.
double fold_free_counts(int n, int sign) {
  double a = kDeformerFoldFreeShare * fap_info(n).i_max;
  const HighLevelTable& table = default_high_level_table();
  for (const FapProfile& p : table.visemes) a = std::max(a, sign * p.value[n - 1]);
  for (const FapProfile& p : table.expressions) a = std::max(a, sign * p.value[n - 1]);
  return a;
}

// Two FAPs interact when one's drive moves the other's FP by more than this
// share of the other's FAPU (per FAPU count).
constexpr double kCouplingThreshold = 0.03;

// Joint calibration, build side. Fields are linear in their weights and a
// translation FAP drives only fields, so on the neutral mesh the FPs' motion
// under several FAPs is the sum of each FAP's response. For every translation
// FAP driven by fields: its response at every other such FAP's FP; FAPs linked
// by a response above kCouplingThreshold (either way, either side) form a
// group; every FP of a group gets its three axis deformers as correctors (so
// off-axis pulls of the neighbours can be cancelled as calibrate_side cancels
// a muscle's own). Based on: lead notes 22:25 (overlapping lip fields over-move
// the FPs when FAPs act together).
void build_fap_groups(Builder& b, Rig* rig) {
  rig->fap_groups.clear();
  struct Member {
    int fap;
    FpId fp;
    int mesh, vertex, axis;
    double unit;  // sign · FAPU, model units per FAPU count along the axis
    double forward;  // model units per FAPU count of -v (v < 0) along +Z (kCornerForward)
  };
  std::vector<Member> members;
  for (int n = 3; n <= kNumFaps; ++n) {
    const FapInfo& info = fap_info(n);
    const FapDrive& d = rig->drives[n - 1];
    if (d.action != FapAction::kFields || info.motion != Motion::kTranslation || info.axis == Axis::kNone) continue;
    if (!b.face.has_fp(info.fp)) continue;
    const int mesh = b.fp_mesh(info.fp), vertex = b.fp_vertex(info.fp);
    if (mesh < 0 || vertex < 0) continue;
    const double unit = rig->fapu.unit(info.unit);
    if (!(unit > 0.0)) continue;
    const int axis = info.axis == Axis::kX ? 0 : info.axis == Axis::kY ? 1 : 2;
    members.push_back({n, info.fp, mesh, vertex, axis, static_cast<double>(info.sign) * unit, corner_forward(n) * unit});
  }
  const size_t m = members.size();
  auto response = [&](size_t j, int s, int mesh, int vertex) {
    const FapDrive& d = rig->drives[members[j].fap - 1];
    const auto& terms = s == 0 ? d.positive : d.negative;
    glm::dvec3 disp(0.0);
    for (const FapTerm& t : terms) disp += static_cast<double>(t.gain) * b.field_delta_at(t.field, mesh, vertex);
    return s == 0 ? disp : -disp;  // terms are per |v|; the response is per signed v
  };
  std::vector<size_t> parent(m);
  for (size_t i = 0; i < m; ++i) parent[i] = i;
  auto find = [&](size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (size_t j = 0; j < m; ++j)
    for (size_t i = 0; i < m; ++i) {
      if (i == j || members[i].fp == members[j].fp) {
        if (i != j && members[i].fp == members[j].fp) parent[find(i)] = find(j);
        continue;
      }
      for (int s = 0; s < 2; ++s)
        if (glm::length(response(j, s, members[i].mesh, members[i].vertex)) >
            kCouplingThreshold * std::abs(members[i].unit))
          parent[find(i)] = find(j);
    }
  std::vector<std::vector<size_t>> comps(m);
  for (size_t i = 0; i < m; ++i) comps[find(i)].push_back(i);
  for (const std::vector<size_t>& comp : comps) {
    if (comp.size() < 2) continue;
    std::vector<FpId> fps;
    for (size_t i : comp)
      if (std::find(fps.begin(), fps.end(), members[i].fp) == fps.end()) fps.push_back(members[i].fp);
    if (comp.size() > static_cast<size_t>(kMaxFapGroup) || fps.size() > static_cast<size_t>(kMaxGroupFps)) {
      rig->notes.push_back("joint FAP calibration: a group of " + std::to_string(comp.size()) +
                           " FAPs is too large; calibrated alone");
      continue;
    }
    FapGroup g;
    g.size = static_cast<int>(comp.size());
    g.num_fps = static_cast<int>(fps.size());
    g.scale = static_cast<float>(std::abs(members[comp[0]].unit));
    for (int f = 0; f < g.num_fps; ++f) {
      g.fp_mesh[f] = b.fp_mesh(fps[f]);
      g.fp_vertex[f] = b.fp_vertex(fps[f]);
    }
    const double scale = g.scale;
    std::string list;
    for (int j = 0; j < g.size; ++j) {
      const Member& mj = members[comp[j]];
      g.fap[j] = static_cast<std::uint8_t>(mj.fap);
      const int slot = static_cast<int>(std::find(fps.begin(), fps.end(), mj.fp) - fps.begin());
      g.row[j] = static_cast<std::uint8_t>(3 * slot + mj.axis);
      g.target[j] = static_cast<float>(mj.unit / scale);
      g.forward[j] = static_cast<float>(mj.forward / scale);
      list += (j ? " " : "") + std::to_string(mj.fap);
      for (int s = 0; s < 2; ++s)
        for (int f = 0; f < g.num_fps; ++f) {
          const glm::dvec3 r = response(comp[j], s, b.fp_mesh(fps[f]), b.fp_vertex(fps[f])) / scale;
          for (int a = 0; a < 3; ++a) g.fap_response[s][j][3 * f + a] = static_cast<float>(r[a]);
        }
    }
    g.corrector.fill(-1);
    if (b.options.deformers)
      for (int c = 0; c < 3 * g.num_fps; ++c) {
        const int df = b.deformer(fps[c / 3], c % 3);
        g.corrector[c] = df;
        if (df < 0) continue;
        for (int f = 0; f < g.num_fps; ++f) {
          const glm::dvec3 r = b.field_delta_at(df, b.fp_mesh(fps[f]), b.fp_vertex(fps[f]));
          for (int a = 0; a < 3; ++a) g.corrector_response[c][3 * f + a] = static_cast<float>(r[a]);
        }
      }
    rig->notes.push_back("joint FAP calibration group: " + list);
    rig->fap_groups.push_back(g);
  }
}

}  // namespace

const FapRule& fap_rule(int n) { return kFapRules[n - 1]; }

glm::dvec3 fap_target_displacement(const Fapu& fapu, int n, double v) {
  if (n < 1 || n > kNumFaps) return glm::dvec3(0.0);
  const FapInfo& info = fap_info(n);
  if (info.motion != Motion::kTranslation || info.axis == Axis::kNone || !std::isfinite(v)) return glm::dvec3(0.0);
  const double unit = fapu.unit(info.unit);
  glm::dvec3 d = static_cast<double>(info.sign) * v * unit * axis_vector(info.axis);
  if (v < 0.0) d.z += corner_forward(n) * -v * unit;
  return d;
}

// Based on: DESIGN.md "Calibration" (closed form for linear fields) and the
// table above; joints per DESIGN.md "Coordinates and units" (rotation axes and
// senses from fba/standard/fap_table.h).
Status calibrate_fap_mapping(const Face& face, const RigOptions& options, Rig* rig) {
  if (!rig || rig->skin_mesh < 0) return Status::error(Errc::kInvalidArgument, "calibrate_fap_mapping: rig has no skin");
  Builder b{face, options, *rig, {}, {}, -1.0, {}, {}, {}, {}};
  const int tongue = face.find_mesh(MeshRole::kTongue);

  for (int n = 3; n <= kNumFaps; ++n) {
    const FapInfo& info = fap_info(n);
    const FapRule& rule = kFapRules[n - 1];
    FapDrive& drive = rig->drives[n - 1];
    drive = FapDrive{};
    const std::string pos_rule = rule.positive;
    const double unit = rig->fapu.unit(info.unit);
    const glm::dvec3 axis = axis_vector(info.axis);

    if (pos_rule == "jaw") {
      if (rig->jaw.chin.empty() && rig->jaw.lower_lip.empty()) {
        drive.note = "no jaw detected";
        continue;
      }
      drive.joint = kJointJaw;
      if (n == 3) {
        drive.action = FapAction::kJawOpen;
        drive.axis = glm::vec3(1, 0, 0);
        drive.unit = static_cast<float>(unit);
        drive.note = "jaw rotation about the 10.8 X axis + forward slide (2.1 drops straight down)";
      } else {
        drive.action = FapAction::kJawTranslate;
        drive.axis = glm::vec3(static_cast<float>(info.sign) * glm::vec3(axis));
        drive.unit = static_cast<float>(unit);
        drive.note = "jaw translation";
      }
      continue;
    }
    if (pos_rule == "head" || pos_rule == "eye_l" || pos_rule == "eye_r") {
      const int joint = pos_rule == "head" ? kJointHead : pos_rule == "eye_l" ? kJointEyeL : kJointEyeR;
      drive.joint = joint;
      drive.axis = glm::vec3(static_cast<float>(info.sign) * glm::vec3(axis));
      drive.unit = static_cast<float>(unit);
      drive.action = info.motion == Motion::kRotation ? FapAction::kJointRotate : FapAction::kJointTranslate;
      const MeshRole eye_role = joint == kJointEyeL ? MeshRole::kEyeLeft : MeshRole::kEyeRight;
      if (joint != kJointHead && face.find_mesh(eye_role) < 0) {
        drive = FapDrive{};
        drive.note = "no eyeball mesh";
        continue;
      }
        drive.note = std::string(rig->joints[joint].name) + (drive.action == FapAction::kJointRotate ? " rotation" : " translation");
      continue;
    }
    if (pos_rule == "pupil_l" || pos_rule == "pupil_r") {
      const MeshRole eye_role = pos_rule == "pupil_l" ? MeshRole::kEyeLeft : MeshRole::kEyeRight;
      const int em = face.find_mesh(eye_role);
      if (em < 0 || !face.has_fp(info.fp)) {
        drive.note = "no eyeball mesh or pupil FP";
        continue;
      }
      // Pupil dilation: the front cap of the eyeball (within IRISD0/2 of the
      // pupil axis) spreads radially, so a painted pupil grows. Per FAPU count
      // the pupil rim (IRISD0/4 from the axis) moves out by IRISD.
      const std::string name = pos_rule == "pupil_l" ? "dilate_pupil_l" : "dilate_pupil_r";
      const glm::dvec3 centre = rig->joints[pos_rule == "pupil_l" ? kJointEyeL : kJointEyeR].pivot;
      const glm::dvec3 pupil = face.fp_position(info.fp);
      glm::dvec3 dir = pupil - centre;
      if (glm::length(dir) <= 0.0) dir = glm::dvec3(0, 0, 1);
      dir = glm::normalize(dir);
      const double iris = 0.5 * rig->fapu.irisd0;
      DisplacementField f;
      f.name = name;
      f.kind = FieldKind::kDeformer;
      FieldPart part;
      part.mesh = em;
      for (size_t v = 0; v < face.meshes[em].positions.size(); ++v) {
        const glm::dvec3 p = face.meshes[em].positions[v];
        const glm::dvec3 rel = p - centre;
        if (glm::dot(rel, dir) <= 0.0) continue;
        const glm::dvec3 radial = rel - glm::dot(rel, dir) * dir;
        const double r = glm::length(radial);
        if (r >= iris || r <= 0.0) continue;
        // Scale factor per unit weight: 1 near the axis, fading to 0 at the iris rim.
        const double s = raised_cosine_falloff(r, iris) / (0.25 * rig->fapu.irisd0);
        part.vertices.push_back(static_cast<std::uint32_t>(v));
        part.deltas.push_back(glm::vec3(s * radial));
      }
      if (part.vertices.empty()) {
        drive.note = "eyeball has no vertex near the pupil";
        continue;
      }
      f.parts.push_back(std::move(part));
      const int id = add_field(rig, std::move(f));
      drive.action = FapAction::kFields;
      drive.positive.push_back({static_cast<std::uint16_t>(id), static_cast<float>(unit)});
      drive.note = name + " (radial spread of the eyeball's front cap)";
      continue;
    }
    if (pos_rule == "tongue") {
      if (tongue < 0) {
        drive.note = "no tongue mesh";
        continue;
      }
      if (n == 47) {
        // Tongue roll: the borders rise by angle × distance from the midline (small-angle bend).
        const FpId tip{6, 1};
        const double xc = face.has_fp(tip) ? face.fp_position(tip).x : 0.0;
        DisplacementField f;
        f.name = "tongue_roll";
        f.kind = FieldKind::kDeformer;
        FieldPart part;
        part.mesh = tongue;
        for (size_t v = 0; v < face.meshes[tongue].positions.size(); ++v) {
          const double dx = std::abs(face.meshes[tongue].positions[v].x - xc);
          if (dx <= 0.0) continue;
          part.vertices.push_back(static_cast<std::uint32_t>(v));
          part.deltas.push_back(glm::vec3(0.0f, static_cast<float>(dx), 0.0f));
        }
        f.parts.push_back(std::move(part));
        const int id = add_field(rig, std::move(f));
        drive.action = FapAction::kFields;
        drive.positive.push_back({static_cast<std::uint16_t>(id), static_cast<float>(unit)});
        drive.note = "tongue_roll (borders rise by angle × half-width)";
        continue;
      }
      if (!face.has_fp(info.fp) || b.fp_mesh(info.fp) != tongue) {
        drive.note = "no tongue FP " + to_string(info.fp) + " on the tongue mesh";
        continue;
      }
    }
    // Translation FAPs moving an FP on a mesh.
    if (info.motion != Motion::kTranslation || info.axis == Axis::kNone) {
      drive.note = "not a translation";
      continue;
    }
    if (!face.has_fp(info.fp)) {
      drive.note = "face has no FP " + to_string(info.fp);
      continue;
    }
    const int axis_index = info.axis == Axis::kX ? 0 : info.axis == Axis::kY ? 1 : 2;
    // Per FAPU count on each side (fap_target_displacement: a corner drawn in also moves forward).
    const glm::dvec3 target = fap_target_displacement(rig->fapu, n, 1.0), target_neg = fap_target_displacement(rig->fapu, n, -1.0);
    std::string why_pos, why_neg;
    const std::string neg_rule = rule.negative;
    const double amplitude = info.i_max;
    const bool pos_ok = b.calibrate_side(info.fp, axis_index, target, pos_rule == "tongue" ? "deformer" : pos_rule,
                                         amplitude, fold_free_counts(n, +1), &drive.positive, &why_pos);
    bool neg_ok = false;
    if (!neg_rule.empty())
      neg_ok = b.calibrate_side(info.fp, axis_index, target_neg, neg_rule, amplitude, fold_free_counts(n, -1),
                                &drive.negative, &why_neg);
    else if (pos_ok) {
      for (FapTerm t : drive.positive) drive.negative.push_back({t.field, -t.gain});  // linear in v
      neg_ok = true;
      why_neg = "linear";
    }
    if (pos_ok || neg_ok) drive.action = FapAction::kFields;
    drive.note = "+: " + (pos_ok ? why_pos : "none, " + why_pos) + "; -: " + (neg_ok ? why_neg : "none, " + why_neg);
  }
  build_fap_groups(b, rig);
  // Drop the deformers no drive uses (candidates the fold check replaced by a
  // wider one): fewer morph targets to export and to evaluate. Muscles stay.
  std::vector<char> used(rig->fields.size(), 0);
  for (const FapDrive& d : rig->drives)
    for (const auto* terms : {&d.positive, &d.negative})
      for (const FapTerm& t : *terms) used[t.field] = 1;
  for (const FapGroup& g : rig->fap_groups)
    for (int c : g.corrector)
      if (c >= 0) used[c] = 1;
  std::vector<int> remap(rig->fields.size(), -1);
  std::vector<DisplacementField> kept;
  for (size_t i = 0; i < rig->fields.size(); ++i)
    if (used[i] || rig->fields[i].kind == FieldKind::kMuscle) {
      remap[i] = static_cast<int>(kept.size());
      kept.push_back(std::move(rig->fields[i]));
    }
  rig->fields = std::move(kept);
  for (FapDrive& d : rig->drives)
    for (auto* terms : {&d.positive, &d.negative})
      for (FapTerm& t : *terms) t.field = static_cast<std::uint16_t>(remap[t.field]);
  for (MuscleInstance& m : rig->muscles) m.field = remap[m.field];
  for (FapGroup& g : rig->fap_groups)
    for (int& c : g.corrector)
      if (c >= 0) c = remap[c];
  return Status::success();
}

// Based on: fba/standard/fap_table.h (rotation FAPs: v·AU about +axis; translations: v·FAPU
// along sign·axis) and the jaw closed form of fba/rig/jaw.h.
void fap_to_pose(const Rig& rig, const FapValues& values, Pose* pose) { fap_to_pose(rig, values, pose, nullptr); }

void fap_to_pose(const Rig& rig, const FapValues& values, Pose* pose, JointSolveWorkspace* workspace) {
  reset_pose(pose);
  float* w = pose->weights.data();
  const size_t nw = pose->weights.size();
  std::array<glm::vec3, kNumJoints> angles{};  // per joint, radians about X, Y, Z
  std::array<glm::vec3, kNumJoints> shift{};
  std::array<double, kNumFaps> eff{};  // FAPU counts; non-finite values count as 0
  for (int n = 3; n <= kNumFaps; ++n) {
    const double v = values.value[n - 1];
    eff[n - 1] = std::isfinite(v) ? v : 0.0;
  }
  // Joints first: the joint calibration solves in the frame the skinning gives each FP.
  for (int n = 3; n <= kNumFaps; ++n) {
    const double v = eff[n - 1];
    if (v == 0.0) continue;
    const FapDrive& d = rig.drives[n - 1];
    switch (d.action) {
      case FapAction::kNone:
      case FapAction::kFields: break;
      case FapAction::kJawOpen: {
        if (v <= 0.0) break;
        const double drop = v * d.unit / std::max(rig.jaw_chin_weight, 0.05f);
        const double phi = jaw_open_angle(rig.jaw_chin_yz, drop);
        angles[kJointJaw].x += static_cast<float>(phi);
        // Slide forward so 2.1 drops straight down (the condyle translates on wide opening).
        const double y = rig.jaw_chin_yz.x, z = rig.jaw_chin_yz.y;
        const double z_rot = y * std::sin(phi) + z * std::cos(phi);
        shift[kJointJaw].z += static_cast<float>(z - z_rot);
        break;
      }
      case FapAction::kJawTranslate:
      case FapAction::kJointTranslate:
        shift[d.joint] += static_cast<float>(v * d.unit) * d.axis;
        break;
      case FapAction::kJointRotate: angles[d.joint] += static_cast<float>(v * d.unit) * d.axis; break;
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const glm::vec3 a = angles[j];
    // Yaw (Y), then pitch (X), then roll (Z): q = q_y · q_x · q_z.
    const glm::quat qy = glm::angleAxis(a.y, glm::vec3(0, 1, 0));
    const glm::quat qx = glm::angleAxis(a.x, glm::vec3(1, 0, 0));
    const glm::quat qz = glm::angleAxis(a.z, glm::vec3(0, 0, 1));
    pose->joints[j].rotation = qy * qx * qz;
    pose->joints[j].translation = shift[j];
  }
  // Effective values: as given, except FAPs of a jointly calibrated group acting together.
  solve_fap_groups(rig, *pose, &eff, w, nw, workspace);
  for (int n = 3; n <= kNumFaps; ++n) {
    const double v = eff[n - 1];
    const FapDrive& d = rig.drives[n - 1];
    if (v == 0.0 || d.action != FapAction::kFields) continue;
    const auto& terms = v > 0 ? d.positive : d.negative;
    const float a = static_cast<float>(std::abs(v));
    for (const FapTerm& t : terms)
      if (t.field < nw) w[t.field] += t.gain * a;
  }
}

}  // namespace fba
