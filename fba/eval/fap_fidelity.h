// FAP fidelity: does each low-level FAP move its feature point as the standard
// says on a given face and rig (issue 6 "Evaluation")? Also the range-extreme
// safety check (no flipped triangle, no exploded vertex).
//
// Test value: v = a quarter of the FAP's default I range. The range is the
// table's I max (spec §1.1) read as FAPU counts for translations (as Greta's
// editor uses it: open_jaw 0..1080 MNS, lips +-600 MNS) and as I max x QP AU
// for rotations (Greta: eyeballs 1200 x 128 = 153600 AU = 1.54 rad; head
// 1860 x 170 AU = 3.16 rad; real streams reach 0.65 rad of head yaw). Reading
// I max x QP for translations too would put the extremes of lip FAPs at 1.2 to
// 3.6 MNS0, through the nose; reading I max alone for rotations would make the
// head range 0.019 rad.
// Unidirectional FAPs (3, 14, 41, 42, 47) are tested at +v only.
//
// Translation FAPs: the FP (on its mesh vertex) moves by d; with e the FAP's
// positive direction (sign x axis): target = v·FAPU (model units), moved = d·e,
// cosine = d·e / |d| (times the sign of v: the cosine with the target's direction). ok when |moved − target| <= 10% |target| and cosine >= 0.95.
// (Lip corners drawn in, FAPs 6, 7, 53, 54 at v < 0, also move forward by
// design, fap_target_displacement: their cosine is 1/sqrt(1.04) = 0.981.)
// Rotation FAPs (eyeballs 23-26, head 48-50): the rotation of the FP (for the
// head FP 7.1 is the pivot, so the nose tip 9.3 — else the first FP of the
// head that is off the pivot — is measured) about the FAP's axis through the
// rig joint's pivot: target = v·AU (radians), moved = the measured signed angle,
// cosine between the measured displacement and the displacement an exact
// rotation gives. ok when the angle is within 5% and the cosine >= 0.95.
// FAPs the face cannot show (no FP, no tongue, no ears, pupil dilation, tongue
// roll without an axis) get shown = false and a reason; they are not ok.
//
// Based on: shared/DESIGN.md "FAP semantics that tests can check"; issue 6.
// Units: model units and radians (as the JSON of `fbaplayer eval`).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/fap_table.h"
#include "fba/standard/fap_values.h"
#include "fba/rig/fold_test.h"
#include "fba/rig/rig.h"
#include "fba/standard/status.h"

