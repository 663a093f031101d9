// The sample body (samples/bodies/makehuman.glb) for the body tests and the
// body benchmark: the one place they load it, and the one place they put a
// rig on it and open a stream to play on it.
//
//   Body body;
//   const Status s = test::load_sample_body(&body);
//   ASSERT_TRUE(s.ok()) << s.message;          // a load failure fails: never a skip
//
//   test::SampleBodyPlay<BodyFaceRig> play;
//   const Status s = test::open_sample_body_play(stream, BapConvention::kVisage, units, &play);
//   ASSERT_TRUE(s.ok()) << s.message;
//   while (play.playback.next(&fv, &n)) play.rig.animate(fv, play.playback.bap_values(), &frame);
//
// The body is committed, so a missing or unreadable one is an error here like
// any other (the message names the file).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fba/body/bap_semantics.h"
#include "fba/body/body.h"
#include "fba/body/body_face_rig.h"
#include "fba/body/body_rig.h"
#include "fba/standard/status.h"
#include "player/playback/playback.h"

namespace fba::test {

// FBA_SOURCE_DIR/samples/bodies/makehuman.glb.
std::filesystem::path sample_body_path();

// player::read_gltf_body on sample_body_path(). Errors: read_gltf_body's (its
// messages name the file). Its warnings go to `warnings` when given.
Status load_sample_body(Body* out, std::vector<std::string>* warnings = nullptr);

// The sample body, a rig on it (BodyRig or BodyFaceRig) and a stream open to
// play on it. Filled in place (the rig points at `body`): not copyable.
template <typename RigT>
struct SampleBodyPlay {
  Body body;
  RigT rig;
  player::Playback playback;

  SampleBodyPlay() = default;
  SampleBodyPlay(const SampleBodyPlay&) = delete;
  SampleBodyPlay& operator=(const SampleBodyPlay&) = delete;
};

// load_sample_body, rig.init(body, convention, units), playback.open(stream).
// Errors: the first that fails, its message saying which step (and the file).
template <typename RigT>
Status open_sample_body_play(const std::string& stream, BapConvention convention, const BapUnits& units,
                             SampleBodyPlay<RigT>* out);

extern template Status open_sample_body_play(const std::string&, BapConvention, const BapUnits&,
                                             SampleBodyPlay<BodyRig>*);
extern template Status open_sample_body_play(const std::string&, BapConvention, const BapUnits&,
                                             SampleBodyPlay<BodyFaceRig>*);

}  // namespace fba::test
