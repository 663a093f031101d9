#include "codec/bap_text.h"

#include <charconv>

namespace fba::codec {

Status BapTextReader::open(const std::string& path) {
  status_ = in_.open_file(path);
  if (!status_.ok()) return status_;
  return status_ = read_header();
}

Status BapTextReader::open_memory(std::string_view data, const std::string& name) {
  in_.open_memory(data, name);
  return status_ = read_header();
}

Status BapTextReader::read_header() {
  if (!in_.next_tokens()) {
    if (!in_.status().ok()) return in_.status();
    return Status::error(Errc::kTruncated, in_.name() + ": empty file (no BAP header)");
  }
  Status s = parse_header(in_, {"3.1", "3.2"}, "BAP", &header_, &warnings_);
  if (!s.ok()) return s;
  bap_count_ = header_.version == "3.1" ? kNumBapsV31 : kNumBaps;
  return s;
}

bool BapTextReader::next_frame(BapFrame* frame) {
  if (!status_.ok() || done_) return false;
  if (!in_.next_tokens()) {
    done_ = true;
    if (!in_.status().ok()) {
      status_ = in_.status();
    } else if (frames_read_ != header_.frame_count) {
      status_ = Status::error(Errc::kSyntax,
                              in_.name() + ":" + std::to_string(in_.line_number()) + ": header declares " +
                                  std::to_string(header_.frame_count) + " frames, file has " +
                                  std::to_string(frames_read_));
    }
    return false;
  }
  if (frames_read_ == header_.frame_count) {
    status_ = in_.fail(Errc::kSyntax, "more frames than the " + std::to_string(header_.frame_count) +
                                          " the header declares");
    return false;
  }
  frame->mask.fill(false);
  int set_count = 0;
  status_ = parse_mask(in_, bap_count_, 0, frame->mask.data(), &set_count, &warnings_);
  if (!status_.ok()) return false;
  if (!in_.next_tokens()) {
    status_ = in_.status().ok() ? in_.fail(Errc::kTruncated, "mask line without its value line") : in_.status();
    return false;
  }
  if (in_.token_count() != 1 + set_count) {
    status_ = in_.fail(in_.token_count() < 1 + set_count ? Errc::kTruncated : Errc::kSyntax,
                       "value line has " + std::to_string(in_.token_count() - 1) + " values, the mask needs " +
                           std::to_string(set_count));
    return false;
  }
  status_ = parse_frame_number(in_, last_frame_number_, frames_read_ == 0, &frame->frame_number, &warnings_);
  if (!status_.ok()) return false;
  last_frame_number_ = frame->frame_number;
  int t = 1;
  for (int i = 0; i < kNumBaps; ++i) {
    if (!frame->mask[i]) {
      frame->value[i] = 0;
      continue;
    }
    const std::string_view tok = in_.token(t++);
    bool was_float = false;
    if (!parse_integer(tok, true, &frame->value[i], &was_float)) {
      status_ = in_.fail(Errc::kSyntax, "BAP " + std::to_string(i + 1) + " value '" + std::string(tok) +
                                            "' is not a 32-bit number");
      return false;
    }
    if (was_float)
      warnings_.once(kWarnFloatValue, in_.where("non-integer values are rounded (first: BAP " +
                                                std::to_string(i + 1) + " '" + std::string(tok) + "')"));
  }
  ++frames_read_;
  return true;
}

Status BapTextWriter::open(const std::string& path, const std::string& name, double frame_rate,
                           const std::string& comment) {
  if (!(frame_rate > 0))
    return Status::error(Errc::kInvalidArgument, path + ": frame rate must be positive");
  name_ = name.empty() ? "fba" : name;
  comment_ = comment;
  frame_rate_ = frame_rate;
  frames_ = 0;
  last_frame_number_ = -1;
  return sink_.open(path);
}

Status BapTextWriter::write(const BapFrame& frame) {
  if (frame.frame_number < 0 || frame.frame_number < last_frame_number_)
    return Status::error(Errc::kInvalidArgument, "frame number " + std::to_string(frame.frame_number) +
                                                     " goes back (previous " +
                                                     std::to_string(last_frame_number_) + ")");
  last_frame_number_ = frame.frame_number;
  line_.clear();
  for (int i = 0; i < kNumBaps; ++i) {
    if (i) line_ += ' ';
    line_ += frame.mask[i] ? '1' : '0';
  }
  line_ += '\n';
  char buf[24];
  line_.append(buf, std::to_chars(buf, buf + sizeof buf, frame.frame_number).ptr);
  for (int i = 0; i < kNumBaps; ++i) {
    if (!frame.mask[i]) continue;
    line_ += ' ';
    line_.append(buf, std::to_chars(buf, buf + sizeof buf, frame.value[i]).ptr);
  }
  line_ += '\n';
  sink_.append(line_.data(), line_.size());
  ++frames_;
  return Status::success();
}

Status BapTextWriter::finish() {
  std::string header = "3.2 " + name_ + " " + format_rate(frame_rate_) + " " + std::to_string(frames_);
  return sink_.finish(comment_, header);
}

}  // namespace fba::codec
