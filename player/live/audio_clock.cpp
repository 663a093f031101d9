// Based on: the SDL2 audio API (SDL_LoadWAV, SDL_OpenAudioDevice with a
// callback, SDL_LockAudioDevice, SDL_PauseAudioDevice), and the usual
// "samples delivered minus device latency" position estimate of media players.
#include "player/live/audio_clock.h"

#include <SDL.h>

#include <algorithm>
#include <cstring>

namespace fba::player {

AudioClock::~AudioClock() { close(); }

Status AudioClock::open(const std::string& wav_path) {
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0)
    return Status::error(Errc::kIoError, std::string("no audio: ") + SDL_GetError());
  sdl_audio_ = true;
  SDL_AudioSpec spec{};
  Uint8* data = nullptr;
  Uint32 bytes = 0;
  if (!SDL_LoadWAV(wav_path.c_str(), &spec, &data, &bytes)) {
    const Status s = Status::error(Errc::kIoError, wav_path + ": cannot read as WAV: " + SDL_GetError());
    close();
    return s;
  }
  wav_ = data;
  wav_bytes_ = bytes;
  frame_bytes_ = std::max(1, static_cast<int>(SDL_AUDIO_BITSIZE(spec.format) / 8 * spec.channels));
  rate_ = spec.freq > 0 ? spec.freq : 44100;
  silence_ = spec.format == AUDIO_U8 ? 0x80 : 0;
  duration_ = static_cast<double>(bytes / frame_bytes_) / rate_;
  spec.samples = kBufferFrames;
  spec.callback = &AudioClock::callback;
  spec.userdata = this;
  SDL_AudioSpec have{};
  device_ = SDL_OpenAudioDevice(nullptr, 0, &spec, &have, 0);  // SDL converts to the device
  if (device_ == 0) {
    const Status s = Status::error(Errc::kIoError, std::string("cannot open an audio device: ") + SDL_GetError());
    close();
    return s;
  }
  return Status::success();
}

void AudioClock::close() {
  if (device_) SDL_CloseAudioDevice(device_);
  device_ = 0;
  if (wav_) SDL_FreeWAV(wav_);
  wav_ = nullptr;
  if (sdl_audio_) SDL_QuitSubSystem(SDL_INIT_AUDIO);
  // The last subsystem gone: SDL_Quit also ends SDL's D-Bus connection (else it leaks).
  if (sdl_audio_ && SDL_WasInit(SDL_INIT_EVERYTHING) == 0) SDL_Quit();
  sdl_audio_ = false;
}

void AudioClock::callback(void* self, std::uint8_t* stream, int len) {
  static_cast<AudioClock*>(self)->fill(stream, len);
}

void AudioClock::fill(std::uint8_t* stream, int len) {
  const std::int64_t frames = len / frame_bytes_;
  const std::int64_t total = wav_bytes_ / frame_bytes_;
  std::int64_t have = std::clamp<std::int64_t>(total - next_frame_, 0, frames);
  if (have > 0) std::memcpy(stream, wav_ + next_frame_ * frame_bytes_, static_cast<size_t>(have * frame_bytes_));
  if (have * frame_bytes_ < len)
    std::memset(stream + have * frame_bytes_, silence_, static_cast<size_t>(len - have * frame_bytes_));
  next_frame_ += frames;
  callback_frame_ = next_frame_;
  callback_time_ = Clock::now();
  have_callback_ = true;
}

void AudioClock::set_paused(bool paused) {
  if (device_) SDL_PauseAudioDevice(device_, paused ? 1 : 0);
}

void AudioClock::seek(double seconds) {
  if (!device_) return;
  SDL_LockAudioDevice(device_);
  seek_seconds_ = std::max(0.0, seconds);
  next_frame_ = static_cast<std::int64_t>(seek_seconds_ * rate_);
  have_callback_ = false;
  last_heard_ = seek_seconds_;
  SDL_UnlockAudioDevice(device_);
}

double AudioClock::seconds() {
  if (!device_) return 0.0;
  SDL_LockAudioDevice(device_);
  double heard = seek_seconds_;
  if (have_callback_) {
    const double since = std::chrono::duration<double>(Clock::now() - callback_time_).count();
    const double buffer = static_cast<double>(kBufferFrames) / rate_;
    heard = static_cast<double>(callback_frame_) / rate_ - buffer + std::min(since, buffer);
  }
  heard = std::max({heard, last_heard_, 0.0});
  last_heard_ = heard;
  SDL_UnlockAudioDevice(device_);
  return heard;
}

}  // namespace fba::player
