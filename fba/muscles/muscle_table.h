// The muscle table: key points of the paper's 31 muscles (and the rows it lacks) as combinations of
// MPEG-4 feature points, in two variants (the paper as printed, and corrected).
//
// Based on: Bouzid, El Ghoul, Jemni, "Synthesizing Facial Expressions for Sign
// Language Avatars" (shared/seed), §4.2 Table 1 (linear muscles: attachment AP,
// insertion IP, reference RP; rows right then left) and Table 2 (sphincters:
// semi-major point SJ, semi-minor point SN, epicentre EP). Table 1 prints the
// three cheek muscles for the left side only; the right rows are the mirror
// (odd FP index = left, even = right).
//
// Variant kPaper is the table exactly as printed. Variant kCorrected changes only
// the key points that DESIGN.md's prototype (and our measurements, see README)
// found wrong; each change is commented at its row in muscle_table.cpp.
//
// Every muscle has the same index and name in both variants, so results can be
// compared row by row. Names are snake_case with a side suffix ("_l" = face's
// left = +X, "_r" = right); the orbicularis oris has no suffix.
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include <array>
#include <string>

#include <glm/vec3.hpp>

#include "fba/standard/fapu.h"
#include "fba/standard/feature_points.h"
#include "fba/standard/status.h"

