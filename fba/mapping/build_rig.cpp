#include "fba/mapping/build_rig.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "fba/mapping/fap_mapping.h"
#include "fba/muscles/brow_zone.h"
#include "fba/muscles/skin_plane.h"
#include "fba/muscles/eyelid_closure.h"
#include "fba/rig/skin_binding.h"

namespace fba {
namespace {

int nearest_vertex(const Mesh& mesh, const glm::vec3& p) {
  int best = -1;
  float best_d = std::numeric_limits<float>::infinity();
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 d = mesh.positions[v] - p;
    const float dd = glm::dot(d, d);
    if (dd < best_d) {
      best_d = dd;
      best = static_cast<int>(v);
    }
  }
  return best;
}

// For meshes that follow the skin (eyebrows): each vertex bound to its nearest
// skin vertex with weight 1. Other meshes get empty entries.
std::vector<SkinBinding> skin_followers(const Face& face, int skin) {
  std::vector<SkinBinding> follow(face.meshes.size());
  for (size_t m = 0; m < face.meshes.size(); ++m) {
    const Mesh& mesh = face.meshes[m];
    if (mesh.role != MeshRole::kOther || mesh.follows != Attachment::kSkin) continue;
    SkinBinding& b = follow[m];
    b.start.push_back(0);
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const int s = nearest_vertex(face.meshes[skin], mesh.positions[v]);
      if (s >= 0) {
        b.skin.push_back(static_cast<std::uint32_t>(s));
        b.weight.push_back(1.0f);
      }
      b.start.push_back(static_cast<std::uint32_t>(b.skin.size()));
    }
  }
  return follow;
}

glm::vec3 mesh_centre(const Mesh& mesh) {
  glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  for (const glm::vec3& p : mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return 0.5f * (lo + hi);
}

// The skin mesh, neutral positions, FAPU, skin topology and face regions.
Status set_up_skin(const Face& face, Rig* out) {
  Rig& rig = *out;
  rig.skin_mesh = face.find_mesh(MeshRole::kSkin);
  if (rig.skin_mesh < 0) return Status::error(Errc::kInvalidArgument, "face '" + face.name + "' has no skin mesh");
  for (const Mesh& m : face.meshes) rig.neutral.push_back(m.positions);
  if (Status s = compute_fapu(face.fp_lookup(), &rig.fapu); !s) return s;
  const Mesh& skin = face.meshes[rig.skin_mesh];
  if (Status s = build_topology(skin, &rig.skin_topology); !s) return s;
  for (const Mesh& m : face.meshes) rig.triangles.push_back(m.triangles);
  if (Status s = compute_face_regions(face, rig.skin_mesh, rig.skin_topology, rig.fapu, &rig.regions); !s) return s;
  if (!rig.regions.has_mouth) rig.notes.push_back("no inner-lip FPs: zones are not cut at the mouth");
  if (rig.regions.mouth_loop < 0 && rig.regions.has_mouth)
    rig.notes.push_back("mouth closed in the mesh: the mouth line cuts the zones");
  return Status::success();
}

// The vertex of every FP (its own, else the nearest skin vertex).
void bind_fp_vertices(const Face& face, Rig* out) {
  Rig& rig = *out;
  const Mesh& skin = face.meshes[rig.skin_mesh];
  rig.fp_vertex.assign(kNumFeaturePoints, -1);
  rig.fp_mesh.assign(kNumFeaturePoints, -1);
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = face.fps[d];
    if (!fp) continue;
    if (fp->mesh >= 0 && fp->mesh < static_cast<int>(face.meshes.size()) && fp->vertex >= 0 &&
        fp->vertex < static_cast<int>(face.meshes[fp->mesh].positions.size())) {
      rig.fp_mesh[d] = fp->mesh;
      rig.fp_vertex[d] = fp->vertex;
    } else {
      rig.fp_mesh[d] = rig.skin_mesh;
      rig.fp_vertex[d] = nearest_vertex(skin, fp->position);
    }
  }
}

