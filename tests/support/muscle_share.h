// How much of a (FAP, sign)'s FP motion comes from muscle fields (issue 15),
// computed by the tests from the rig's drives and fields alone (gain x the
// field's delta at the FP, projected on the FAP's axis, summed by field kind):
// a second computation beside fba/eval's fap_drive_shares, which the eval rows
// report.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fba/face/face.h"
#include "fba/rig/rig.h"

namespace fba::test {

// The (FAP, sign) rows whose anatomy names a muscle: 4−, 5−, 6±, 7±,
// 8−, 9−, 10−, 11−, 12±, 13±, 19+..22+, 31±, 32±, 33+..38+, 39+, 40+, 41+, 42+,
// 51−, 52−, 53±, 54±, 55−..58−, 59±, 60±, 61−, 62−, 63+ (49 rows).
std::vector<std::pair<int, int>> anatomical_drives();

struct MuscleShare {
  double muscle = 0.0;     // share of the on-axis target from muscle fields
  double corrector = 0.0;  // |deformer motion at the FP| / |on-axis target|
};

// A row counts as muscle-driven from this share on (the 80%).
constexpr double kMuscleDrivenShare = 0.8;

// On the neutral mesh the drive is linear: the FP of FAP n moves by
// Σ gain·|v|·D_f(FP) at the FAP's test value v (fap_test_value) with `sign`.
// The face must have the FAP's FP.
MuscleShare measure_muscle_share(const Face& face, const Rig& rig, int n, int sign);

// "12+" / "12-".
std::string row_name(int n, int sign);

}  // namespace fba::test
