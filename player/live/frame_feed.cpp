// Based on: player/playback.cpp (the same FapState + high-level expansion per
// output frame, held frames for skipped numbers), without its one-frame
// look-ahead: a frame is published as soon as the decoder returns it.
#include "player/live/frame_feed.h"

#include "codec/fap_source.h"
#include "codec/fap_text.h"
#include "codec/fba_decoder.h"
#include "fba/standard/fap_state.h"
#include "fba/standard/high_level_faps.h"

namespace fba::player {

// One of the three decoders, behind one next().
struct FrameFeed::Reader {
  codec::FapSource source;  // files
  codec::FbaDecoder fba;    // live binary
  codec::FapTextReader text;  // live text
  enum class Use { kSource, kFba, kText } use = Use::kSource;
  std::string pipe_path, name;  // live: messages name the input, not the pipe

  bool next(codec::StreamFrame* f) {
    switch (use) {
      case Use::kSource: return source.next(f);
      case Use::kFba: return fba.next_frame(f);
      case Use::kText:
        if (!text.next_frame(&f->fap)) return false;
        f->has_fap = true;
        f->has_bap = false;
        f->frame_number = f->fap.frame_number;
        return true;
    }
    return false;
  }
  Status status() const {
    Status s = use == Use::kSource ? source.status() : use == Use::kFba ? fba.status() : text.status();
    return rename(s);
  }
  Status rename(Status s) const {
    if (!pipe_path.empty() && s.message.rfind(pipe_path, 0) == 0)
      s.message = name + s.message.substr(pipe_path.size());
    return s;
  }
  std::vector<std::string> warnings() const {
    std::vector<std::string> w = use == Use::kSource ? source.warnings()
                                 : use == Use::kText ? text.warnings() : std::vector<std::string>{};
    for (std::string& m : w) m = rename(Status::error(Errc::kSyntax, m)).message;
    return w;
  }
};

FrameFeed::FrameFeed() = default;
FrameFeed::~FrameFeed() { stop(); }

Status FrameFeed::start_file(const std::string& path, const std::string& bap, std::function<void()> notify) {
  reader_ = std::make_unique<Reader>();
  if (Status s = reader_->source.open(path, bap); !s) return s;
  frame_rate_ = reader_->source.frame_rate();
  notify_ = std::move(notify);
  path_ = path;
  thread_ = std::thread([this] { run_file(); });
  return Status::success();
}

void FrameFeed::start_live(LiveInput* input, std::function<void()> notify) {
  reader_ = std::make_unique<Reader>();
  live_ = input;
  notify_ = std::move(notify);
  thread_ = std::thread([this] { run_live(); });
}

void FrameFeed::stop() {
  stopping_ = true;
  if (live_) live_->stop();  // the decoder may wait for input: end it
  if (thread_.joinable()) thread_.join();
}

std::int64_t FrameFeed::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<std::int64_t>(frames_.size());
}

bool FrameFeed::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

Status FrameFeed::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

double FrameFeed::frame_rate() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frame_rate_;
}

std::vector<std::string> FrameFeed::warnings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warnings_;
}

void FrameFeed::values(std::int64_t k, FapValues* values, BapValues* baps) const {
  std::lock_guard<std::mutex> lock(mutex_);
  values->clear();
  values->value = frames_[static_cast<std::size_t>(k)].value;
  if (baps_.empty())
    baps->fill(0);
  else
    *baps = baps_[static_cast<std::size_t>(k)];
}

FrameFeed::Clock::time_point FrameFeed::arrival(std::int64_t k) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_[static_cast<std::size_t>(k)].arrival;
}