void bind_followers(const Face& face, Rig* out) {
  Rig& rig = *out;
  // Brows and lashes follow the skin, a mouth bag the lips (disjoint: by attachment).
  rig.skin_bindings = skin_followers(face, rig.skin_mesh);
  {
    std::vector<SkinBinding> lips = bind_to_lips(face, rig.skin_mesh, rig.regions, rig.fapu);
    for (size_t m = 0; m < lips.size(); ++m)
      if (!lips[m].empty()) rig.skin_bindings[m] = std::move(lips[m]);
  }
}

// One field per muscle of the table, shaped (faded at cuts, fold-relaxed).
void build_muscle_fields(const Face& face, const RigOptions& options, Rig* out) {
  Rig& rig = *out;
  const Mesh& skin = face.meshes[rig.skin_mesh];
  const FpLookup lookup = face.fp_lookup();
  const auto& table = muscle_table(options.variant);

  // Muscles. Full contraction: kFullContraction (fba/muscles/muscle_table.h),
  // the recognition criterion too (tests/support/muscle_recognition.h). A linear field is
  // faded towards its cuts (fade_field_at_cuts); otherwise the fields keep
  // their analytic falloff, which reaches 0 at the zone's edge (the cone, Rf,
  // the ellipsoid's rim): a Laplacian smoothing of the deltas folded the skin
  // of irregular meshes and turned sphincter deltas near the epicentre away
  // from it. Every field is relaxed until no triangle folds up to kFoldMargin
  // times full contraction (relax_field_folds).
  constexpr double kFoldMargin = 1.25;
  constexpr double kFadeWidth = 2.0;
  constexpr int kFoldIterations = 400;
  constexpr double kMinApproach = 0.25;
  // A brow muscle whose pull points away from the lids by more than this
  // cosine raises the brow (frontalis; the corrugator pulls across).
  constexpr double kAwayFromLids = 0.5;
  // ... or pulls nearly straight up the face (+Y) by more than this cosine.
  constexpr double kStraightUp = 0.9;
  // The skin normal the brow fields slide along: over a ball of this share
  // of the muscle length (slide_field_on_skin).
  constexpr double kSheetRadius = 0.1;
  // The brow skin the upper-lid band takes (beside the eye corners, above the
  // lid's fold line): the brow muscles may move it (fba/muscles/brow_zone.h).
  const std::vector<char> brow_skin = brow_skin_in_lid_band(face, skin, rig.regions);
  const std::vector<char> brow_line = above_brow_line(face, skin);
  for (int mi = 0; mi < kNumMuscles; ++mi) {
    const MuscleDef& def = table[mi];
    std::array<glm::dvec3, 3> k;
    if (const Status s = placed_key_points(def, lookup, &k); !s) {
      rig.notes.push_back(std::string(def.name) + ": left out, " + s.message);
      continue;
    }
    if (def.kind == MuscleKind::kLinear) {
      MuscleInstance inst;
      inst.def = mi;
      inst.kind = def.kind;
      inst.linear = make_linear_muscle(k[0], k[1], k[2]);
      inst.paper_zone = paper_zone(skin, inst.linear);
      DisplacementField f;
      f.name = def.name;
      f.kind = FieldKind::kMuscle;
      f.muscle = mi;
      FieldPart part;
      part.mesh = rig.skin_mesh;
      const std::vector<char>* also = def.cut == ZoneCut::kAboveEyes ? &brow_skin : nullptr;
      for (std::uint32_t v : compute_zone(skin, rig.skin_topology, rig.regions, inst.linear, def.cut, def.side, also)) {
        const glm::dvec3 d = displacement(inst.linear, glm::dvec3(skin.positions[v]));
        if (glm::length(d) <= 0.0) continue;
        part.vertices.push_back(v);
        part.deltas.push_back(glm::vec3(d));
      }
      if (part.vertices.empty()) rig.notes.push_back(std::string(def.name) + ": empty zone");
      {
        // The cut: vertices of the paper's zone that the muscle's zone leaves out.
        // The other lip (across the mouth from the muscle's own side) is not a
        // cut to fade towards: the field moves its own lip fully up to the
        // opening, and at the commissure, where the lips join, the other lip is
        // carried along by a ramp (carry_field_across_commissure); fading
        // towards it zeroed exactly the lip corners the corner muscles move.
        // Every other cut (the lids, unconnected islands) fades: kFadeWidth
        // times as wide as the largest cut vertex would move at full
        // contraction, so a raised-cosine ramp of width W (slope at most
        // π/(2W)) compresses skin pulled towards the cut by at most π/4 < 1.
        // Carried across: only the corner muscles, whose insertion is a lip
        // corner (zygomaticus major, depressor anguli oris); the others raise
        // or lower their own lip and fade towards the other one.
        const bool corner_muscle = is_lip_corner_insertion(def.key[1]);
        const Region other = !corner_muscle                    ? Region::kNone
                             : def.cut == ZoneCut::kAboveMouth ? Region::kLowerLip
                             : def.cut == ZoneCut::kBelowMouth ? Region::kUpperLip
                                                               : Region::kNone;
        std::vector<char> in(skin.positions.size(), 0);
        for (std::uint32_t v : part.vertices) in[rig.skin_topology.canon(v)] = 1;
        std::vector<std::uint32_t> cut, across;
        std::vector<glm::vec3> across_deltas;
        double cut_max = 0.0, across_max = 0.0, zone_max = 0.0;
        for (const glm::vec3& d : part.deltas) zone_max = std::max(zone_max, static_cast<double>(glm::length(d)));
        for (std::uint32_t v : inst.paper_zone) {
          if (in[rig.skin_topology.canon(v)]) continue;
          const glm::dvec3 d = displacement(inst.linear, glm::dvec3(skin.positions[v]));
          if (other != Region::kNone && rig.regions.label[v] == other) {
            if (rig.skin_topology.component[v] < 0 || !(glm::length(d) > 0.0)) continue;
            across.push_back(v);
            across_deltas.push_back(glm::vec3(d));
            across_max = std::max(across_max, glm::length(d));
            continue;
          }
          cut.push_back(v);
          cut_max = std::max(cut_max, glm::length(d));
        }
        const double full = kFadeWidth * full_contraction(inst.linear);
        // Skin pulled away from a cut stretches and cannot fold: the ramp's
        // width only bounds the compression of skin pulled towards the cut, so
        // it scales with how much the pull (IP -> AP) points at the cut (the
        // cut vertices' centroid seen from IP), down to kMinApproach of it.
        // (Frontalis pulls the brows up, away from the lids: the brows move
        // fully instead of sitting in a ramp as wide as the brow's lift.)
        // Only for the brow muscles: the cheek muscles, pulled away from the
        // lips, stretched the skin at the narrower ramp (MediaPipe's puff_cheek
        // fell back to its deformer).
        double approach = 1.0, away = 0.0;
        if (!cut.empty() && def.cut == ZoneCut::kAboveEyes) {
          glm::dvec3 centroid(0.0);
          for (std::uint32_t v : cut) centroid += glm::dvec3(skin.positions[v]);
          centroid /= static_cast<double>(cut.size());
          const glm::dvec3 to_cut = centroid - k[1], pull = k[0] - k[1];
          if (glm::length(to_cut) > 0.0 && glm::length(pull) > 0.0)
          {
            away = glm::dot(glm::normalize(to_cut), glm::normalize(pull));
            approach = std::clamp(away, kMinApproach, 1.0);
          }
        }
        if (zone_max > 0.0 && across_max > 0.0)
          carry_field_across_commissure(skin, rig.skin_topology, rig.regions, other, across, across_deltas,
                                        full * across_max / zone_max, &part.vertices, &part.deltas);
        double fade_width = approach * full * cut_max / zone_max;
        // A brow muscle pulling away from the lids (frontalis: up) ramps its
        // field linearly over the whole skin between the lid's fold line and
        // the brow line (ramp_field_to_brow, fba/muscles/brow_zone.h): the
        // brow FPs and the forehead move fully, the skin between brow and lid
        // stretches evenly (as the brow deformers do), the lid stays. A ramp
        // as narrow as the brow's lift left the brow FPs in it (Song:
        // frontalis_inner at 9% of its peak) or stretched the skin next to the
        // lid (0.82 at a tenth of the range). The other cut vertices (not
        // lid) keep the fade below.
        // A brow muscle raises the brow when its pull (IP -> AP) points away
        // from the lids (the cut's centroid, cosine kAwayFromLids) or straight
        // up the face (+Y, the brow FAPs' axis, cosine kStraightUp): Song's
        // inner and outer frontalis pull up (0.96 / 0.99) but the lid cut lies
        // below and lateral of 4.1 / 4.5 (0.45 / 0.50 away from it); without
        // the ramp they stretched the skin beside the inner eye corner by 0.80
        // at a tenth of the range. (cgal-head's inner frontalis, pulling back
        // up its sloping forehead at 0.77, stays below kStraightUp; with the
        // ramp its inner brow FPs got 58% / 52% of their fields' peaks, a
        // left/right split. Frontalis major/outer are attached straight up,
        // make_corrected: 1.00.)
        double up = 0.0;
        if (glm::length(k[0] - k[1]) > 0.0) up = glm::normalize(k[0] - k[1]).y;
        if (def.cut == ZoneCut::kAboveEyes && (away < -kAwayFromLids || up > kStraightUp) && zone_max > 0.0 && cut_max > 0.0 &&
            !brow_line.empty()) {
          slide_field_on_skin(skin, rig.skin_topology, part.vertices, kSheetRadius * glm::length(k[0] - k[1]), &part.deltas);
          const std::vector<double> section = brow_section_weights(face, skin, k[1]);
          if (!section.empty())
            for (size_t i = 0; i < part.vertices.size(); ++i) part.deltas[i] *= static_cast<float>(section[part.vertices[i]]);
          std::vector<std::uint32_t> lid_cut, other_cut;
          double other_max = 0.0;
          for (std::uint32_t v : cut) {
            if (is_lid(rig.regions.label[v])) {
              lid_cut.push_back(v);
            } else {
              other_cut.push_back(v);
              other_max = std::max(other_max, glm::length(displacement(inst.linear, glm::dvec3(skin.positions[v]))));
            }
          }
          ramp_field_to_brow(skin, rig.skin_topology, part.vertices, lid_cut, brow_line, &part.deltas);
          cut.swap(other_cut);
          cut_max = other_max;
          fade_width = approach * full * cut_max / zone_max;
        }
        // A cheek muscle pulling its insertion towards the lower lid (the
        // cheek raiser, Cheek Sup: FAPs 41/42) fades over the whole skin
        // between its insertion and that cut, so the lifted cheek compresses
        // evenly below the lid instead of in the ring of triangles next to it
        // (the analytic field near AP, beside the lid, is small, so the width
        // above is a fraction of that gap).
        if (def.cut == ZoneCut::kBelowEyes && zone_max > 0.0 && cut_max > 0.0 && !part.vertices.empty()) {
          glm::dvec3 centroid(0.0);
          for (std::uint32_t v : cut) centroid += glm::dvec3(skin.positions[v]);
          centroid /= static_cast<double>(cut.size());
          const glm::dvec3 to_cut = centroid - k[1], pull = k[0] - k[1];
          const bool towards = glm::length(to_cut) > 0.0 && glm::length(pull) > 0.0 &&
                               glm::dot(glm::normalize(to_cut), glm::normalize(pull)) > 0.5;
          if (towards) {
            std::vector<std::uint32_t> seeds;
            for (std::uint32_t v : cut) seeds.push_back(rig.skin_topology.canon(v));
            std::vector<char> in_c(skin.positions.size(), 0);
            for (std::uint32_t v : part.vertices) in_c[rig.skin_topology.canon(v)] = 1;
            const std::vector<double> g = geodesic_distances(skin, rig.skin_topology, in_c, seeds,
                                                             std::numeric_limits<double>::infinity());
            std::uint32_t ip = part.vertices[0];
            for (std::uint32_t v : part.vertices)
              if (glm::length(glm::dvec3(skin.positions[v]) - k[1]) < glm::length(glm::dvec3(skin.positions[ip]) - k[1]))
                ip = v;
            const double to_ip = g[rig.skin_topology.canon(ip)];
            if (std::isfinite(to_ip)) fade_width = std::max(fade_width, to_ip);
          }
        }
        if (zone_max > 0.0 && cut_max > 0.0)
          fade_field_at_cuts(skin, rig.skin_topology, part.vertices, cut, fade_width, &part.deltas);
      }
      // A muscle lying in the skin over the bone (levator labii superioris
      // alaeque nasi) draws the skin along its surface: its field is turned
      // towards the skin's mean plane under it (fba/muscles/skin_plane.h).
      if (def.in_skin_plane)
        turn_field_into_plane(field_skin_normal(skin, rig.skin_topology, part.vertices, part.deltas), kMaxSkinPlaneTurn,
                              &part.deltas);
      relax_field_folds(rig.skin_topology, skin.triangles, skin.positions, part.vertices,
                        full_contraction(inst.linear), kFoldMargin, kFoldIterations, &part.deltas);
      if (def.cut == ZoneCut::kAboveEyes) {
        // The brow sections leave vertices of the cone still: not in the zone.
        size_t kept = 0;
        for (size_t i = 0; i < part.vertices.size(); ++i)
          if (glm::length(part.deltas[i]) > 0.0) {
            part.vertices[kept] = part.vertices[i];
            part.deltas[kept++] = part.deltas[i];
          }
        part.vertices.resize(kept);
        part.deltas.resize(kept);
      }
      f.parts.push_back(std::move(part));
      inst.field = static_cast<int>(rig.fields.size());
      add_field(&rig, std::move(f));
      rig.muscles.push_back(std::move(inst));
    } else {
      const bool split = def.cut == ZoneCut::kEyelids;
      const SphincterMuscle sm = make_sphincter_muscle(k[0], k[1], k[2], def.reach, def.corner_power, def.across,
                                                        glm::dvec3(0.0, 0.0, def.protrusion));
      // The eye opening the halves close (fba/muscles/eyelid_closure.h): corners and lid FPs.
      const bool left_eye = def.side == Side::kLeft;
      const FpId eye_fps[4] = {left_eye ? FpId{3, 7} : FpId{3, 12}, left_eye ? FpId{3, 11} : FpId{3, 8},
                               left_eye ? FpId{3, 1} : FpId{3, 2}, left_eye ? FpId{3, 3} : FpId{3, 4}};
      bool have_eye = split;
      for (FpId id : eye_fps) have_eye = have_eye && face.has_fp(id);
      if (split && !have_eye)
        rig.notes.push_back(std::string(def.name) + ": no eye corners or lid FPs, Waters' radial pull closes the lids");
      for (SphincterHalf half : split ? std::vector<SphincterHalf>{SphincterHalf::kUpper, SphincterHalf::kLower}
                                      : std::vector<SphincterHalf>{SphincterHalf::kWhole}) {
        MuscleInstance inst;
        inst.def = mi;
        inst.kind = def.kind;
        inst.half = half;
        inst.sphincter = sm;
        inst.paper_zone = paper_zone(skin, sm);
        DisplacementField f;
        f.name = def.name;
        if (half != SphincterHalf::kWhole) {
          // "orbicularis_oculi_l" -> "orbicularis_oculi_upper_l"
          const std::string base(def.name);
          const size_t cut = base.rfind('_');
          f.name = base.substr(0, cut) + (half == SphincterHalf::kUpper ? "_upper" : "_lower") + base.substr(cut);
        }
        f.kind = FieldKind::kMuscle;
        f.muscle = mi;
        FieldPart part;
        part.mesh = rig.skin_mesh;
        EyelidMargin margin;
        if (have_eye && half != SphincterHalf::kWhole)
          margin = make_eyelid_margin(face.fp_position(eye_fps[0]), face.fp_position(eye_fps[1]),
                                      face.fp_position(eye_fps[half == SphincterHalf::kUpper ? 2 : 3]));
        const bool lid_model = margin.half_width > 0.0 && margin.height > 0.0;
        if (have_eye && half != SphincterHalf::kWhole && !lid_model)
          rig.notes.push_back(f.name + ": lid FP not between the eye corners, Waters' radial pull closes the lid");
        for (std::uint32_t v : compute_zone(skin, rig.skin_topology, rig.regions, sm, half, def.cut, def.side)) {
          // The zone tells the halves apart (by the lid labels when the face has them);
          // a lid half closes its lid across the eye (fba/muscles/eyelid_closure.h).
          const glm::dvec3 p(skin.positions[v]);
          const glm::dvec3 d = lid_model ? lid_closing_displacement(sm, margin, p) : displacement(sm, p, SphincterHalf::kWhole);
          if (glm::length(d) <= 0.0) continue;
          part.vertices.push_back(v);
          part.deltas.push_back(glm::vec3(d));
        }
        if (part.vertices.empty()) rig.notes.push_back(f.name + ": empty zone");
        // A lid half is shaped for closing the eye alone (its FP crossing the
        // whole opening, FAP 19 at 1024 IRISD), more than a quarter of b.
        double full_sm = full_contraction(sm);
        if (lid_model)
          full_sm = std::max(full_sm, glm::length(glm::dvec3(face.fp_position(eye_fps[2]) - face.fp_position(eye_fps[3]))));
        relax_field_folds(rig.skin_topology, skin.triangles, skin.positions, part.vertices, full_sm, kFoldMargin,
                          kFoldIterations, &part.deltas);
        f.parts.push_back(std::move(part));
        inst.field = static_cast<int>(rig.fields.size());
        add_field(&rig, std::move(f));
        rig.muscles.push_back(std::move(inst));
      }
    }
  }
}

