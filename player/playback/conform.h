// Conformance runs (`fbaplayer conform`): decode every stream of a folder and
// compare it with its reference decode; animate every stream on a face and
// check that no triangle flips and no vertex explodes.
//
// Layout understood (shared/conformance/fba and samples/conformance): streams
// (.fba in any letter case, and .fap) in DIR or DIR/streams; the reference
// decode of NAME.x is NAME.fap and/or NAME.bap in <stream dir>/expected,
// <stream dir>/../expected, or (for binary streams) beside the stream. Files
// inside an `expected` folder are references, never streams.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/rig/rig.h"
#include "fba/standard/status.h"

namespace fba::player {

struct ConformCase {
  std::string name;          // file name of the stream
  std::string stream;        // path
  std::string expected_fap;  // "" when there is none
  std::string expected_bap;
};

// The cases of a folder, sorted by name. Errors: kIoError when dir is not a folder.
Status find_conform_cases(const std::string& dir, std::vector<ConformCase>* cases);

struct ConformResult {
  ConformCase c;
  bool decode_checked = false;  // a reference decode was found
  bool decode_ok = false;
  bool animate_checked = false;  // a face was given
  bool animate_ok = false;
  std::int64_t frames = 0;  // stream frames decoded
  std::string message;      // "ok", or the first difference / failure
  double seconds = 0;
  bool passed() const { return (!decode_checked || decode_ok) && (!animate_checked || animate_ok) && message == "ok"; }
};

// Runs one case: the decode comparison (when it has a reference) and, when
// `rig` is given (built from `face`), the animation check over every output frame.
ConformResult run_conform_case(const ConformCase& c, const Face* face, const Rig* rig);

// JUnit XML (one testsuite, one testcase per stream), written atomically.
Status write_junit(const std::string& path, const std::string& suite, const std::vector<ConformResult>& results);

}  // namespace fba::player
