// Playback: a stream (.fap, .fba, .fap + .bap) turned into the complete FAP
// values of every output frame. The one loop that render, export, eval and
// conform share.
//
// Output frames are numbered 0, 1, 2, ... at the stream's frame rate up to the
// last frame number the stream carries; a frame number the stream skips shows
// the values of the last frame before it (skipped frames are held). Per output
// frame: every stream frame with that number is applied to a FapState (held
// FAPs, left/right interpolation, optional inner/outer lip copying), then FAP 1
// and 2 are expanded through the high-level table.
//
// Based on: shared/DESIGN.md "Missing FAPs", "FAP 1 and 2"; spec §5.3 (skip frames).
// Memory does not depend on the stream's length; next() does not allocate.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "codec/fap_source.h"
#include "fba/body/bap_semantics.h"
#include "fba/standard/fap_state.h"
#include "fba/standard/fap_values.h"
#include "fba/standard/high_level_faps.h"
#include "fba/standard/status.h"

namespace fba::player {

struct PlaybackOptions {
  FapStateOptions state;                  // left/right on, lips off by default
  const HighLevelTable* table = nullptr;  // nullptr: default_high_level_table()
};

class Playback {
 public:
  // Opens the stream (and an optional .bap beside a .fap). Errors: as FapSource.
  Status open(const std::string& stream, const PlaybackOptions& options = {},
              const std::string& bap = "");

  double frame_rate() const { return source_.frame_rate(); }
  // Header frame count for text streams (output frames = last frame number + 1), -1 for .fba.
  std::int64_t declared_frames() const { return source_.frame_count(); }

  // Advances to the next output frame. Fills *values (complete state) and
  // *frame_number. false at the end of the stream or on an error (status()).
  bool next(FapValues* values, std::int64_t* frame_number);

  // The stream can carry BAPs (a .bap, an .fba with a body part, .fap + .bap).
  bool has_bap() const { return source_.has_bap(); }
  bool has_fap() const { return source_.has_fap(); }
  // The .bap text file's layout (what decides its dialect: player/playback/bap_stream.h),
  // nullptr for BAPs from an .fba stream or none.
  const codec::BapTextLayout* bap_text_layout() const { return source_.bap_text_layout(); }
  // Complete BAP values of the last output frame: a BAP the stream has not
  // carried since keeps its last value (0 before the first).
  const BapValues& bap_values() const { return bap_; }

  const Status& status() const { return source_.status(); }
  std::vector<std::string> warnings() const { return source_.warnings(); }
  // The stream frames applied so far (not counting held output frames).
  std::int64_t stream_frames() const { return stream_frames_; }

 private:
  codec::FapSource source_;
  const HighLevelTable* table_ = nullptr;
  FapState state_;
  BapValues bap_{};
  codec::StreamFrame pending_;
  bool have_pending_ = false;
  bool source_done_ = false;
  std::int64_t next_output_ = 0;
  std::int64_t stream_frames_ = 0;
};

}  // namespace fba::player
