#include "player/playback/playback.h"

namespace fba::player {

Status Playback::open(const std::string& stream, const PlaybackOptions& options, const std::string& bap) {
  table_ = options.table ? options.table : &default_high_level_table();
  state_ = FapState(options.state);
  have_pending_ = false;
  source_done_ = false;
  next_output_ = 0;
  stream_frames_ = 0;
  bap_.fill(0);
  return source_.open(stream, bap);
}

bool Playback::next(FapValues* values, std::int64_t* frame_number) {
  if (!source_.status().ok()) return false;
  // Pull the look-ahead frame if there is none.
  if (!have_pending_ && !source_done_) {
    have_pending_ = source_.next(&pending_);
    if (!have_pending_) {
      source_done_ = true;
      if (!source_.status().ok()) return false;
    }
  }
  // The end: nothing pending, and every frame number up to the last one was output.
  if (!have_pending_) return false;
  // Apply every stream frame whose number has been reached.
  while (have_pending_ && pending_.frame_number <= next_output_) {
    if (pending_.has_fap) state_.apply(pending_.fap);
    if (pending_.has_bap) apply_bap_frame(pending_.bap, &bap_);
    ++stream_frames_;
    have_pending_ = source_.next(&pending_);
    if (!have_pending_) {
      source_done_ = true;
      if (!source_.status().ok()) return false;
    }
  }
  values->clear();
  state_.fill(values);
  add_high_level_faps(*table_, values);
  *frame_number = next_output_++;
  return true;
}

}  // namespace fba::player
