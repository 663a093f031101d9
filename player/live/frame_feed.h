// FrameFeed: a FAP (and BAP) stream decoded on a thread of its own, as fast as
// its input arrives, into the complete FAP and BAP values of every output frame
// (the timeline that `fbaplayer play` shows, seeks and loops in).
//
// Output frames follow player/playback.h: frame k holds the state after every
// stream frame numbered <= k (skipped frame numbers hold the previous values;
// FAP 1 and 2 expanded through the default high-level table; a BAP keeps its
// last value until the stream carries it again, 0 before). Unlike Playback,
// frame k is available as soon as stream frame k is complete — no look-ahead —
// so a live sender's frame is shown without waiting for the next one.
//
// Input: a file (.fap, .bap or .fba, a .fap with a .bap beside it: any kind
// codec::FapSource opens), or a
// LiveInput (player/live/live_input.h) whose relay pipe is read by the decoder
// that fits the stream's first bytes. Each output frame records its arrival
// time (steady clock, when the decoder completed it). `notify` (optional) is
// called from the decoding thread after each new frame and at the end.
//
// Memory: the timeline keeps every output frame's values (kNumFaps doubles,
// 544 bytes a frame: 49 MB for an hour at 25 fps; from the first frame that
// carries BAPs on, kNumBaps ints more, 1 184 bytes a frame); at most kMaxFrames
// frames (an error beyond). Errors (status()): the decoders' ("file:line: ..." /
// "name: bit N: ...", the live input's name in place of the pipe's), a live
// .bap text stream (send .fba), too many frames. Frames before an error stay
// available.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fba/body/bap_semantics.h"
#include "fba/standard/fap_values.h"
#include "fba/standard/status.h"
#include "player/live/live_input.h"

namespace fba::player {

class FrameFeed {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::int64_t kMaxFrames = 360000;  // 4 h at 25 fps

  FrameFeed();
  ~FrameFeed();
  FrameFeed(const FrameFeed&) = delete;
  FrameFeed& operator=(const FrameFeed&) = delete;

  // Opens a file, with an optional .bap played beside a .fap (errors of the
  // open are returned: the frame rate is known after it), and starts decoding it.
  Status start_file(const std::string& path, const std::string& bap = "", std::function<void()> notify = {});
  // Starts decoding what `input` (started, outliving the feed) relays.
  void start_live(LiveInput* input, std::function<void()> notify = {});
  // Stops decoding (and the live input, which unblocks the decoder) and joins the thread.
  void stop();

  // Output frames available so far.
  std::int64_t size() const;
  // The input has ended, cleanly or with an error.
  bool done() const;
  Status status() const;
  // Frames per second; 0 until known (a live stream's header or first plane).
  double frame_rate() const;
  std::vector<std::string> warnings() const;

  // Values of output frame k (< size()) into *values (viseme/expression fields empty)
  // and *baps (all 0 while the stream has carried no BAPs).
  void values(std::int64_t k, FapValues* values, BapValues* baps) const;
  Clock::time_point arrival(std::int64_t k) const;

 private:
  struct Stored {
    std::array<double, kNumFaps> value;
    Clock::time_point arrival;
  };
  void run_file();
  void run_live();
  // Appends stream frame number `number` with state `values` and `baps`
  // (nullptr: no BAPs so far) (thread only).
  bool add(std::int64_t number, const FapValues& values, const BapValues* baps);
  void end(const Status& s);

  struct Reader;  // the decoder in use (frame_feed.cpp)
  std::unique_ptr<Reader> reader_;
  std::string path_;
  LiveInput* live_ = nullptr;
  std::function<void()> notify_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};

  mutable std::mutex mutex_;
  std::vector<Stored> frames_;
  std::vector<BapValues> baps_;  // per output frame once a frame carried BAPs, else empty
  bool done_ = false;
  Status status_;
  double frame_rate_ = 0.0;
  std::vector<std::string> warnings_;
};

}  // namespace fba::player
