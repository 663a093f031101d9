// PlayWindow: the SDL2 window `fbaplayer play` shows frames in, and its keys.
//
// The window is exactly the frame's size (not resizable): an RGBA image is
// converted into the window surface (SDL_ConvertPixels, no scaling, no
// filtering) and presented with SDL_UpdateWindowSurface, so the pixels on
// screen are the image's bytes. Events from other threads (a frame rendered,
// a stream frame arrived) wake wait() through wake() (SDL_PushEvent, which SDL
// documents as thread-safe).
//
// Errors (open): kUnsupported when no display is available (no $DISPLAY /
// $WAYLAND_DISPLAY, or SDL cannot open one), with a hint to use `render`.
#pragma once

#include <string>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

// kRedraw: the window was uncovered, show the frame again.
enum class PlayKey { kNone, kQuit, kPause, kLeft, kRight, kHome, kSave, kRedraw };

class PlayWindow {
 public:
  PlayWindow() = default;
  ~PlayWindow();
  PlayWindow(const PlayWindow&) = delete;
  PlayWindow& operator=(const PlayWindow&) = delete;

  Status open(const std::string& title, int width, int height);
  void close();

  // Shows `image` (width x height of open()). Errors: kInvalidArgument (size), SDL's.
  Status present(const fba::Image& image);
  // Waits up to `timeout_ms` (>= 0) for an event; returns the key pressed (or
  // kQuit when the window is closed), kNone on timeout or any other event.
  PlayKey wait(int timeout_ms);
  // Thread-safe: makes a pending wait() return.
  void wake();

 private:
  void* window_ = nullptr;  // SDL_Window
  int width_ = 0, height_ = 0;
  unsigned wake_event_ = 0;
  bool sdl_video_ = false;
};

}  // namespace fba::player
