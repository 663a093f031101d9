// Muscles: the printed and corrected tables, Waters' linear and sphincter fields,
// and the zones on a real face (direction of pull, cuts at the mouth and eyes,
// no flipped triangle at full contraction).
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "fba/mapping/animate.h"
#include "tests/support/face_variants.h"
#include "fba/muscles/influence_zone.h"
#include "fba/muscles/linear_muscle.h"
#include "fba/face/mesh_topology.h"
#include "fba/muscles/muscle_table.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/fold_test.h"
#include "fba/rig/rig.h"
#include "fba/muscles/skin_plane.h"
#include "fba/muscles/sphincter_muscle.h"
#include "tests/support/rig_test_faces.h"

namespace fba {
namespace {

double coef_of(const FpCombination& c, FpId id) {
  for (int i = 0; i < c.count; ++i)
    if (c.fp[i] == id) return c.coef[i];
  return 0.0;
}

// The paper's 31 and levator labii superioris alaeque nasi (right, left).
TEST(MuscleTable, ThirtyThreeUniqueMusclesInBothVariants) {
  for (MuscleVariant v : {MuscleVariant::kPaper, MuscleVariant::kCorrected}) {
    const auto& t = muscle_table(v);
    std::set<std::string> names;
    int linear = 0, sphincter = 0;
    for (const MuscleDef& m : t) {
      names.insert(m.name);
      (m.kind == MuscleKind::kLinear ? linear : sphincter)++;
      for (const FpCombination& k : m.key) {
        double sum = 0;
        for (int i = 0; i < k.count; ++i) {
          EXPECT_TRUE(is_valid_fp(k.fp[i])) << m.name;
          sum += k.coef[i];
        }
        EXPECT_NEAR(sum, 1.0, 1e-12) << m.name << " " << to_string(k);  // an affine point
      }
    }
    EXPECT_EQ(names.size(), 33u);
    EXPECT_EQ(linear, 30);
    EXPECT_EQ(sphincter, 3);
  }
  for (int i = 0; i < kNumMuscles; ++i)
    EXPECT_STREQ(muscle_table(MuscleVariant::kPaper)[i].name, muscle_table(MuscleVariant::kCorrected)[i].name);
}

TEST(MuscleTable, PaperRowsAsPrinted) {
  const auto& t = muscle_table(MuscleVariant::kPaper);
  const MuscleDef& fi = t[find_muscle("frontalis_inner_r")];  // 11.1 + 1/6 (11.2 - 11.1), 4.2, 4.2 + 1/2 (4.4 - 4.2)
  EXPECT_NEAR(coef_of(fi.key[0], {11, 1}), 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(coef_of(fi.key[0], {11, 2}), 1.0 / 6.0, 1e-12);
  EXPECT_EQ(fi.key[1].count, 1);
  EXPECT_EQ(fi.key[1].fp[0], (FpId{4, 2}));
  EXPECT_NEAR(coef_of(fi.key[2], {4, 4}), 0.5, 1e-12);
  const MuscleDef& zm = t[find_muscle("zygomaticus_major_l")];  // 5.3, 2.8, 9.15
  EXPECT_EQ(zm.key[0].fp[0], (FpId{5, 3}));
  EXPECT_EQ(zm.key[1].fp[0], (FpId{2, 8}));
  EXPECT_EQ(zm.key[2].fp[0], (FpId{9, 15}));
  const MuscleDef& me = t[find_muscle("mentalis_r")];  // 2.1 + 1/2 (2.1 - 2.12): as printed (crosses the midline)
  EXPECT_NEAR(coef_of(me.key[0], {2, 1}), 1.5, 1e-12);
  EXPECT_NEAR(coef_of(me.key[0], {2, 12}), -0.5, 1e-12);
  // Cheek Inf left: AP = K + 1/2 (K - 2.11), K = 5.1 + (5.1 - 8.2) -> 3*5.1 - 1.5*8.2 - 0.5*2.11.
  const MuscleDef& ci = t[find_muscle("cheek_inf_l")];
  EXPECT_NEAR(coef_of(ci.key[0], {5, 1}), 3.0, 1e-12);
  EXPECT_NEAR(coef_of(ci.key[0], {8, 2}), -1.5, 1e-12);
  EXPECT_NEAR(coef_of(ci.key[0], {2, 11}), -0.5, 1e-12);
  // The right cheek rows mirror the left with the even FPs.
  const MuscleDef& cr = t[find_muscle("cheek_inf_r")];
  EXPECT_NEAR(coef_of(cr.key[0], {5, 2}), 3.0, 1e-12);
  EXPECT_NEAR(coef_of(cr.key[0], {2, 12}), -0.5, 1e-12);
  const MuscleDef& oo = t[find_muscle("orbicularis_oculi_l")];  // 3.7, 3.9, 1/2 (3.7 + 3.11)
  EXPECT_EQ(oo.kind, MuscleKind::kSphincter);
  EXPECT_NEAR(coef_of(oo.key[2], {3, 11}), 0.5, 1e-12);
}

TEST(MuscleTable, CorrectedChangesOnlyTheDocumentedRows) {
  const std::set<std::string> changed = {"zygomaticus_major_r", "zygomaticus_major_l", "depressor_anguli_oris_r",
                                         "depressor_anguli_oris_l", "mentalis_r", "mentalis_l", "cheek_inf_r",
                                         "cheek_inf_l", "cheek_center_r", "cheek_center_l", "cheek_sup_r", "cheek_sup_l",
                                         "orbicularis_oculi_r", "orbicularis_oculi_l", "risorius_r", "risorius_l",
                                         "nasalis_r", "nasalis_l", "orbicularis_oris"};
  for (int i = 0; i < kNumMuscles; ++i) {
    const MuscleDef& p = muscle_table(MuscleVariant::kPaper)[i];
    const MuscleDef& c = muscle_table(MuscleVariant::kCorrected)[i];
    bool same = true;
    for (int k = 0; k < 3; ++k) same = same && to_string(p.key[k]) == to_string(c.key[k]);
    EXPECT_EQ(!same, changed.count(p.name) == 1) << p.name;
  }
  // Mentalis now attaches on its own side (2.12 is right, x < 0).
  const MuscleDef& me = muscle_table(MuscleVariant::kCorrected)[find_muscle("mentalis_r")];
  EXPECT_NEAR(coef_of(me.key[0], {2, 12}), 0.5, 1e-12);
  EXPECT_EQ(muscle_table(MuscleVariant::kCorrected)[find_muscle("zygomaticus_major_l")].key[1].fp[0], (FpId{8, 3}));
}

// The corner muscles' insertion test: one lip corner, or a point between the
// inner and the outer corner of one side (the risorius's modiolus, ½(2.4 + 8.3));
// not a mix of the two sides, a negative weight, a sum other than 1 or any
// other FP. The corrected risorius inserts at the modiolus and attaches at its
// height, 0.4 mouth widths lateral; the orbicularis oris's ring passes through it.
TEST(MuscleTable, LipCornerInsertion) {
  EXPECT_TRUE(is_lip_corner_insertion(P(8, 3)));
  EXPECT_TRUE(is_lip_corner_insertion(P(2, 5)));
  EXPECT_TRUE(is_lip_corner_insertion((P(2, 4) + P(8, 3)) / 2));
  EXPECT_TRUE(is_lip_corner_insertion(P(8, 4) / 4 + 3 * P(2, 5) / 4));
  EXPECT_FALSE(is_lip_corner_insertion((P(2, 4) + P(8, 4)) / 2));
  EXPECT_FALSE(is_lip_corner_insertion(2 * P(8, 3) - P(2, 4)));
  EXPECT_FALSE(is_lip_corner_insertion(P(8, 3) / 2));
  EXPECT_FALSE(is_lip_corner_insertion(P(2, 2)));
  EXPECT_FALSE(is_lip_corner_insertion((P(8, 3) + P(5, 1)) / 2));
  const MuscleDef& ris = muscle_table(MuscleVariant::kCorrected)[find_muscle("risorius_l")];
  EXPECT_TRUE(is_lip_corner_insertion(ris.key[1]));
  EXPECT_NEAR(coef_of(ris.key[1], {2, 4}), 0.5, 1e-12);
  EXPECT_NEAR(coef_of(ris.key[1], {8, 3}), 0.5, 1e-12);
  EXPECT_NEAR(coef_of(ris.key[0], {8, 3}), 0.7, 1e-12);
  EXPECT_NEAR(coef_of(ris.key[0], {8, 4}), -0.2, 1e-12);
  // The orbicularis oris's ring passes through the modioli: semi-major point
  // ½(2.4 + 8.3), epicentre the middle of both sides' corners.
  const MuscleDef& oris = muscle_table(MuscleVariant::kCorrected)[find_muscle("orbicularis_oris")];
  EXPECT_NEAR(coef_of(oris.key[0], {2, 4}), 0.5, 1e-12);
  EXPECT_NEAR(coef_of(oris.key[0], {8, 3}), 0.5, 1e-12);
  for (const FpId f : {FpId{2, 4}, FpId{8, 3}, FpId{2, 5}, FpId{8, 4}}) EXPECT_NEAR(coef_of(oris.key[2], f), 0.25, 1e-12);
}

// placed_key_points: the printed formulas, then the placement rules. Cheek Sup
// (vertical_pull) attaches straight above 5.3 at |5.3 - 5.1|, whatever the
// cheek line's slant; the nasalis (compressor) attaches midway between the
// nostril borders, so it pulls 9.1 along -X. A row without a rule keeps its
// evaluated points; a missing FP is an error.
TEST(MuscleTable, PlacedKeyPoints) {
  const std::map<std::pair<int, int>, glm::dvec3> fps = {
      {{5, 1}, {3.0, -2.0, 1.0}}, {{5, 3}, {4.0, 1.0, 2.0}}, {{9, 1}, {1.0, 0.0, 2.0}},
      {{9, 2}, {-1.0, 0.0, 2.0}}, {{9, 5}, {0.6, -0.5, 2.2}}};
  const FpLookup lookup = [&](FpId id) -> std::optional<glm::dvec3> {
    const auto it = fps.find({id.group, id.index});
    if (it == fps.end()) return std::nullopt;
    return it->second;
  };
  const MuscleDef& sup = muscle_table(MuscleVariant::kCorrected)[find_muscle("cheek_sup_l")];
  ASSERT_TRUE(sup.vertical_pull);
  std::array<glm::dvec3, 3> k;
  ASSERT_TRUE(placed_key_points(sup, lookup, &k));
  const double len = std::sqrt(1.0 + 9.0 + 1.0);  // |5.3 - 5.1|
  EXPECT_NEAR(glm::length(k[0] - (glm::dvec3(4.0, 1.0, 2.0) + glm::dvec3(0.0, len, 0.0))), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(k[1] - glm::dvec3(4.0, 1.0, 2.0)), 0.0, 1e-12);
  // The paper's row has no placement rule: its attachment stays on the printed formula.
  const MuscleDef& paper_sup = muscle_table(MuscleVariant::kPaper)[find_muscle("cheek_sup_l")];
  EXPECT_FALSE(paper_sup.vertical_pull);
  const MuscleDef& nas = muscle_table(MuscleVariant::kCorrected)[find_muscle("nasalis_l")];
  ASSERT_TRUE(placed_key_points(nas, lookup, &k));
  EXPECT_NEAR(glm::length(k[0] - glm::dvec3(0.0, 0.0, 2.0)), 0.0, 1e-12);
  const glm::dvec3 pull = glm::normalize(k[0] - k[1]);
  EXPECT_NEAR(pull.x, -1.0, 1e-12);
  // 9.7 is missing here: the printed nasalis cannot be placed.
  const MuscleDef& paper_nas = muscle_table(MuscleVariant::kPaper)[find_muscle("nasalis_l")];
  EXPECT_FALSE(placed_key_points(paper_nas, lookup, &k));
}

// Levator labii superioris alaeque nasi (not in the paper's 31: raise_nose,
// FAP 63): the corrected row attaches straight above the ala 9.1 at |9.7 - 9.1|
// (vertical_pull), so the pair pulls the nose up rather than along the chord
// into the nose bone; the paper variant's row keeps 9.7.
TEST(MuscleTable, LevatorAlaequeNasiPullsTheAlaUp) {
  const std::map<std::pair<int, int>, glm::dvec3> fps = {
      {{9, 1}, {1.0, 0.0, 2.0}}, {{9, 7}, {0.4, 3.0, 1.0}}, {{9, 3}, {0.0, 0.2, 3.0}}, {{8, 1}, {0.0, -1.0, 2.5}}};
  const FpLookup lookup = [&](FpId id) -> std::optional<glm::dvec3> {
    const auto it = fps.find({id.group, id.index});
    if (it == fps.end()) return std::nullopt;
    return it->second;
  };
  const int i = find_muscle("levator_labii_superioris_alaeque_nasi_l");
  ASSERT_GE(i, 0);
  ASSERT_GE(find_muscle("levator_labii_superioris_alaeque_nasi_r"), 0);
  std::array<glm::dvec3, 3> k;
  ASSERT_TRUE(placed_key_points(muscle_table(MuscleVariant::kCorrected)[i], lookup, &k));
  const double len = std::sqrt(0.36 + 9.0 + 1.0);  // |9.7 - 9.1|
  EXPECT_NEAR(glm::length(k[0] - glm::dvec3(1.0, len, 2.0)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(k[1] - glm::dvec3(1.0, 0.0, 2.0)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(k[2] - glm::dvec3(0.0, -0.4, 2.75)), 0.0, 1e-12);  // 1/2 (9.3 + 8.1)
  ASSERT_TRUE(placed_key_points(muscle_table(MuscleVariant::kPaper)[i], lookup, &k));
  EXPECT_NEAR(glm::length(k[0] - glm::dvec3(0.4, 3.0, 1.0)), 0.0, 1e-12);
}

TEST(LinearMuscle, WatersFieldShape) {
  // AP at the origin, IP at (1,0,0), RP seen from AP at 65 degrees.
  const LinearMuscle m = make_linear_muscle({0, 0, 0}, {1, 0, 0}, {0.4, 0.858, 0});
  const double alpha = std::atan2(0.858, 0.4);
  EXPECT_DOUBLE_EQ(m.rs, 1.0);
  EXPECT_NEAR(m.rf, 1.35, 1e-12);
  EXPECT_NEAR(m.alpha, alpha, 1e-12);
  // Nearly collinear key points: the cone opens to the minimum angle.
  EXPECT_NEAR(make_linear_muscle({0, 0, 0}, {1, 0, 0}, {1, 0.01, 0}).alpha, kMinConeAngleRad, 1e-12);
  // Full pull (unit) towards AP at the insertion point.
  const glm::dvec3 at_ip = displacement(m, {1, 0, 0});
  EXPECT_NEAR(at_ip.x, -1.0, 1e-12);
  EXPECT_NEAR(glm::length(at_ip), 1.0, 1e-12);
  // Zero at AP, at Rf, and outside the cone; continuous through Rs.
  EXPECT_EQ(glm::length(displacement(m, {0, 0, 0})), 0.0);
  EXPECT_NEAR(glm::length(displacement(m, {1.35 - 1e-9, 0, 0})), 0.0, 1e-6);
  EXPECT_EQ(glm::length(displacement(m, {0.4, 1.0, 0})), 0.0);
  EXPECT_NEAR(glm::length(displacement(m, {1 - 1e-7, 0, 0})), glm::length(displacement(m, {1 + 1e-7, 0, 0})), 1e-5);
  // r rises towards Rs (the corrected formula; the printed one would fall).
  EXPECT_LT(glm::length(displacement(m, {0.3, 0, 0})), glm::length(displacement(m, {0.7, 0, 0})));
  // a falls off towards the cone's edge as Waters' cos(β/α·π/2): at β = α/2 and
  // |p − AP| = Rs, a·r = cos(π/4); zero at the edge.
  EXPECT_NEAR(glm::length(displacement(m, {std::cos(alpha / 2), std::sin(alpha / 2), 0})), std::cos(std::atan(1.0)), 1e-12);
  EXPECT_NEAR(glm::length(displacement(m, {std::cos(0.9999 * alpha), std::sin(0.9999 * alpha), 0})), 0.0, 1e-3);
  EXPECT_GT(glm::length(displacement(m, {1, 0.05, 0})), glm::length(displacement(m, {0.7, 0.7, 0})));
  EXPECT_FALSE(in_zone(m, {0.4, 0.9, 0}));
  // Degenerate key points influence nothing.
  const LinearMuscle d = make_linear_muscle({1, 1, 1}, {1, 1, 1}, {2, 2, 2});
  EXPECT_FALSE(in_zone(d, {1, 1, 1.5}));
}

// An n x n grid of unit squares in the z = 0 plane (vertex (i, j) = index j·n + i).
Mesh grid_mesh(int n) {
  Mesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.positions.emplace_back(static_cast<float>(i), static_cast<float>(j), 0.0f);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const unsigned a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  return m;
}

// fba/muscles/skin_plane.h: on a flat patch (the grid, normal +Z) a field
// pulling 30° into the skin turns by the 20° limit, one pulling 10° out of it
// lies in the plane afterwards, lengths kept; a delta along the normal and a
// zero delta stay. The weighted normal of the flat patch is +Z.
TEST(FieldShaping, TurnIntoSkinPlaneBoundsTheTurn) {
  const Mesh m = grid_mesh(6);
  MeshTopology topo;
  ASSERT_TRUE(build_topology(m, &topo));
  const double deg = 3.14159265358979323846 / 180.0;
  std::vector<std::uint32_t> vertices = {7, 8, 9, 14};
  std::vector<glm::vec3> deltas = {glm::vec3(0.0, std::cos(30 * deg), -std::sin(30 * deg)),
                                   2.0f * glm::vec3(std::cos(10 * deg), 0.0, std::sin(10 * deg)),
                                   glm::vec3(0.0, 0.0, 0.5), glm::vec3(0.0)};
  const glm::dvec3 n = field_skin_normal(m, topo, vertices, deltas);
  EXPECT_NEAR(std::abs(n.z), 1.0, 1e-9);
  const glm::dvec3 up(0.0, 0.0, n.z > 0 ? 1.0 : -1.0);
  turn_field_into_plane(up, kMaxSkinPlaneTurn, &deltas);
  EXPECT_NEAR(kMaxSkinPlaneTurn, 20 * deg, 1e-12);
  EXPECT_NEAR(glm::length(deltas[0]), 1.0, 1e-6);
  EXPECT_NEAR(deltas[0].z * up.z, -std::sin(10 * deg), 1e-6);  // 30° - 20° into the skin
  EXPECT_NEAR(deltas[0].x, 0.0, 1e-6);
  EXPECT_NEAR(glm::length(deltas[1]), 2.0, 1e-6);
  EXPECT_NEAR(deltas[1].z, 0.0, 1e-6);  // 10° out of it: into the plane
  EXPECT_GT(deltas[1].x, 0.0);
  EXPECT_NEAR(glm::length(deltas[2] - glm::vec3(0.0, 0.0, 0.5)), 0.0, 1e-7);
  EXPECT_EQ(deltas[3], glm::vec3(0.0));
  // An empty field has no plane; a zero normal changes nothing.
  EXPECT_EQ(field_skin_normal(m, topo, {}, {}), glm::dvec3(0.0));
  std::vector<glm::vec3> same = {glm::vec3(0.0, 1.0, -1.0)};
  turn_field_into_plane(glm::dvec3(0.0), kMaxSkinPlaneTurn, &same);
  EXPECT_EQ(same[0], glm::vec3(0.0, 1.0, -1.0));
}

TEST(FieldShaping, FadeRampsTheFieldOverTheBandFromTheCut) {
  const int n = 12;
  const Mesh m = grid_mesh(n);
  MeshTopology topo;
  ASSERT_TRUE(build_topology(m, &topo));
  std::vector<std::uint32_t> zone, cut;
  std::vector<glm::vec3> deltas;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t v = j * n + i;
      if (i >= 5) {
        zone.push_back(v);
        deltas.emplace_back(1.0f, 0.0f, 0.0f);
      } else if (i == 4) {
        cut.push_back(v);
      }
    }
  fade_field_at_cuts(m, topo, zone, cut, 3.0, &deltas);
  for (size_t k = 0; k < zone.size(); ++k) {
    const double g = m.positions[zone[k]].x - 4.0;  // path length from the cut column
    const double expect = g >= 3.0 ? 1.0 : 0.5 * (1.0 - std::cos(3.14159265358979 * g / 3.0));
    EXPECT_NEAR(deltas[k].x, expect, 1e-6) << "vertex " << zone[k];
  }
}

TEST(FieldShaping, RelaxationRemovesFoldsAndKeepsTheZone) {
  // A step: the right half moves left by up to 1.5 over a fixed left half, so the
  // column of triangles between them folds; relaxed, nothing folds at weight 1.
  const int n = 16;
  const Mesh m = grid_mesh(n);
  MeshTopology topo;
  ASSERT_TRUE(build_topology(m, &topo));
  std::vector<std::uint32_t> zone;
  std::vector<glm::vec3> deltas;
  for (int j = 0; j < n; ++j)
    for (int i = 8; i < n; ++i) {
      zone.push_back(j * n + i);
      deltas.emplace_back(-1.5f, 0.0f, 0.0f);
    }
  auto moved = [&](double w) {
    std::vector<glm::vec3> p = m.positions;
    for (size_t k = 0; k < zone.size(); ++k) p[zone[k]] += static_cast<float>(w) * deltas[k];
    return count_flipped_triangles(m.positions, p, m.triangles);
  };
  ASSERT_GT(moved(1.0), 0);
  const int left = relax_field_folds(topo, m.triangles, m.positions, zone, 1.5, 1.0, 400, &deltas);
  EXPECT_EQ(left, 0);
  EXPECT_EQ(moved(1.5 / 1.5), 0);
  double peak = 0;
  for (const glm::vec3& d : deltas) peak = std::max(peak, static_cast<double>(glm::length(d)));
  EXPECT_GT(peak, 0.3 * 1.5);  // the field is shaped, not wiped out
  // Full contraction is re-derived from the relaxed peak: no fold there either.
  EXPECT_EQ(moved(1.5 / peak), 0);
}

TEST(FieldShaping, RelaxationTurnsALoneVertexThatFoldsASliver) {
  // A one-vertex zone (c, the apex of the sliver a-b-c, 0.5 above its long
  // edge) pulled 0.7 towards the edge and sideways: the sliver folds, and no
  // scaling helps (full contraction is measured on the vertex itself). The
  // relaxation turns the delta by a few degrees instead.
  Mesh m;
  m.positions = {{0, 0, 0}, {4, 0, 0}, {2, 0.5f, 0}, {2, 2, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {2, 1, 3}};
  MeshTopology topo;
  ASSERT_TRUE(build_topology(m, &topo));
  const std::vector<std::uint32_t> zone = {2};
  const glm::vec3 pull = glm::normalize(glm::vec3(-1.0f, -1.2f, 0.0f));
  std::vector<glm::vec3> deltas = {pull};
  auto flips = [&](double displacement) {
    std::vector<glm::vec3> p = m.positions;
    p[2] += static_cast<float>(displacement / glm::length(deltas[0])) * deltas[0];
    return count_flipped_triangles(m.positions, p, m.triangles);
  };
  ASSERT_EQ(flips(0.7), 1);
  EXPECT_EQ(relax_field_folds(topo, m.triangles, m.positions, zone, 0.7, 1.0, 400, &deltas), 0);
  EXPECT_EQ(flips(0.7), 0);
  const double turned = std::acos(std::min(1.0, static_cast<double>(glm::dot(glm::normalize(deltas[0]), pull))));
  EXPECT_GT(turned, 1.0 * 3.14159265358979 / 180.0);
  EXPECT_LT(turned, 20.0 * 3.14159265358979 / 180.0);
  // A fold that needs more than 20 degrees is left (and reported).
  std::vector<glm::vec3> steep = {glm::vec3(0.0f, -1.0f, 0.0f)};
  EXPECT_EQ(relax_field_folds(topo, m.triangles, m.positions, zone, 1.5, 1.0, 400, &steep), 1);
}

TEST(SphincterMuscle, SqueezesTowardsTheEpicentre) {
  // Ellipse a = 2 along X, b = 1 along -Y (SN below), c = max(sqrt(3), 1).
  const SphincterMuscle m = make_sphincter_muscle({2, 0, 0}, {0, -1, 0}, {0, 0, 0});
  EXPECT_DOUBLE_EQ(m.a, 2.0);
  EXPECT_DOUBLE_EQ(m.b, 1.0);
  EXPECT_NEAR(m.c, std::sqrt(3.0), 1e-12);
  EXPECT_EQ(glm::length(displacement(m, {0, 0, 0})), 0.0);  // centre still
  EXPECT_NEAR(glm::length(displacement(m, {2 - 1e-9, 0, 0})), 0.0, 1e-6);  // rim: fades to zero
  const glm::dvec3 d = displacement(m, {1, 0.3, 0});
  EXPECT_LT(d.x, 0.0);
  EXPECT_LT(d.y, 0.0);
  // Depth fades too (the printed r ignores z).
  EXPECT_GT(glm::length(displacement(m, {1, 0, 0})), glm::length(displacement(m, {1, 0, 1.2})));
  // Halves: lower = the SN side (y < 0 here).
  EXPECT_TRUE(in_zone(m, {0.5, -0.5, 0}, SphincterHalf::kLower));
  EXPECT_FALSE(in_zone(m, {0.5, -0.5, 0}, SphincterHalf::kUpper));
  EXPECT_TRUE(in_zone(m, {0.5, 0.5, 0}, SphincterHalf::kUpper));
}

TEST(SphincterMuscle, ReachAndCornerWeightMoveTheCorners) {
  // SJ at (2, 0, 0) is on the plain sphincter's rim: it does not move there.
  const SphincterMuscle plain = make_sphincter_muscle({2, 0, 0}, {0, -1, 0}, {0, 0, 0});
  EXPECT_NEAR(glm::length(displacement(plain, {2 - 1e-9, 0, 0})), 0.0, 1e-6);
  // Reach 1.8: a = 3.6, depth c as without reach; SJ at ρ = 1/1.8 moves inwards by
  // cos(π/(2·1.8))·2 (weight 1 at SJ).
  const SphincterMuscle m = make_sphincter_muscle({2, 0, 0}, {0, -1, 0}, {0, 0, 0}, 1.8, 1.5);
  EXPECT_DOUBLE_EQ(m.a, 3.6);
  EXPECT_NEAR(m.c, std::sqrt(3.0), 1e-12);
  const glm::dvec3 at_sj = displacement(m, {2, 0, 0});
  EXPECT_NEAR(at_sj.x, -2.0 * std::cos(3.14159265358979 / 3.6), 1e-12);
  EXPECT_NEAR(at_sj.y, 0.0, 1e-12);
  // The corner weight: (|u|/2)^1.5, 0 on the midline (a mid-lip point does not move),
  // 1 beyond SJ (the cheek follows the corner).
  EXPECT_EQ(glm::length(displacement(m, {0, -0.5, 0})), 0.0);
  const glm::dvec3 half = displacement(m, {1, 0, 0}), unweighted = displacement(make_sphincter_muscle({2, 0, 0}, {0, -1, 0}, {0, 0, 0}, 1.8), {1, 0, 0});
  EXPECT_NEAR(half.x, std::pow(0.5, 1.5) * unweighted.x, 1e-12);
  EXPECT_LT(displacement(m, {3, 0, 0}).x, 0.0);
  EXPECT_GT(displacement(m, {-2, 0, 0}).x, 0.0);  // both corners, towards the epicentre
}

// The upper lid proper, as the recognition harness draws it (independently of
// fba/muscles/brow_zone): the front-view quadrilateral outer corner, fold FP
// (lowered to at most 0.7 of the way from the lid line to the brow's middle
// FP), inner corner, lid FP. A brow muscle may move upper-lid-labelled skin
// outside it (the band the labels give the lid reaches beside the corners and
// above the fold).
bool in_upper_lid_proper(const Face& face, bool left, const glm::dvec3& p) {
  const FpId outer = left ? FpId{3, 7} : FpId{3, 12}, fold = left ? FpId{3, 13} : FpId{3, 14},
             inner = left ? FpId{3, 11} : FpId{3, 8}, upper = left ? FpId{3, 1} : FpId{3, 2},
             lower = left ? FpId{3, 3} : FpId{3, 4}, brow = left ? FpId{4, 3} : FpId{4, 4};
  for (FpId id : {outer, fold, inner, upper, lower})
    if (!face.has_fp(id)) return true;  // no lid model: the label decides
  glm::dvec3 f = face.fp_position(fold);
  if (face.has_fp(brow)) {
    const double y_line = 0.5 * (face.fp_position(upper).y + face.fp_position(lower).y);
    f.y = std::min(f.y, y_line + 0.7 * (face.fp_position(brow).y - y_line));
  }
  const glm::dvec3 poly[4] = {face.fp_position(outer), f, face.fp_position(inner), face.fp_position(upper)};
  bool in = false;  // even-odd rule in (x, y)
  for (int i = 0, j = 3; i < 4; j = i++)
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

// The mouth's ring (muscle_table.cpp kOrisAcross, kOrisProtrusion): the parts
// of the pull across u are scaled by `across`, and the skin moves by
// `protrusion` per unit of the pull along u; across 1 and no protrusion is
// Waters' radial pull.
TEST(SphincterMuscle, AcrossAndProtrusionShapeThePull) {
  const glm::dvec3 sj{2, 0, 0}, sn{0, -1, 0}, ep{0, 0, 0};
  const SphincterMuscle radial = make_sphincter_muscle(sj, sn, ep, 1.8, 1.0);
  const SphincterMuscle purse = make_sphincter_muscle(sj, sn, ep, 1.8, 1.0, 0.4, {0, 0, 0.2});
  // A point off the axis in all three directions (u = x, v = -y, w = u x v = -z).
  const glm::dvec3 p{1.5, 0.3, -0.2};
  const glm::dvec3 r = displacement(radial, p), q = displacement(purse, p);
  const double along_r = glm::dot(r, radial.u);
  ASSERT_LT(along_r, 0.0);  // towards the epicentre along u
  // Along u: unchanged; across (v, w): 0.4 of the radial pull; plus 0.2 |along u| forward (+z).
  EXPECT_NEAR(glm::dot(q, purse.u), along_r, 1e-12);
  EXPECT_NEAR(glm::dot(q, purse.v), 0.4 * glm::dot(r, radial.v), 1e-12);
  EXPECT_NEAR(glm::dot(q, purse.w), 0.4 * glm::dot(r, radial.w) + 0.2 * std::abs(along_r) * glm::dot(glm::dvec3(0, 0, 1), purse.w), 1e-12);
  EXPECT_GT(q.z, r.z);  // pushed forward
  // Defaults are Waters' pull; across is clamped to [0, 1]; outside the zone nothing moves.
  const SphincterMuscle plain = make_sphincter_muscle(sj, sn, ep, 1.8, 1.0, 1.0, {0, 0, 0});
  EXPECT_EQ(displacement(plain, p), r);
  EXPECT_DOUBLE_EQ(make_sphincter_muscle(sj, sn, ep, 1.8, 1.0, 3.0).across, 1.0);
  EXPECT_DOUBLE_EQ(make_sphincter_muscle(sj, sn, ep, 1.8, 1.0, -1.0).across, 0.0);
  EXPECT_EQ(displacement(purse, {10, 0, 0}), glm::dvec3(0.0));
  // The corrected table's orbicularis oris uses it.
  const MuscleDef& oris = muscle_table(MuscleVariant::kCorrected)[find_muscle("orbicularis_oris")];
  EXPECT_LT(oris.across, 1.0);
  EXPECT_GT(oris.protrusion, 0.0);
}

bool region_is_lid(Region r) {
  return r == Region::kUpperLidL || r == Region::kLowerLidL || r == Region::kUpperLidR || r == Region::kLowerLidR;
}

// The per-muscle checks of issue 5 on one face; returns the number of muscles failing.
int check_muscles(const std::string& name, const Face& face, MuscleVariant variant) {
  RigOptions o;
  o.variant = variant;
  Rig rig;
  const Status s = build_rig(face, o, &rig);
  EXPECT_TRUE(s.ok()) << s.message;
  if (!s.ok()) return 1;
  const Mesh& skin = face.meshes[rig.skin_mesh];
  int failing = 0;
  std::string report;
  for (const MuscleInstance& mi : rig.muscles) {
    const MuscleDef& def = muscle_table(variant)[mi.def];
    const DisplacementField& f = rig.fields[mi.field];
    const FieldPart& part = f.parts[0];
    std::string why, why_note;
    if (part.vertices.empty()) why += " empty";
    // Direction: towards AP (linear) or the epicentre (sphincter), at every vertex.
    int wrong = 0;
    for (size_t k = 0; k < part.vertices.size(); ++k) {
      const glm::dvec3 p = skin.positions[part.vertices[k]];
      const glm::dvec3 to = (mi.kind == MuscleKind::kLinear ? mi.linear.attachment : mi.sphincter.epicenter) - p;
      if (glm::dot(glm::dvec3(part.deltas[k]), to) <= 0.0) ++wrong;
    }
    if (wrong) why += " " + std::to_string(wrong) + " vertices pushed away";
    // Cuts: no vertex across the mouth or in an eyelid it must not move.
    // A corner muscle (insertion at a lip corner) carries the other lip along
    // at the commissure, within 0.75 muscle lengths of the insertion
    // (carry_field_across_commissure); never farther.
    const bool corner = mi.kind == MuscleKind::kLinear && is_lip_corner_insertion(def.key[1]);
    const Region other_lip = def.cut == ZoneCut::kAboveMouth ? Region::kLowerLip : Region::kUpperLip;
    int crossed = 0, carried = 0;
    for (std::uint32_t v : part.vertices) {
      const Region r = rig.regions.label[v];
      if (corner && r == other_lip &&
          glm::length(glm::dvec3(skin.positions[v]) - mi.linear.insertion) <=
              0.75 * glm::length(mi.linear.insertion - mi.linear.attachment)) {
        ++carried;
        continue;
      }
      const bool brow_skin = def.cut == ZoneCut::kAboveEyes &&
                             (r == Region::kUpperLidL || r == Region::kUpperLidR) &&
                             !in_upper_lid_proper(face, r == Region::kUpperLidL, glm::dvec3(skin.positions[v]));
      if (!region_allowed(def.cut, def.side, r) && !brow_skin) ++crossed;
      if (mi.half == SphincterHalf::kUpper && (r == Region::kLowerLidL || r == Region::kLowerLidR)) ++crossed;
      if (mi.half == SphincterHalf::kLower && (r == Region::kUpperLidL || r == Region::kUpperLidR)) ++crossed;
    }
    if (crossed) why += " " + std::to_string(crossed) + " vertices across an opening";
    if (carried) why_note = ", " + std::to_string(carried) + " carried across the commissure";
    // Full contraction: the peak displacement is full_contraction() (fba/muscles/muscle_table.h,
    // the rig's and the recognition harness's definition); flips are reported.
    double peak = 0;
    for (const glm::vec3& d : part.deltas) peak = std::max(peak, static_cast<double>(glm::length(d)));
    const double full = mi.kind == MuscleKind::kLinear ? full_contraction(mi.linear) : full_contraction(mi.sphincter);
    int flips = 0;
    if (peak > 0) {
      Pose pose = make_pose(rig);
      pose.weights[mi.field] = static_cast<float>(full / peak);
      MeshPositions out = make_positions(rig);
      evaluate(rig, pose, &out);
      flips = count_flipped_triangles(rig.neutral[rig.skin_mesh], out[rig.skin_mesh], skin.triangles);
    }
    // Flips are reported, not failed: Song's lip corners fold at 10% (README).
    std::string flip_note = flips ? " (" + std::to_string(flips) + " flipped triangles at full contraction)" : "";
    // The paper's zone alone, for the record: how many of its vertices cross an opening.
    int paper_leaks = 0;
    for (std::uint32_t v : mi.paper_zone) {
      const Region r = rig.regions.label[v];
      if (!region_allowed(def.cut, def.side, r) || (def.cut == ZoneCut::kEyelids && !region_is_lid(r))) ++paper_leaks;
    }
    char buf[300];
    std::snprintf(buf, sizeof buf, "  %-28s zone %4zu (paper %4zu, %3d outside its region)%s\n", f.name.c_str(),
                  part.vertices.size(), mi.paper_zone.size(), paper_leaks, (why.empty() ? " ok" + why_note + flip_note : why + flip_note).c_str());
    report += buf;
    if (!why.empty()) ++failing;
  }
  std::printf("%s, %s table: %d of %zu muscle fields fail\n%s", name.c_str(), to_string(variant), failing,
              rig.muscles.size(), report.c_str());
  return failing;
}

TEST(Muscles, ZonesPullTheRightWayAndRespectOpenings) {
  const auto faces = test::rig_test_faces();
  ASSERT_EQ(faces.size(), test::kNumSampleFaces);
  for (const auto& [name, face] : faces) {
    EXPECT_EQ(check_muscles(name, face, MuscleVariant::kCorrected), 0) << name;
    check_muscles(name, face, MuscleVariant::kPaper);  // measured, reported; the paper's defects are expected
  }
}

}  // namespace
}  // namespace fba
