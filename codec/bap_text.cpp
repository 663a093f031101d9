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
  have_first_ = false;
  done_ = false;
  frames_read_ = 0;
  layout_ = BapTextLayout{};
  layout_.file = in_.name();
  if (!in_.next_tokens()) {
    if (!in_.status().ok()) return in_.status();
    return Status::error(Errc::kTruncated, in_.name() + ": empty file (no BAP header)");
  }
  Status s = parse_header(in_, {"3.1", "3.2"}, "BAP", &header_, &warnings_);
  if (!s.ok()) return s;
  layout_.version = header_.version;
  bap_count_ = header_.version == "3.1" ? kNumBapsV31 : kNumBaps;
  // The first frame now: its mask line tells the width (layout()).
  status_ = Status::success();
  last_frame_number_ = 0;
  have_first_ = read_frame(&first_);
  return status_;
}

bool BapTextReader::next_frame(BapFrame* frame) {
  if (have_first_) {
    *frame = first_;
    have_first_ = false;
    return true;
  }
  return read_frame(frame);
}

bool BapTextReader::read_frame(BapFrame* frame) {
  if (!status_.ok() || done_) return false;
  frame->mask.fill(false);
  if (!next_mask_line(in_, header_, frames_read_, &status_)) {
    done_ = true;
    return false;
  }
  const int flags = in_.token_count();
  if (frames_read_ == 0) {
    // The width of a 3.2 file is the first mask line's: 296, or VREng's 186.
    if (bap_count_ == kNumBaps && flags == kNumBapsV31) bap_count_ = kNumBapsV31;
    if (flags != bap_count_) {
      status_ = in_.fail(Errc::kSyntax, "mask line has " + std::to_string(flags) + " flags, expected " +
                                            (bap_count_ == kNumBaps ? "296 (BAP 3.2) or 186 (VREng's 3.2)"
                                                                    : std::string("186 (BAP ") + header_.version + ")"));
      return false;
    }
    layout_.mask_flags = bap_count_;
    layout_.first_mask_line = in_.line_number();
  } else if (flags != bap_count_) {
    status_ = in_.fail(Errc::kSyntax, "mask line has " + std::to_string(flags) + " flags, expected " +
                                          std::to_string(bap_count_) + " as the first mask line (line " +
                                          std::to_string(layout_.first_mask_line) + ")");
    return false;
  }
  int set_count = 0;
  status_ = parse_mask(in_, bap_count_, 0, frame->mask.data(), &set_count, &warnings_);
  if (!status_.ok() || !next_value_line(in_, &status_)) return false;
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
  return sink_.open(path);
}

Status BapTextWriter::write(const BapFrame& frame) {
  if (Status st = sink_.begin_frame(frame.frame_number, frame.mask.data(), kNumBaps, &line_); !st.ok()) return st;
  char buf[24];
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
