// FAP -> rig: which muscle, joint or deformer each low-level FAP 3..68 drives,
// the per-face calibration of every (FAP, sign), and fap_to_pose().
//
// The table of choices is kFapRules in fap_mapping.cpp (one readable row per FAP).
// Calibration (closed form, once per face): a displacement field is linear in its
// weight, so for FAP n with FP f, axis e and sign s, target t = s·FAPU·e per FAPU
// count (fap_target_displacement; a lip corner drawn in also moves forward by
// 0.2 of that). With the chosen muscle's delta d at f, the muscle gain is
// g = (t·e)/(d·e) (when the muscle moves f along e at all); what remains off-axis,
// t − g·d, is made exact by the FP's own axis deformers (delta e_x, e_y, e_z at
// f). Without a usable muscle the FP's deformer along e carries the FAP, with
// the same off-axis correction. Hence every FAP moves its FP by v·FAPU along its
// axis (exactly, for one FAP acting alone), and off the axis only as
// fap_target_displacement says. Jaw, head and eyes are joints; the tongue uses deformers on
// the tongue mesh. A drive must not fold a triangle up to a quarter of the
// FAP's range (the fold test of fba/rig/fold_limiter.h, exact for linear fields, so
// the player's fold limiter leaves a single FAP there alone) nor stretch an
// edge by more than 0.6 of its length (muscles: up to a tenth of the range): a
// muscle that would is replaced by the deformer; a deformer that would is
// widened, then (lip corners, the cheeks beside them, brows) made to reach
// across the opening beside its FP, then fold-relaxed (fap_mapping.cpp,
// calibrate_side). Triangles that close an opening (upper to lower lip or lid)
// are exempt.
//
// Joint calibration (FAPs acting together): neighbouring FAPs' fields overlap
// (4, 8, 9, 51, 55, 56 all lift the upper lip), so summing the single-FAP
// drives moves each FP 1.2-14x its target. At build, translation FAPs whose
// drives move each other's FPs by > 3% of a FAPU form groups (Rig::fap_groups,
// derived from the fields: the lips, cheeks, brows); each group stores every
// FAP's response (per sign) at every FP of the group and every FP's three axis
// deformers as correctors. Per frame, for a group with two or more non-zero
// FAPs, fap_to_pose solves a small regularised least-squares system in the
// FPs' skinned frame (jaw) for effective FAP values (signs kept, else the other
// side or 0) and corrector weights, so each FP moves by its own FAPs' v·FAPU
// and not along the other axes. A FAP alone is driven exactly as before.
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include <string>

#include "fba/face/face.h"
#include "fba/mapping/fap_joint_solve.h"
#include "fba/standard/fap_values.h"
#include "fba/rig/rig.h"

namespace fba {

// What the table says for one FAP (names of rig elements, readable).
struct FapRule {
  int fap;               // 3..68
  const char* positive;  // muscle name, "jaw", "head", "eye", "deformer", "tongue"
  const char* negative;  // for v < 0 ("" when unidirectional or same as positive)
};

// The rule of FAP n (3..68).
const FapRule& fap_rule(int n);

// The displacement FAP n alone asks of its FP at value v (FAPU counts), in
// model units on the neutral face: v·FAPU along the FAP's axis; a lip corner
// drawn in (FAPs 6, 7, 53, 54 at v < 0) also moves forward (+Z) by 0.2 times its
// inward motion (fap_mapping.cpp kCornerForward). Zero for FAPs other than
// translations along an axis (joints, tongue roll).
glm::dvec3 fap_target_displacement(const Fapu& fapu, int n, double v);

// Adds the region deformers the FAPs need to `rig` and fills rig->drives. Called
// by build_rig(); rig must already hold the muscles and joints. Errors: none
// beyond kInvalidArgument for a rig without skin; FAPs the face cannot show get
// FapAction::kNone and a note.
Status calibrate_fap_mapping(const Face& face, const RigOptions& options, Rig* rig);

// Turns current FAP values into a pose (weights and joint transforms). `pose` must
// come from make_pose(rig); no allocation (the joint solve uses fixed-size
// arrays, O(rows³) per active group, rows <= 3·kMaxGroupFps). FAPs 1, 2 are ignored (already
// expanded into low-level values); non-finite values count as 0.
void fap_to_pose(const Rig& rig, const FapValues& values, Pose* pose);
// Same, with a caller-owned workspace (make_joint_solve_workspace(rig)) that
// keeps the joint solve's state from frame to frame (faster on streams; same
// results to float noise). nullptr: none.
void fap_to_pose(const Rig& rig, const FapValues& values, Pose* pose, JointSolveWorkspace* workspace);

}  // namespace fba
