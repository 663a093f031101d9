// The body part of a conformance run: play a stream's BAPs on a body and check
// every output frame (fbaplayer conform).
//
// Checks: the body's skin weights sum to 1 (once); per output frame, every
// skinned vertex is finite and lies within `bound` metres of the neutral
// body's bounding box.
#pragma once

#include <cstdint>
#include <string>

#include "fba/body/body_rig.h"

namespace fba::player {

struct BodyCheck {
  bool checked = false;  // the stream carries BAPs
  bool ok = false;
  std::int64_t frames = 0;     // output frames checked
  double max_excursion = 0.0;  // largest vertex distance outside the neutral box, metres
  std::string message;         // "ok" or the first failure ("frame N: ...")
};

BodyCheck check_body_stream(const std::string& stream, const BodyRig& rig, double bound = 0.5);

}  // namespace fba::player