namespace fba {

// The default range of FAP n (FAPU counts, AU for rotations; see above) and the test value (a quarter).
int fap_default_range(int n);
int fap_test_value(int n);

// One field of a FAP drive and its share of the FP's motion along the FAP's
// axis at the test value (fap_drive_shares): share = (gain·|v|·D(FP))·e / (target
// motion along e), so the shares of a drive sum to moved/target on the neutral
// mesh; `off_axis` = |the field's motion at the FP across the axis| / |target|.
struct DriveShare {
  std::string field;   // the field's name ("zygomaticus_major_l", "deform_2.4_x")
  bool muscle = false; // FieldKind::kMuscle
  double share = 0;    // of the on-axis target motion
  double off_axis = 0; // off-axis motion at the FP / |target|
};

struct FapFidelityRow {
  int fap = 0;
  double value = 0;   // FAPU counts (or AU)
  FpId fp;            // the FP measured
  bool shown = false; // false: the face cannot show this FAP (see reason)
  double target = 0;  // model units or radians
  double moved = 0;   // model units or radians
  double cosine = 0;
  bool ok = false;
  int folded = 0;      // skin triangles the fold limiter found folded (and scaled back) at this value
  std::string reason;  // why not shown / not ok; empty when ok
  // Field drives (translation FAPs): the fields at the test value and the sum of
  // the muscle fields' shares (NaN for joint drives and rows not shown).
  std::vector<DriveShare> drive;
  double muscle_share = std::numeric_limits<double>::quiet_NaN();
  // What the rig says of this sign's drive (fap_drive_note): the fields, and in
  // brackets why a muscle was not used ("deform_2.4_x_w2 [risorius_l folds a
  // triangle at 26% of the range]").
  std::string drive_note;
};

// The part of FAP n's drive note (FapDrive::note: "+: ...; -: ...") for the
// sign of v (> 0: "+", < 0: "-"); the whole note when it has no sign parts
// (joint drives, unidirectional notes).
std::string fap_drive_note(const Rig& rig, int n, int sign);

// The fields FAP n moves at value v (FAPU counts, v != 0) and their shares of
// the motion of FP `fp` (mesh, vertex) along the FAP's axis, on the neutral
// mesh (the drive is linear in the weights; no joint, no fold limiter).
// Returns the muscle fields' total share (NaN when the FAP is not field-driven
// or the target is 0).
double fap_drive_shares(const Rig& rig, int n, double v, int mesh, int vertex, std::vector<DriveShare>* out);

// Evaluates every FAP 3..68 on the rig at +v and (bidirectional) -v, each FAP
// alone from the neutral face. Rows in FAP order, + before -. Errors: kInvalidArgument
// when the rig does not belong to the face (mesh count or sizes differ).
// limit_folds: measure what the player shows (animate() with the fold limiter,
// fba/rig/fold_limiter.h); false measures the calibrated fields alone.
Status evaluate_fap_fidelity(const Face& face, const Rig& rig, std::vector<FapFidelityRow>* rows,
                             bool limit_folds = true);

// Several FAPs at once (an expression, a viseme, a stream frame): each FP must
// still move by what its own FAPs ask. target = the FP's displacement under the
// joint FAPs alone (jaw 3/14/15, head 48-50, eyeballs 23-28: the lips ride on
// the jaw) + the sum over the translation FAPs of that FP of
// fap_target_displacement() (v·FAPU·e; a lip corner drawn in also forward).
// error = |moved − target| / |target|. Only FPs addressed by a translation FAP
// of the frame are rows (others may move with their neighbours); FPs whose
// target is under 5% of the largest target, and FPs that are not mesh
// vertices, are skipped.
struct CombinedFpRow {
  FpId fp;
  glm::dvec3 target{0.0};  // model units
  glm::dvec3 moved{0.0};
  double error = 0;        // relative
};
Status evaluate_combined_fidelity(const Face& face, const Rig& rig, const FapValues& values,
                                  std::vector<CombinedFpRow>* rows);

struct ExtremeCheck {
  int fap = 0;
  double value = 0;          // the range extreme, FAPU counts
  int flipped = 0;           // triangles flipped beyond their skinning (count_flipped_skinned, fba/rig/fold_test.h), all meshes
  double max_move = 0;       // largest vertex displacement, model units
  double bound = 0;          // 2 x the largest target displacement, model units
  bool finite = true;        // every position finite
  bool ok() const { return finite && flipped == 0 && max_move <= bound; }
};

// Every FAP 3..68 the rig can show, alone, at +range and (bidirectional) -range.
// The largest target displacement is range·FAPU for translations and the chord
// 2·sin(θ/2)·R of the farthest vertex of the rotating part for rotations.
Status check_fap_extremes(const Face& face, const Rig& rig, std::vector<ExtremeCheck>* out);

// Bound used to call a vertex "exploded" for arbitrary FAP values (real
// streams): 2 x the sum over FAPs of their target displacement (model units),
// as above, plus 1e-4 of the skin's size. `radius` = the largest distance of
// any vertex from the head pivot.
double explosion_bound(const Rig& rig, const std::array<double, kNumFaps>& values, double radius);

// Largest distance of any neutral vertex of the rig from the head pivot.
double rig_radius(const Rig& rig);

}  // namespace fba