// Returns whether the face has a jaw (else its weights are 0 and a note says why).
bool find_jaw(const Face& face, Rig* out) {
  Rig& rig = *out;
  const Mesh& skin = face.meshes[rig.skin_mesh];
  std::string jaw_note;
  bool have_jaw = false;
  if (Status s = detect_jaw(face, rig.skin_mesh, rig.skin_topology, rig.regions, rig.fapu, &rig.jaw, &jaw_note); s) {
    have_jaw = true;
    if (!jaw_note.empty()) rig.notes.push_back(jaw_note);
  } else {
    rig.notes.push_back("no jaw: " + s.message);
    rig.jaw.weight.assign(skin.positions.size(), 0.0f);
  }
  return have_jaw;
}

// The head, jaw and eyeball joints, and the chin's place on the jaw.
void place_joints(const Face& face, bool have_jaw, Rig* out) {
  Rig& rig = *out;
  const Mesh& skin = face.meshes[rig.skin_mesh];
  glm::vec3 head_pivot(0.0f);
  if (face.has_fp({7, 1})) {
    head_pivot = face.fp_position({7, 1});
  } else {
    // Top of the spine: on the midline at the height of the chin, as deep as the
    // ear lobes (or half a mouth width behind the jaw corners).
    float y = face.has_fp({2, 1}) ? face.fp_position({2, 1}).y : mesh_centre(skin).y;
    float z = mesh_centre(skin).z;
    if (face.has_fp({10, 7}) && face.has_fp({10, 8}))
      z = 0.5f * (face.fp_position({10, 7}).z + face.fp_position({10, 8}).z);
    else if (face.has_fp({2, 13}) && face.has_fp({2, 14}))
      z = 0.5f * (face.fp_position({2, 13}).z + face.fp_position({2, 14}).z) - 0.5f * static_cast<float>(rig.fapu.mw0);
    head_pivot = glm::vec3(0.0f, y, z);
    rig.notes.push_back("7.1 estimated on the midline at chin height, ear-lobe depth");
  }
  rig.joints[kJointHead] = Joint{"head", -1, head_pivot};
  rig.joints[kJointJaw] = Joint{"jaw", kJointHead, glm::vec3(0.0f, rig.jaw.pivot.y, rig.jaw.pivot.z)};
  const FpId pupils[2] = {{3, 5}, {3, 6}};
  const MeshRole eye_roles[2] = {MeshRole::kEyeLeft, MeshRole::kEyeRight};
  for (int e = 0; e < 2; ++e) {
    glm::vec3 c(0.0f);
    const int em = face.find_mesh(eye_roles[e]);
    if (em >= 0 && !face.meshes[em].positions.empty())
      c = mesh_centre(face.meshes[em]);
    else if (face.has_fp(pupils[e]))
      c = face.fp_position(pupils[e]) - glm::vec3(0.0f, 0.0f, 0.19f * static_cast<float>(rig.fapu.es0));
    rig.joints[kJointEyeL + e] = Joint{e == 0 ? "eye_l" : "eye_r", kJointHead, c};
  }
  if (have_jaw && face.has_fp({2, 1})) {
    const glm::vec3 chin = face.fp_position({2, 1});
    rig.jaw_chin_yz = glm::vec2(chin.y - rig.joints[kJointJaw].pivot.y, chin.z - rig.joints[kJointJaw].pivot.z);
    const int d21 = fp_dense_index({2, 1});
    if (rig.fp_mesh[d21] == rig.skin_mesh) rig.jaw_chin_weight = rig.jaw.weight[rig.fp_vertex[d21]];
  }
}

