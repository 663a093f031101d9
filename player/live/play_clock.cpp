// Based on: a pausable stopwatch (steady_clock origin + accumulated base), and
// for --audio the device position of player/live/audio_clock.h.
#include "player/live/play_clock.h"

#include "player/live/audio_clock.h"

namespace fba::player {

void PlayClock::start(double seconds) {
  started_ = true;
  paused_ = false;
  base_ = seconds;
  origin_ = Clock::now();
  if (audio_) {
    audio_->seek(seconds);
    audio_->set_paused(false);
  }
}

void PlayClock::set_paused(bool paused) {
  if (!started_ || paused == paused_) return;
  base_ = seconds();
  origin_ = Clock::now();
  paused_ = paused;
  if (audio_) {
    if (paused) {
      audio_->set_paused(true);
      audio_->seek(base_);  // resume where the picture stopped
    } else {
      audio_->set_paused(false);
    }
  }
}

void PlayClock::seek(double seconds) {
  base_ = seconds < 0.0 ? 0.0 : seconds;
  origin_ = Clock::now();
  if (audio_) audio_->seek(base_);
}

double PlayClock::seconds() const {
  if (!started_) return 0.0;
  if (paused_) return base_;
  if (audio_) return audio_->seconds();
  return base_ + std::chrono::duration<double>(Clock::now() - origin_).count();
}

}  // namespace fba::player