bool FrameFeed::add(std::int64_t number, const FapValues& values, const BapValues* baps) {
  const auto now = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto have = static_cast<std::int64_t>(frames_.size());
    if (number >= kMaxFrames) {
      status_ = Status::error(Errc::kOutOfRange, (live_ ? live_->name() : path_) + ": frame " +
                                                     std::to_string(number) + ": play holds at most " +
                                                     std::to_string(kMaxFrames) + " frames");
      return false;
    }
    if (baps && baps_.empty()) baps_.resize(frames_.size(), BapValues{});  // the frames before held none
    if (number < have) {
      frames_.back() = {values.value, now};  // another stream frame with the same number
      if (baps) baps_.back() = *baps;
    } else {
      // Skipped numbers hold the previous values (the neutral face before the first).
      Stored held{};
      if (have > 0) held = frames_.back();
      held.arrival = now;
      frames_.resize(static_cast<std::size_t>(number), held);
      frames_.push_back({values.value, now});
      if (baps) {
        baps_.resize(static_cast<std::size_t>(number), baps_.empty() ? BapValues{} : baps_.back());
        baps_.push_back(*baps);
      }
    }
  }
  if (notify_) notify_();
  return true;
}

void FrameFeed::end(const Status& s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status_.ok()) status_ = s;
    if (reader_) {
      std::vector<std::string> w = reader_->warnings();
      warnings_.insert(warnings_.end(), w.begin(), w.end());
    }
    done_ = true;
  }
  if (notify_) notify_();
}

namespace {

// The shared per-frame step: apply, fill, expand; BAPs held (player/playback/playback.cpp's rules).
struct StateStep {
  FapState state{FapStateOptions{}};
  FapValues values;
  BapValues baps{};
  bool any_bap = false;  // a frame carried BAPs: from then on every frame keeps them
  void apply(const codec::StreamFrame& f) {
    if (f.has_fap) state.apply(f.fap);
    if (f.has_bap) {
      apply_bap_frame(f.bap, &baps);
      any_bap = true;
    }
    values.clear();
    state.fill(&values);
    add_high_level_faps(default_high_level_table(), &values);
  }
  const BapValues* kept_baps() const { return any_bap ? &baps : nullptr; }
};

}  // namespace

void FrameFeed::run_file() {
  StateStep step;
  codec::StreamFrame f;
  while (!stopping_ && reader_->next(&f)) {
    step.apply(f);
    if (!add(f.frame_number, step.values, step.kept_baps())) return end(Status::success());
  }
  end(reader_->status());
}

void FrameFeed::run_live() {
  codec::StreamKind kind;
  if (Status s = live_->wait_kind(&kind); !s) return end(s);
  Reader& r = *reader_;
  r.pipe_path = live_->pipe_path();
  r.name = live_->name();
  Status s;
  switch (kind) {
    case codec::StreamKind::kBapText:
      return end(Status::error(Errc::kInvalidArgument,
                               r.name + ": a live .bap text stream is not supported (send .fba, or play the file)"));
    case codec::StreamKind::kFba:
      r.use = Reader::Use::kFba;
      s = r.fba.open_file(r.pipe_path);
      if (s) {
        std::lock_guard<std::mutex> lock(mutex_);
        frame_rate_ = codec::kDefaultFrameRate;  // until the first plane says otherwise
      }
      break;
    case codec::StreamKind::kFapText:
      r.use = Reader::Use::kText;
      s = r.text.open(r.pipe_path);
      if (s) {
        std::lock_guard<std::mutex> lock(mutex_);
        frame_rate_ = r.text.header().frame_rate;
      }
      break;
  }
  if (!s) return end(r.rename(s));
  StateStep step;
  codec::StreamFrame f;
  bool first = true;
  while (!stopping_ && r.next(&f)) {
    if (first && kind == codec::StreamKind::kFba) {
      std::lock_guard<std::mutex> lock(mutex_);
      frame_rate_ = r.fba.frame_rate();
    }
    first = false;
    step.apply(f);
    if (!add(f.frame_number, step.values, step.kept_baps())) return end(Status::success());
  }
  end(stopping_ ? Status::success() : r.status());
}

}  // namespace fba::player