namespace fba {

// Full contraction, the one definition (the fields are shaped for it, the
// recognition harness and the tests judge them at it): a linear muscle shortens
// by kFullContraction of its length |IP − AP| (full_contraction(LinearMuscle)),
// a sphincter closes by kFullContraction of its semi-minor axis b
// (full_contraction(SphincterMuscle)); the largest displacement, model units.
constexpr double kFullContraction = 0.25;

// An affine combination of feature points, Σ coef_i · FP_i (Σ coef_i = 1), written
// in the table as the paper prints it, e.g. P(11,1) + (P(11,2) - P(11,1)) / 6.
struct FpCombination {
  static constexpr int kMaxTerms = 8;
  std::array<FpId, kMaxTerms> fp{};
  std::array<double, kMaxTerms> coef{};
  int count = 0;
};

// The point FP g.i.
constexpr FpCombination P(int group, int index) {
  FpCombination c;
  c.fp[0] = FpId{static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(index)};
  c.coef[0] = 1.0;
  c.count = 1;
  return c;
}
constexpr FpCombination operator*(double s, FpCombination c) {
  for (int i = 0; i < c.count; ++i) c.coef[i] *= s;
  return c;
}
constexpr FpCombination operator/(FpCombination c, double s) { return (1.0 / s) * c; }
// Terms naming the same FP are merged; more than kMaxTerms distinct FPs is a
// table-authoring error (static_assert-checked by the table's own tests).
constexpr FpCombination operator+(FpCombination a, const FpCombination& b) {
  for (int j = 0; j < b.count; ++j) {
    int i = 0;
    while (i < a.count && a.fp[i] != b.fp[j]) ++i;
    if (i == a.count) {
      if (a.count == FpCombination::kMaxTerms) continue;
      a.fp[i] = b.fp[j];
      a.coef[i] = 0.0;
      ++a.count;
    }
    a.coef[i] += b.coef[j];
  }
  return a;
}
constexpr FpCombination operator-(FpCombination a, const FpCombination& b) { return a + (-1.0) * b; }

// Position of the combination (model units). Errors: kMissingFeaturePoint naming
// every FP of the combination the face lacks ("needs feature points 11.2, 11.1").
Status evaluate(const FpCombination& c, const FpLookup& lookup, glm::dvec3* out);

// Readable form, e.g. "0.833*11.1 + 0.167*11.2" (or "9.3" for a plain point).
std::string to_string(const FpCombination& c);

enum class MuscleKind : std::uint8_t { kLinear, kSphincter };

enum class MuscleVariant : std::uint8_t {
  kPaper,      // Tables 1-2 exactly as printed
  kCorrected,  // the default: corrected key points where they measure better
};

// Which part of the face a muscle may move: the zone is cut with the mouth and
// eye openings (fba/muscles/influence_zone.h) according to this. No cut but kEyelids
// lets a muscle move an eyelid.
enum class ZoneCut : std::uint8_t {
  kNone,          // no cut (risorius at the lip corner, orbicularis oris)
  kAboveMouth,    // never the lower lip (levator labii, zygomatici, nasalis)
  kBelowMouth,    // never the upper lip (depressor anguli oris, mentalis)
  kAboveEyes,     // never an eyelid (frontalis, corrugator)
  kBelowEyes,     // never an eyelid nor a lip (cheek muscles)
  kEyelids,       // only the eyelids of its eye (orbicularis oculi, split upper/lower)
};

struct MuscleDef {
  const char* name;        // "zygomaticus_major_l"
  const char* paper_name;  // the paper's row label, "Z. Major"
  MuscleKind kind;
  Side side;               // kCenter for the orbicularis oris
  ZoneCut cut;
  // Linear: key[0] = attachment AP, key[1] = insertion IP, key[2] = reference RP.
  // Sphincter: key[0] = semi-major point SJ, key[1] = semi-minor point SN, key[2] = epicentre EP.
  std::array<FpCombination, 3> key;
  // Sphincter: the in-plane semi-major axis is reach x |SJ − EP| (the depth
  // semi-axis keeps |SJ − EP|), the field weighted towards SJ by corner_power
  // (make_sphincter_muscle). 1 and 0 for the others.
  double reach = 1.0;
  double corner_power = 0.0;
  // Linear: when true, the attachment is placed straight above the insertion
  // (the face's +Y, MPEG-4's up), at the distance of key[0] from key[1]: the
  // muscle pulls its insertion vertically whatever the face's curvature
  // (placed_key_points). False for the others.
  bool vertical_pull = false;
  // Linear: when true, the field's deltas are turned towards the mean plane
  // of the skin it moves, by at most kMaxSkinPlaneTurn (fba/muscles/skin_plane.h:
  // the muscle draws the skin along its surface, not along Waters' chord into
  // the bone). False for the others.
  bool in_skin_plane = false;
  // Sphincter: the share of the pull across the semi-major axis kept (1:
  // Waters' radial pull) and the forward motion (+Z, the face's front) per
  // unit of the pull along it (make_sphincter_muscle). 1 and 0 for the others.
  double across = 1.0;
  double protrusion = 0.0;
};

constexpr int kNumMuscles = 33;

// The largest turn of a field with MuscleDef::in_skin_plane (radians): 20°,
// the frontalis's slide (fba/muscles/brow_zone.h); the recognition harness
// wants the insertion moving within 25.8° (cosine 0.9) of the attachment.
constexpr double kMaxSkinPlaneTurn = 20.0 * 3.14159265358979323846 / 180.0;

// The paper's 31 muscles: 22 paired linear (11 pairs, right then left as in
// Table 1), 6 cheek (3 per side), 3 sphincters (oculi right, oculi left, oris);
// then the rows the paper lacks: levator labii superioris alaeque nasi (right,
// left; raise_nose, FAP 63).
const std::array<MuscleDef, kNumMuscles>& muscle_table(MuscleVariant variant);

// The muscle's key points on a face: key[0..2] evaluated (evaluate below), then
// the row's placement rules applied (vertical_pull). Errors: evaluate's (a
// missing FP). The one computation the rig and the recognition harness share.
Status placed_key_points(const MuscleDef& def, const FpLookup& lookup, std::array<glm::dvec3, 3>* out);

// True when the key point is one of the lip corners (8.3, 8.4, 2.4, 2.5) alone,
// or a point between the inner and the outer corner of one side (non-negative
// weights summing to 1 over {2.4, 8.3} or {2.5, 8.4}: the risorius's modiolus):
// the insertion of a corner muscle (zygomaticus major, depressor anguli oris and
// risorius in the corrected table), whose field moves the commissure where the lips join.
bool is_lip_corner_insertion(const FpCombination& c);

// Index of a muscle by name in muscle_table(), or -1.
int find_muscle(const char* name);

const char* to_string(MuscleVariant variant);  // "paper", "corrected"

}  // namespace fba