// Per-mesh skinning: the skin (and what follows it) blends head and jaw; eyes,
// teeth and tongue follow one joint.
void bind_skins(const Face& face, Rig* out) {
  Rig& rig = *out;
  rig.skins.resize(face.meshes.size());
  for (size_t m = 0; m < face.meshes.size(); ++m) {
    MeshSkin& sk = rig.skins[m];
    switch (face.meshes[m].role) {
      case MeshRole::kSkin: {
        sk.single_joint = -1;
        sk.influences.resize(face.meshes[m].positions.size());
        for (size_t v = 0; v < sk.influences.size(); ++v) {
          const float w = static_cast<int>(m) == rig.skin_mesh ? rig.jaw.weight[v] : 0.0f;
          SkinInfluence& in = sk.influences[v];
          in.joint = {static_cast<std::uint8_t>(kJointHead), static_cast<std::uint8_t>(kJointJaw), 0, 0};
          in.weight = glm::vec4(1.0f - w, w, 0.0f, 0.0f);
        }
        break;
      }
      case MeshRole::kEyeLeft: sk.single_joint = kJointEyeL; break;
      case MeshRole::kEyeRight: sk.single_joint = kJointEyeR; break;
      case MeshRole::kTeethLower:
      case MeshRole::kTongue: sk.single_joint = kJointJaw; break;
      case MeshRole::kTeethUpper: sk.single_joint = kJointHead; break;
      case MeshRole::kOther:
        if (!rig.skin_bindings[m].empty()) {
          sk.single_joint = -1;
          sk.influences.resize(face.meshes[m].positions.size());
          const SkinBinding& b = rig.skin_bindings[m];
          for (size_t v = 0; v < sk.influences.size(); ++v) {
            float w = 0.0f;
            for (std::uint32_t k = b.start[v]; k < b.start[v + 1]; ++k) w += b.weight[k] * rig.jaw.weight[b.skin[k]];
            w = std::clamp(w, 0.0f, 1.0f);  // a weighted sum may round past 1
            sk.influences[v].joint = {static_cast<std::uint8_t>(kJointHead), static_cast<std::uint8_t>(kJointJaw), 0, 0};
            sk.influences[v].weight = glm::vec4(1.0f - w, w, 0.0f, 0.0f);
          }
        } else {
          sk.single_joint = kJointHead;
        }
        break;
    }
  }
}

}  // namespace

// Based on: DESIGN.md "The face rig" (Wang summation: every muscle is its field
// on the neutral mesh) and paper §4.2-4.3; joint placement as stated in rig.h.
Status build_rig(const Face& face, const RigOptions& options, Rig* out) {
  Rig rig;
  rig.variant = options.variant;
  if (Status s = set_up_skin(face, &rig); !s) return s;
  bind_fp_vertices(face, &rig);
  bind_followers(face, &rig);
  build_muscle_fields(face, options, &rig);
  const bool have_jaw = find_jaw(face, &rig);
  place_joints(face, have_jaw, &rig);
  bind_skins(face, &rig);
  if (Status s = calibrate_fap_mapping(face, options, &rig); !s) return s;
  *out = std::move(rig);
  return Status::success();
}

}  // namespace fba
