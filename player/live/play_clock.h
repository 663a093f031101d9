// PlayClock: the presentation clock of `fbaplayer play`: seconds of stream
// time, from a monotonic clock or from the sound being heard.
//
// Without audio: std::chrono::steady_clock since start(), minus the time spent
// paused, plus seeks. With an AudioClock (player/live/audio_clock.h) attached:
// the audio device's position (what is being heard), so the picture follows
// the sound even when the device runs slower or faster than the wall clock.
// Not thread-safe (the player's main thread only).
#pragma once

#include <chrono>

namespace fba::player {

class AudioClock;

class PlayClock {
 public:
  // `audio` (optional) outlives the clock; it drives the time when given.
  explicit PlayClock(AudioClock* audio = nullptr) : audio_(audio) {}

  // Starts (or restarts) at stream time `seconds`, running.
  void start(double seconds = 0.0);
  bool started() const { return started_; }
  void set_paused(bool paused);
  bool paused() const { return paused_; }
  // Moves to stream time `seconds` (>= 0), keeping the paused state.
  void seek(double seconds);
  // Stream time now (0 before start()).
  double seconds() const;

 private:
  using Clock = std::chrono::steady_clock;
  AudioClock* audio_ = nullptr;
  bool started_ = false;
  bool paused_ = false;
  Clock::time_point origin_{};  // steady time of stream time `base_`
  double base_ = 0.0;           // stream time at origin_ (or while paused)
};

}  // namespace fba::player
