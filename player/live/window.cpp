// Based on: the SDL2 API (SDL_CreateWindow, SDL_GetWindowSurface,
// SDL_ConvertPixels, SDL_UpdateWindowSurface, SDL_WaitEventTimeout,
// SDL_RegisterEvents/SDL_PushEvent) as documented in SDL 2.26.
#include "player/live/window.h"

#include <SDL.h>

#include <cstdlib>

namespace fba::player {

PlayWindow::~PlayWindow() { close(); }

Status PlayWindow::open(const std::string& title, int width, int height) {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  const char* hint = "; `fbaplayer render IN -o DIR` writes the frames as PNG files (or --video OUT.mp4) instead";
  if ((!x || !*x) && (!w || !*w))
    return Status::error(Errc::kUnsupported, std::string("no window available: $DISPLAY is not set") + hint);
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0)
    return Status::error(Errc::kUnsupported,
                         std::string("no window available: cannot open the display (") + SDL_GetError() + ")" + hint);
  sdl_video_ = true;
  SDL_Window* win = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, width, height,
                                     SDL_WINDOW_SHOWN);
  if (!win) {
    close();
    return Status::error(Errc::kUnsupported, std::string("cannot open a window: ") + SDL_GetError() + hint);
  }
  window_ = win;
  width_ = width;
  height_ = height;
  wake_event_ = SDL_RegisterEvents(1);
  return Status::success();
}

void PlayWindow::close() {
  if (window_) SDL_DestroyWindow(static_cast<SDL_Window*>(window_));
  window_ = nullptr;
  if (sdl_video_) SDL_QuitSubSystem(SDL_INIT_VIDEO);
  // The last subsystem gone: SDL_Quit also ends SDL's D-Bus connection (else it leaks).
  if (sdl_video_ && SDL_WasInit(SDL_INIT_EVERYTHING) == 0) SDL_Quit();
  sdl_video_ = false;
}

Status PlayWindow::present(const fba::Image& image) {
  if (!window_) return Status::error(Errc::kInvalidArgument, "the window is not open");
  if (image.width != width_ || image.height != height_)
    return Status::error(Errc::kInvalidArgument, "frame size differs from the window's");
  SDL_Window* win = static_cast<SDL_Window*>(window_);
  SDL_Surface* surface = SDL_GetWindowSurface(win);
  if (!surface) return Status::error(Errc::kIoError, std::string("window surface: ") + SDL_GetError());
  if (SDL_MUSTLOCK(surface)) SDL_LockSurface(surface);
  // RGBA bytes in memory are SDL's ABGR8888 on little-endian machines, RGBA8888 on big-endian.
  const Uint32 src_format = SDL_BYTEORDER == SDL_LIL_ENDIAN ? SDL_PIXELFORMAT_ABGR8888 : SDL_PIXELFORMAT_RGBA8888;
  const int rc = SDL_ConvertPixels(width_, height_, src_format, image.rgba.data(), width_ * 4,
                                   surface->format->format, surface->pixels, surface->pitch);
  if (SDL_MUSTLOCK(surface)) SDL_UnlockSurface(surface);
  if (rc != 0) return Status::error(Errc::kIoError, std::string("cannot convert the frame: ") + SDL_GetError());
  if (SDL_UpdateWindowSurface(win) != 0)
    return Status::error(Errc::kIoError, std::string("cannot present the frame: ") + SDL_GetError());
  return Status::success();
}

PlayKey PlayWindow::wait(int timeout_ms) {
  SDL_Event e;
  if (!SDL_WaitEventTimeout(&e, timeout_ms < 0 ? 0 : timeout_ms)) return PlayKey::kNone;
  do {
    if (e.type == SDL_QUIT) return PlayKey::kQuit;
    if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_CLOSE) return PlayKey::kQuit;
    if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_EXPOSED) return PlayKey::kRedraw;
    if (e.type == SDL_KEYDOWN) {
      switch (e.key.keysym.sym) {
        case SDLK_q:
        case SDLK_ESCAPE: return PlayKey::kQuit;
        case SDLK_SPACE: return PlayKey::kPause;
        case SDLK_LEFT: return PlayKey::kLeft;
        case SDLK_RIGHT: return PlayKey::kRight;
        case SDLK_HOME: return PlayKey::kHome;
        case SDLK_s: return PlayKey::kSave;
        default: break;
      }
    }
  } while (SDL_PollEvent(&e));
  return PlayKey::kNone;
}

void PlayWindow::wake() {
  if (wake_event_ == static_cast<unsigned>(-1) || wake_event_ == 0) return;
  SDL_Event e{};
  e.type = wake_event_;
  SDL_PushEvent(&e);
}

}  // namespace fba::player
