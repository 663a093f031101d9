// AudioClock: plays a WAV file on the default SDL2 audio device and tells the
// position being heard, the clock `fbaplayer play --audio` shows frames by.
//
// The device pulls the sound in buffers of kBufferFrames sample frames through
// a callback; the position heard is estimated as the samples handed to the
// device, minus the buffer just handed over, plus the time since that
// callback (at most one buffer): the sound leaves the device about one buffer
// after the callback that supplied it. The estimate never goes back (except on
// seek) and is exact to about one buffer (23 ms at 44.1 kHz). After the end of
// the file the device plays silence and the position keeps running, so a
// stream longer than its sound plays to its end.
//
// The file is converted by SDL to the device's format when they differ.
// Thread-safe: the callback runs on SDL's audio thread, the rest on the
// caller's (device locked around shared state). Errors (open): kIoError (the
// file cannot be read as WAV, no audio device).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "fba/standard/status.h"

namespace fba::player {

class AudioClock {
 public:
  static constexpr int kBufferFrames = 1024;

  AudioClock() = default;
  ~AudioClock();
  AudioClock(const AudioClock&) = delete;
  AudioClock& operator=(const AudioClock&) = delete;

  // Loads the WAV and opens the device, paused at 0.
  Status open(const std::string& wav_path);
  void close();

  void set_paused(bool paused);
  void seek(double seconds);
  // The position being heard, seconds (>= 0).
  double seconds();
  double duration() const { return duration_; }

 private:
  static void callback(void* self, std::uint8_t* stream, int len);
  void fill(std::uint8_t* stream, int len);

  using Clock = std::chrono::steady_clock;
  std::uint32_t device_ = 0;
  std::uint8_t* wav_ = nullptr;
  std::uint32_t wav_bytes_ = 0;
  int frame_bytes_ = 1;
  int rate_ = 44100;
  std::uint8_t silence_ = 0;
  double duration_ = 0.0;
  bool sdl_audio_ = false;
  // Shared with the callback (device locked).
  std::int64_t next_frame_ = 0;        // next sample frame to hand to the device
  std::int64_t callback_frame_ = 0;    // next_frame_ after the last callback
  Clock::time_point callback_time_{};  // when the last callback ran
  bool have_callback_ = false;         // a callback ran since the last seek
  double seek_seconds_ = 0.0;
  double last_heard_ = 0.0;            // keeps the estimate monotonic
};

}  // namespace fba::player
