#include "fba/muscles/muscle_table.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/geometric.hpp>

namespace fba {
namespace {

constexpr MuscleKind L = MuscleKind::kLinear;
constexpr MuscleKind S = MuscleKind::kSphincter;
constexpr Side kR = Side::kRight;
constexpr Side kL = Side::kLeft;
constexpr Side kC = Side::kCenter;

// Cheek muscles: Table 1 defines K from the left cheek; the right rows mirror it.
constexpr FpCombination kKInfL = P(5, 1) + (P(5, 1) - P(8, 2));
constexpr FpCombination kKInfR = P(5, 2) + (P(5, 2) - P(8, 2));
constexpr FpCombination kKSupL = P(5, 1) + (P(5, 1) - P(8, 3));
constexpr FpCombination kKSupR = P(5, 2) + (P(5, 2) - P(8, 4));
// Corrected attachment of Cheek Inf / Cheek Center (puff_cheek, FAPs 39/40 along
// X): lateral of the cheek FP by 3/4 of the span between the two cheek FPs
// (make_corrected says why and what other distances gave).
constexpr FpCombination kKPuffL = P(5, 1) + 3 * (P(5, 1) - P(5, 2)) / 4;
constexpr FpCombination kKPuffR = P(5, 2) + 3 * (P(5, 2) - P(5, 1)) / 4;
// The modiolus of each side, where the lip muscles converge: midway between the
// inner and the outer lip corner (one point where they are one vertex). The
// corrected risorius inserts there and the orbicularis oris's ring passes
// through it (make_corrected says why).
constexpr FpCombination kModiolusL = (P(2, 4) + P(8, 3)) / 2;
constexpr FpCombination kModiolusR = (P(2, 5) + P(8, 4)) / 2;

// clang-format off
// Tables 1 and 2 of the paper, exactly as printed: per row name, paper label,
// kind, side, zone cut, then {AP, IP, RP} (linear) or {SJ, SN, EP} (sphincter).
const std::array<MuscleDef, kNumMuscles> kPaper = {{
  {"frontalis_inner_r", "Frontalis Inner", L, kR, ZoneCut::kAboveEyes,
     {P(11,1) + (P(11,2) - P(11,1)) / 6, P(4,2), P(4,2) + (P(4,4) - P(4,2)) / 2}},
  {"frontalis_inner_l", "Frontalis Inner", L, kL, ZoneCut::kAboveEyes,
     {P(11,1) + (P(11,3) - P(11,1)) / 6, P(4,1), P(4,1) + (P(4,3) - P(4,1)) / 2}},
  {"frontalis_major_r", "Frontalis Major", L, kR, ZoneCut::kAboveEyes,
     {P(11,1) + 2 * (P(11,2) - P(11,1)) / 3, P(4,2) + (P(4,6) - P(4,2)) / 2, P(4,6)}},
  {"frontalis_major_l", "Frontalis Major", L, kL, ZoneCut::kAboveEyes,
     {P(11,1) + 2 * (P(11,3) - P(11,1)) / 3, P(4,1) + (P(4,5) - P(4,1)) / 2, P(4,5)}},
  {"frontalis_outer_r", "Frontalis Outer", L, kR, ZoneCut::kAboveEyes, {P(11,2), P(4,6), P(4,4)}},
  {"frontalis_outer_l", "Frontalis Outer", L, kL, ZoneCut::kAboveEyes, {P(11,3), P(4,5), P(4,3)}},
  {"corrugator_supercilii_r", "C.S", L, kR, ZoneCut::kAboveEyes,
     {P(4,2) + (P(4,2) - P(4,4)) / 2, P(4,4), P(4,2) + (P(4,2) - P(3,8)) / 2}},
  {"corrugator_supercilii_l", "C.S", L, kL, ZoneCut::kAboveEyes,
     {P(4,1) + (P(4,1) - P(4,3)) / 2, P(4,3), P(4,1) + (P(4,1) - P(3,11)) / 2}},
  {"nasalis_r", "Nasalis", L, kR, ZoneCut::kAboveMouth, {P(9,6), P(9,2), P(9,3)}},
  {"nasalis_l", "Nasalis", L, kL, ZoneCut::kAboveMouth, {P(9,7), P(9,1), P(9,3)}},
  {"levator_labii_superioris_r", "Levator Labii Superioris", L, kR, ZoneCut::kAboveMouth,
     {P(3,10), P(2,7), P(8,9) + (P(8,6) - P(8,9)) / 3}},
  {"levator_labii_superioris_l", "Levator Labii Superioris", L, kL, ZoneCut::kAboveMouth,
     {P(3,9), P(2,6), P(8,10) + (P(8,5) - P(8,10)) / 3}},
  {"zygomaticus_minor_r", "Z. Minor", L, kR, ZoneCut::kAboveMouth, {P(9,2), P(2,7), P(8,4)}},
  {"zygomaticus_minor_l", "Z. Minor", L, kL, ZoneCut::kAboveMouth, {P(9,1), P(2,6), P(8,3)}},
  {"zygomaticus_major_r", "Z. Major", L, kR, ZoneCut::kAboveMouth, {P(5,4), P(2,9), P(9,15)}},
  {"zygomaticus_major_l", "Z. Major", L, kL, ZoneCut::kAboveMouth, {P(5,3), P(2,8), P(9,15)}},
  {"risorius_r", "Risoris", L, kR, ZoneCut::kNone, {P(5,2), P(2,5), P(2,5) + (P(2,5) - P(9,2)) / 3}},
  {"risorius_l", "Risoris", L, kL, ZoneCut::kNone, {P(5,1), P(2,4), P(2,4) + (P(2,4) - P(9,1)) / 3}},
  {"depressor_anguli_oris_r", "Depressor Anguli Oris", L, kR, ZoneCut::kBelowMouth,
     {P(8,4) + (P(8,4) - P(8,6)), P(8,6), P(8,8)}},
  {"depressor_anguli_oris_l", "Depressor Anguli Oris", L, kL, ZoneCut::kBelowMouth,
     {P(8,3) + (P(8,3) - P(8,5)), P(8,5), P(8,7)}},
  {"mentalis_r", "Mentalis", L, kR, ZoneCut::kBelowMouth, {P(2,1) + (P(2,1) - P(2,12)) / 2, P(2,9), P(8,2)}},
  {"mentalis_l", "Mentalis", L, kL, ZoneCut::kBelowMouth, {P(2,1) + (P(2,1) - P(2,11)) / 2, P(2,8), P(8,2)}},
  // Cheek muscles: printed for the left side; right = mirror (5.1->5.2, 2.11->2.12, 2.13->2.14, 8.3->8.4, 5.3->5.4).
  {"cheek_inf_r", "Cheek Inf", L, kR, ZoneCut::kBelowEyes, {kKInfR + (kKInfR - P(2,12)) / 2, kKInfR, P(5,2)}},
  {"cheek_inf_l", "Cheek Inf", L, kL, ZoneCut::kBelowEyes, {kKInfL + (kKInfL - P(2,11)) / 2, kKInfL, P(5,1)}},
  {"cheek_center_r", "Cheek Center", L, kR, ZoneCut::kBelowEyes, {kKInfR + (kKInfR - P(2,14)) / 2, kKInfR, P(5,2)}},
  {"cheek_center_l", "Cheek Center", L, kL, ZoneCut::kBelowEyes, {kKInfL + (kKInfL - P(2,13)) / 2, kKInfL, P(5,1)}},
  {"cheek_sup_r", "Cheek Sup", L, kR, ZoneCut::kBelowEyes, {kKSupR + (kKSupR - P(2,12)) / 2, kKSupR, P(5,4)}},
  {"cheek_sup_l", "Cheek Sup", L, kL, ZoneCut::kBelowEyes, {kKSupL + (kKSupL - P(2,11)) / 2, kKSupL, P(5,3)}},
  // Table 2: {semi-major point, semi-minor point, epicentre}.
  {"orbicularis_oculi_r", "Orbicularis Oculi", S, kR, ZoneCut::kEyelids, {P(3,12), P(3,10), (P(3,8) + P(3,12)) / 2}},
  {"orbicularis_oculi_l", "Orbicularis Oculi", S, kL, ZoneCut::kEyelids, {P(3,7), P(3,9), (P(3,7) + P(3,11)) / 2}},
  {"orbicularis_oris", "Orbicularis Oris", S, kC, ZoneCut::kNone, {P(8,3), P(8,2), (P(8,3) + P(8,4)) / 2}},
  // Not in the paper's tables (issue 15: raise_nose, FAP 63 +, has no muscle of
  // the 31): levator labii superioris alaeque nasi, from the frontal process of
  // the maxilla beside the nasal bridge (9.6/9.7, the upper edge of the nose
  // bone) down the side of the nose to the ala (9.1/9.2), its reference point
  // midway between the nose tip and the upper lip's middle, ½(9.3 + 8.1): the
  // zone takes the tip and the skin below the nose (the muscle inserts into
  // the ala and the upper lip).
  // In both variants (the paper variant's rig has it too); make_corrected
  // places its attachment (vertical_pull).
  {"levator_labii_superioris_alaeque_nasi_r", "L.L.S.A.N.", L, kR, ZoneCut::kAboveMouth, {P(9,6), P(9,2), (P(9,3) + P(8,1)) / 2}},
  {"levator_labii_superioris_alaeque_nasi_l", "L.L.S.A.N.", L, kL, ZoneCut::kAboveMouth, {P(9,7), P(9,1), (P(9,3) + P(8,1)) / 2}},
}};
// clang-format on

constexpr double kOrisReach = 1.8;
constexpr double kOrisCornerPower = 1.0;
constexpr double kOrisAcross = 0.4;
constexpr double kOrisProtrusion = 0.2;

std::array<MuscleDef, kNumMuscles> make_corrected() {
  std::array<MuscleDef, kNumMuscles> t = kPaper;
  auto row = [&t](const char* name) -> MuscleDef& {
    for (MuscleDef& m : t)
      if (std::strcmp(m.name, name) == 0) return m;
    return t[0];  // unreachable: names are fixed above
  };
  // Zygomaticus major inserts at the modiolus (lip corner), not at the lower
  // inner lip midpoint 2.8/2.9: as printed it lifts the whole mouth.
  row("zygomaticus_major_r").key[1] = P(8, 4);
  row("zygomaticus_major_l").key[1] = P(8, 3);
  // Depressor anguli oris: from the jaw below the corner (corner + the lip-to-chin
  // corner offset 2.12 - 8.8) to the lip corner; as printed (8.4 + (8.4 - 8.6) ->
  // 8.6) it pulls the upper lip sideways.
  row("depressor_anguli_oris_r").key = {P(8, 4) + (P(2, 12) - P(8, 8)), P(8, 4), P(8, 8)};
  row("depressor_anguli_oris_l").key = {P(8, 3) + (P(2, 11) - P(8, 7)), P(8, 3), P(8, 7)};
  // Mentalis: the printed 2.1 + ½(2.1 - 2.12) puts the right muscle's attachment
  // on the left of the chin (a sign slip): mirror it to its own side.
  row("mentalis_r").key[0] = P(2, 1) + (P(2, 12) - P(2, 1)) / 2;
  row("mentalis_l").key[0] = P(2, 1) + (P(2, 11) - P(2, 1)) / 2;
  // Cheek muscles: the printed insertion K = 5.1 + (5.1 - 8.2) lies outside the
  // face (about 3 cm on MediaPipe), so r peaks in the air and the face gets the
  // tail of the falloff only. Corrected: attachment at K (outside, away from the
  // mouth), insertion on the cheek (Inf/Center at 5.1, Sup halfway 5.1 -> 5.3),
  // the printed attachment anchors (2.11, 2.13, 5.3) as reference points: the
  // cheek bulges outwards, as the paper's Fig. 9 shows.
  // The attachment of Inf/Center is lateral of the cheek FP (kKPuff: 5.1 +
  // ¾(5.1 − 5.2)), not at K: K lies on the line 8.2 -> 5.1, so the muscles
  // pulled 5.1 up and back as much as out (cosine with the puff's X axis 0.83
  // on MediaPipe, 0.89 on Song; correctors 0.67 and 0.50 of the on-axis
  // motion; on cgal-head the pair stretched the skin 0.77-0.87 and fell back
  // to deformers). Pulled straight out, cosine 1.00 on the three faces
  // (correctors 0.00-0.07). Cheek Center's reference point is halfway to 2.13:
  // 2.13 (behind the eye corners, near the ear) lies so far from the lateral
  // attachment that Rf = 1.1·|RP − AP| spanned cgal-head's whole face, the
  // zone crossed the midline and reached the brows, and the joint solve's lip
  // and brow groups merged into one of 42 FAPs (too large: calibrated alone).
  // Measured (attachment distance in cheek spans): 2/5 loses rows on Song's
  // decimated variants (test_variant_drive); 1/2 folds a triangle of Song's
  // low-poly remesh at 24% of the range (40 +); 1 stretches cgal-head's skin
  // 0.68/0.76 (39/40 + back to deformers); 3/4 keeps all of them. A Waters
  // muscle draws the skin towards its attachment: at 2/3 of the range the
  // cheek comes out as a point at 5.1's height (docs/session7/lowerlip_*).
  row("cheek_inf_r").key = {kKPuffR, P(5, 2), P(2, 12)};
  row("cheek_inf_l").key = {kKPuffL, P(5, 1), P(2, 11)};
  row("cheek_center_r").key = {kKPuffR, P(5, 2), (P(5, 2) + P(2, 14)) / 2};
  row("cheek_center_l").key = {kKPuffL, P(5, 1), (P(5, 1) + P(2, 13)) / 2};
  // Cheek Sup serves lift_cheek (FAPs 41/42: the cheekbone FP 5.3/5.4 rises).
  // With its attachment at K (beside 5.1, below 5.3) it pulled 5.3 down
  // (cosine -0.91 on Song). Corrected as the cheek raiser (the orbital
  // orbicularis oculi lifting the cheek towards the eye): attachment above the
  // cheekbone FP, continuing the cheek line 5.1 -> 5.3 by its length, insertion
  // at 5.3, reference halfway down to 5.1 (the moved cheek).
  row("cheek_sup_r").key = {P(5, 4) + (P(5, 4) - P(5, 2)), P(5, 4), P(5, 4) + (P(5, 2) - P(5, 4)) / 2};
  row("cheek_sup_l").key = {P(5, 3) + (P(5, 3) - P(5, 1)), P(5, 3), P(5, 3) + (P(5, 1) - P(5, 3)) / 2};
  // Along the cheek line 5.1 -> 5.3 the raiser pulled 5.3 sideways and
  // forwards as well as up (off the axis: Song 0.40, cgal-head 0.30 of the
  // on-axis motion, left to correctors); the cheek rises straight towards the
  // lower lid: the attachment straight above 5.3, at the cheek line's length.
  row("cheek_sup_r").vertical_pull = true;
  row("cheek_sup_l").vertical_pull = true;
  // Orbicularis oculi: the printed epicentre, midway between the eye corners,
  // lies deep in the socket on faces whose corners are the eye loop's x
  // extremes (Song: 9 mm behind the lid margins), so the lids were pulled into
  // the eyeball and the margins 3.1/3.3 sat near the ellipsoid's rim. The
  // epicentre is the middle of the lid margins, (3.1 + 3.3)/2: the margins meet
  // there when the lids close.
  row("orbicularis_oculi_r").key[2] = (P(3, 2) + P(3, 4)) / 2;
  row("orbicularis_oculi_l").key[2] = (P(3, 1) + P(3, 3)) / 2;
  // Orbicularis oris: the printed semi-major point is the lip corner 8.3, on
  // the ellipsoid's rim, where the falloff cos(ρ·π/2) is 0: the sphincter could
  // not draw the corners in (FAPs 6/7/53/54 < 0, visemes oh/ou). The ellipse
  // reaches beyond the corners into the cheeks, its semi-major axis 1.8 half
  // mouth widths (kOrisReach): the corners sit at ρ ≈ 0.56, near
  // the field's largest inward pull ρ·cos(ρ·π/2), and the skin beyond them
  // follows with a falloff down to 0 at the rim. The depth semi-axis keeps the
  // lips' (from |8.3 − EP|): grown with the reach, its axis (tilted with
  // EP -> 8.2) reached up to the nose and folded the skin below it. The pull
  // is weighted towards the corners, (|u|/|8.3 − EP|)^1: unweighted, the
  // mid-lip FPs (8.5/8.6, 2.6/2.7) moved inwards with the corners although no
  // FAP asks it, and the joint solve's correctors fought it (cgal-head's
  // viseme ou: 15 FP rows off by > 10% instead of 11).
  // The ring draws the corners in along its width and squeezes across it
  // (its v and w parts: the lips' height and depth) at kOrisAcross of that
  // (issue 15, branch lips). Waters' radial pull, weighted towards the
  // corners, bunched the lip just medial of the corner: with power 1.5 its
  // inward pull grew as |u|^2.5 and the pulled-back corner overtook the lip
  // beside it, folding Song's and cgal-head's corners at 44-48% of the range
  // where viseme ou needs 49% (280 MW, 1.05 x). Pulling mostly along u, the
  // corners no longer sink into the mouth, a weaker corner weight suffices,
  // and the lips are not flattened (mid-lip FPs stay). As the ring tightens
  // the lips move forward, kOrisProtrusion of the inward pull (+Z): the
  // corner's forward motion that the FAPs ask for drawn-in corners
  // (kCornerForward, fap_mapping.cpp), so no corrector has to add it.
  // Measured (combined rows off > 10%, Song / MediaPipe / cgal-head; ratchet
  // 13 / 17 / 28): radial, power 1.5 (before): 13 / 17 / 28, FAPs 6-/7-/53-/
  // 54- deformer-driven on Song and cgal-head; radial, power 1: 11 / 17 / 31;
  // across 0 (u only), power 1: 13 / 19 / 26; across 0.3-0.5, power 1:
  // 13 / 17 / 26, and the sphincter drives all four on Song and cgal-head.
  // Power 0 (no corner weight) or reach 1.6 drive MediaPipe's 6-/7- too but
  // raise its rows to 25-31: on MediaPipe the inner corner 2.4 lies medial of
  // the outer 8.3, one field cannot move both by the same -280 MW, and the
  // correctors make up the difference (its 6-/7- stay on the deformer: the
  // sphincter folds at 47% of the range there).
  // Risorius: the printed attachment is the cheek FP 5.1/5.2, above and
  // lateral of the corner, so the muscle pulled the corner up as much as out
  // (cgal-head: cos 0.38 to the stretch axis; Song: the corner skin stretched
  // 0.63 at 10% of the range; MediaPipe folded at 24%). Anatomically it runs
  // nearly horizontally from the fascia over the masseter to the modiolus:
  // attachment at the corner's height, 0.4 mouth widths lateral of it (2.4 +
  // 0.4·(2.4 − 2.5)). Measured (AP offset in mouth widths): 0.3 still folds
  // (Song, MediaPipe); 0.45 and more engage the fold limiter on more frames
  // of the emotion streams (risorius with zygomaticus major and the cheek:
  // tests/data/limiter_attenuation.inc).
  // The insertion is the modiolus, midway between the inner and the outer lip
  // corner of its side, ½(2.4 + 8.3) (issue 15, branch corners2): where the
  // two corners are one vertex (Song, cgal-head) nothing changes; where the
  // inner corner 2.4 lies medial of and behind the outer 8.3 (MediaPipe: 8.3 is 0.13
  // lateral, 0.23 above, 0.54 in front), a muscle inserted at 2.4 reached 8.3
  // lateral of its insertion at part of its peak and folded a triangle at 23%
  // of the range of FAPs 53/54 +, so they fell back to deformers. Inserted at
  // 8.3 it drives 53/54 + but pulls 2.4 up and forward (6/7 + correctors
  // 0.00 -> 0.30); at the midpoint both pairs are muscle-driven with
  // correctors 0.16 (6/7 +) and 0.17 (53/54 +). The attachment and the
  // reference point are taken from the same point.
  row("risorius_r").key = {kModiolusR + 2 * (kModiolusR - kModiolusL) / 5, kModiolusR,
                           kModiolusR + (kModiolusR - P(9, 2)) / 3};
  row("risorius_l").key = {kModiolusL + 2 * (kModiolusL - kModiolusR) / 5, kModiolusL,
                           kModiolusL + (kModiolusL - P(9, 1)) / 3};
  // Nasalis: as printed (9.7 -> 9.1) it pulls the nostril border up along the
  // nose (cosine 0.1-0.2 with FAP 61/62's X axis on the sample faces), so the
  // nostril could not be compressed (61-/62-: 9.1/9.2 towards the midline).
  // Corrected as its transverse part, the compressor naris: the two sides meet
  // in an aponeurosis on the midline, and contracting they draw the alae
  // towards it. Attachment on the midline between the nostril borders,
  // ½(9.1 + 9.2), insertion at the nostril border, reference at the bottom
  // edge of the nose on its side (9.5/9.4: the moved part is the ala).
  row("nasalis_r").key = {(P(9, 1) + P(9, 2)) / 2, P(9, 2), P(9, 4)};
  row("nasalis_l").key = {(P(9, 1) + P(9, 2)) / 2, P(9, 1), P(9, 5)};
  // Frontalis major and outer: the frontal belly's fibres run straight up
  // from the brow skin to the galea aponeurotica; the printed attachments on
  // the hairline FPs 11.2/11.3 lie, on a face whose hairline FPs are placed
  // on top of the skull (cgal-head), 3 units behind the brows, and the pull
  // pointed back: its FAPs 33-36 + needed correctors of 0.65-1.04 of the
  // target across the axis (MediaPipe 0.43). Attached straight above the
  // insertion at the printed distance (vertical_pull), then slid on the skin
  // (fba/muscles/brow_zone.h): correctors cgal-head 33/34 + 0.07/0.10, 35/36 +
  // 0.31/0.10, MediaPipe 0.17 / 0.20, Song 0.14 / 0.02 (before 0.10 / 0.04).
  // The inner part keeps its printed attachment: straight up, Song's inner
  // brow slid forward along its brow ridge (corrector 0.10 -> 0.34) and
  // cgal-head's subdivided variants folded a triangle in recognition.
  for (const char* name : {"frontalis_major_r", "frontalis_major_l", "frontalis_outer_r", "frontalis_outer_l"})
    row(name).vertical_pull = true;
  // Levator labii superioris alaeque nasi raises the nose (FAP 63 +, 9.3 up,
  // the pair together). Its fibres run down the side of the nose, in the skin
  // over it; Waters' chord from the ala to 9.6/9.7 runs through the nose
  // bone, so the pair pulled the tip up and back (cosine with FAP 63's axis
  // 0.85 Song, 0.69 MediaPipe, 0.56 cgal-head; the rest, 0.6-1.5 of the
  // target, left to the tip's Z deformer). Two placement rules: the
  // attachment straight above the ala at the printed length (vertical_pull:
  // cosine 0.93 / 0.88 / 0.93, the tip's depth in front of the ala still
  // tilting the pull back, correctors 0.38 / 0.54 / 0.39), and the field's
  // deltas turned by at most 20° towards the mean plane of the skin it moves
  // (in_skin_plane, fba/muscles/skin_plane.h): correctors 0.06 / 0.22 / 0.17.
  // Reference point: with the nose tip 9.3 (the printed nasalis's) Rf ended
  // just below the nose and the skin between the nose and the upper lip
  // stretched 0.85 (Song) / 0.60 (cgal-head) at a tenth of the range (63 +
  // fell back to its deformer); with ½(9.3 + 8.1) or 8.1 the falloff spreads
  // down to the lip and nothing stretches, but with 8.1 FAP 63 alone at a
  // quarter of its range lifted Song's upper lip off the lower one
  // (docs/session8/mouth2_nose_song_rp_8.1_tried.png). Turning each delta
  // towards its own vertex's tangent plane instead (slide_field_on_skin, the
  // frontalis's) stretched Song's skin below the nose 1.4 (the normals turn
  // sharply around the nostrils and at the lip).
  row("levator_labii_superioris_alaeque_nasi_r").vertical_pull = true;
  row("levator_labii_superioris_alaeque_nasi_l").vertical_pull = true;
  row("levator_labii_superioris_alaeque_nasi_r").in_skin_plane = true;
  row("levator_labii_superioris_alaeque_nasi_l").in_skin_plane = true;
  // The ring's semi-major point is the modiolus, ½(2.4 + 8.3), and its
  // epicentre the middle of the two modioli (issue 15, branch corners2), not
  // the outer corner 8.3 and ½(8.3 + 8.4): where the inner corner 2.4 lies
  // medial of, below and behind the outer one (MediaPipe: 0.13, 0.23 and 0.54
  // model units, mouth width 4.6), 2.4 sat off the ring's axis, further out
  // in the ellipsoid (ρ 0.63 against 8.3's 0.56), and its inward pull along
  // the axis was 0.76 of 8.3's: drawing 2.4 in by FAP 6/7 − moved 8.3 1.3
  // times as far and folded the lip between them at 47% of the range (viseme
  // ou needs 49%). Through the modiolus the corners lie on either side of the
  // axis (ρ 0.57 and 0.60, pull ratio 0.98) and move in together:
  // MediaPipe's 6/7 − muscle-driven (corrector 0.05), its combined
  // rows 18 -> 12 (fear's lower lip 6 -> 0). Where the two corners are one
  // vertex (Song, cgal-head) the ring is the same.
  row("orbicularis_oris").key = {kModiolusL, P(8, 2), (kModiolusL + kModiolusR) / 2};
  row("orbicularis_oris").reach = kOrisReach;
  row("orbicularis_oris").corner_power = kOrisCornerPower;
  row("orbicularis_oris").across = kOrisAcross;
  row("orbicularis_oris").protrusion = kOrisProtrusion;
  return t;
}

const std::array<MuscleDef, kNumMuscles> kCorrected = make_corrected();

}  // namespace

Status evaluate(const FpCombination& c, const FpLookup& lookup, glm::dvec3* out) {
  glm::dvec3 sum(0.0);
  std::string missing;
  for (int i = 0; i < c.count; ++i) {
    const auto p = lookup(c.fp[i]);
    if (!p) {
      missing += (missing.empty() ? "" : ", ") + to_string(c.fp[i]);
      continue;
    }
    sum += c.coef[i] * *p;
  }
  if (!missing.empty())
    return Status::error(Errc::kMissingFeaturePoint, "needs feature points " + missing);
  *out = sum;
  return Status::success();
}

Status placed_key_points(const MuscleDef& def, const FpLookup& lookup, std::array<glm::dvec3, 3>* out) {
  for (int i = 0; i < 3; ++i)
    if (Status s = evaluate(def.key[i], lookup, &(*out)[i]); !s) return s;
  if (def.vertical_pull && def.kind == MuscleKind::kLinear) {
    const double length = glm::length((*out)[0] - (*out)[1]);
    (*out)[0] = (*out)[1] + glm::dvec3(0.0, length, 0.0);
  }
  return Status::success();
}

std::string to_string(const FpCombination& c) {
  std::string s;
  for (int i = 0; i < c.count; ++i) {
    if (std::abs(c.coef[i]) < 1e-12) continue;
    char buf[48];
    const double a = std::abs(c.coef[i]);
    const bool neg = c.coef[i] < 0;
    if (std::abs(a - 1.0) < 1e-12)
      std::snprintf(buf, sizeof buf, "%s", to_string(c.fp[i]).c_str());
    else
      std::snprintf(buf, sizeof buf, "%.4g*%s", a, to_string(c.fp[i]).c_str());
    if (s.empty())
      s = std::string(neg ? "-" : "") + buf;
    else
      s += std::string(neg ? " - " : " + ") + buf;
  }
  return s.empty() ? "0" : s;
}

const std::array<MuscleDef, kNumMuscles>& muscle_table(MuscleVariant variant) {
  return variant == MuscleVariant::kPaper ? kPaper : kCorrected;
}

bool is_lip_corner_insertion(const FpCombination& c) {
  // One lip corner, or a point between the inner and outer corner of one side
  // (non-negative weights summing to 1 over {2.4, 8.3} or {2.5, 8.4}).
  if (c.count < 1) return false;
  const bool left = c.fp[0] == FpId{8, 3} || c.fp[0] == FpId{2, 4};
  const bool right = c.fp[0] == FpId{8, 4} || c.fp[0] == FpId{2, 5};
  if (!left && !right) return false;
  double sum = 0.0;
  for (int i = 0; i < c.count; ++i) {
    const FpId f = c.fp[i];
    const bool on_side = left ? (f == FpId{8, 3} || f == FpId{2, 4}) : (f == FpId{8, 4} || f == FpId{2, 5});
    if (!on_side || c.coef[i] < 0.0) return false;
    sum += c.coef[i];
  }
  return std::abs(sum - 1.0) < 1e-9;
}

int find_muscle(const char* name) {
  for (int i = 0; i < kNumMuscles; ++i)
    if (std::strcmp(kPaper[i].name, name) == 0) return i;
  return -1;
}

const char* to_string(MuscleVariant variant) {
  return variant == MuscleVariant::kPaper ? "paper" : "corrected";
}

}  // namespace fba
