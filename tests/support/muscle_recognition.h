// Muscle recognition (issue 5 "Evaluation", like the paper's Fig. 10/11 but
// stricter): for every muscle of a face's rig, is its action the muscle's?
//
// A muscle field is contracted alone from the neutral face to "full
// contraction": the weight at which its largest vertex displacement is a
// quarter of the muscle's length |AP − IP| (linear; real muscles shorten by
// up to about a third) or a quarter of its semi-minor axis (sphincter), and
// passes when
//  1. direction: a linear muscle moves the skin vertex nearest its insertion
//     point IP towards its attachment AP (direction cosine >= 0.9); a sphincter
//     (each half of a split orbicularis oculi) moves every vertex towards its
//     epicentre (positive component along EP − p);
//  2. zone: no vertex outside the muscle's geometric zone (the paper's
//     conditions: |p − AP| <= Rf and the cone, or the ellipsoid) moves, and no
//     vertex of another mesh moves;
//  3. openings: no vertex on the wrong side of the mouth or an eye moves. The
//     lips and lids are recognised independently of the rig: a skin vertex is
//     on the upper lip when its front projection (x, y) lies in the polygon of
//     the outer upper-lip FPs (8.4 8.6 8.1 8.5 8.3) and the inner ones (2.4 2.6
//     2.2 2.7 2.5), in front of the mouth (z above the lowest of those FPs minus
//     half the mouth width); likewise the lower lip (8.3 8.7 8.2 8.8 8.4 / 2.5
//     2.9 2.3 2.8 2.4), the upper lid (outer corner, 3.13/3.14, inner corner,
//     3.1/3.2) and the lower lid (outer corner, 3.3/3.4, inner corner,
//     3.9/3.10). Forbidden: the lower lip for muscles above the mouth, the upper
//     lip for those below it, every lip for brow, cheek and eyelid muscles, every
//     lid except its own for the orbicularis oculi (upper half: not the lower lid
//     and vice versa);
//  4. no flipped triangle (normal turned > 90 degrees) of the skin.
// Jaw (issue 5): opening the jaw (FAP 3 alone at a quarter of its range) moves
// FPs 2.1, 2.3, 2.10, 8.2 by at least 25% of the drop of 2.1 and the lower teeth
// (mean) likewise, and moves 2.2, 8.1, 9.3 and the eyeballs by at most 2% of it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "tests/support/face_variants.h"
#include "fba/muscles/muscle_table.h"
#include "fba/rig/rig.h"
#include "fba/standard/status.h"

namespace fba::eval {

struct MuscleResult {
  int muscle = -1;        // index into muscle_table()
  bool built = false;     // the rig has its field(s)
  bool direction = false;
  bool zone = false;
  bool openings = false;
  bool no_flip = false;
  std::string detail;     // what failed, readable
  bool ok() const { return built && direction && zone && openings && no_flip; }
};

struct JawResult {
  bool ok = false;
  std::string detail;
};

struct FaceRecognition {
  std::vector<MuscleResult> muscles;  // kNumMuscles entries
  JawResult jaw;
};

// Builds the rig of `face` with `options` and checks every muscle and the jaw.
// Errors: build_rig's.
Status recognise(const Face& face, const RigOptions& options, FaceRecognition* out);

// Pass counts per muscle and vertex class, for the printed table.
struct RecognitionTable {
  std::array<std::array<int, kNumVertexClasses>, kNumMuscles> passed{};
  std::array<std::array<int, kNumVertexClasses>, kNumMuscles> total{};
  std::array<int, kNumVertexClasses> jaw_passed{};
  std::array<int, kNumVertexClasses> jaw_total{};
  std::vector<std::string> failures;  // "variant: muscle: detail"

  void add(const std::string& variant_name, VertexClass c, const FaceRecognition& r);
  // The table as text: one row per muscle, "passed/total (rate%)" per class.
  std::string format(const char* title) const;
};

}  // namespace fba::eval
