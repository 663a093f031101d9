#include "codec/fap_text.h"

#include <charconv>

namespace fba::codec {
namespace {

constexpr int kFapValueCount[2] = {4, 6};  // values taken by FAP 1 and FAP 2
constexpr int kRangeDeltaSteps = 31 * 60;   // largest transmittable range, quantized units

// Field ranges of FAP 1 and 2 (spec §1.4, §1.5).
struct FieldRange {
  const char* name;
  int max;
};
constexpr FieldRange kVisemeFields[4] = {
    {"viseme_select1", 14}, {"viseme_select2", 14}, {"viseme_blend", 63}, {"viseme_def", 1}};
constexpr FieldRange kExpressionFields[6] = {{"expression_select1", 6}, {"expression_intensity1", 63},
                                             {"expression_select2", 6}, {"expression_intensity2", 63},
                                             {"init_face", 1},          {"expression_def", 1}};

void append_int(std::string& s, long long v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

}  // namespace

std::int32_t fap_value_limit(int fap) { return kRangeDeltaSteps * fap_info(fap).qp; }

Status FapTextReader::open(const std::string& path) {
  status_ = in_.open_file(path);
  if (!status_.ok()) return status_;
  return status_ = read_header();
}

Status FapTextReader::open_memory(std::string_view data, const std::string& name) {
  in_.open_memory(data, name);
  return status_ = read_header();
}

Status FapTextReader::read_header() {
  if (!in_.next_tokens()) {
    if (!in_.status().ok()) return in_.status();
    return Status::error(Errc::kTruncated, in_.name() + ": empty file (no FAP header)");
  }
  return parse_header(in_, {"2.0", "2.1", "2.2"}, "FAP", &header_, &warnings_);
}

bool FapTextReader::next_frame(FapFrame* frame) {
  if (!status_.ok() || done_) return false;
  int set_count = 0;
  if (!begin_frame(in_, header_, frames_read_, kNumFaps, 1, frame->mask.data(), &set_count, &warnings_, &status_)) {
    done_ = true;
    return false;
  }
  status_ = parse_values(frame, set_count);
  if (!status_.ok()) return false;
  ++frames_read_;
  return true;
}

Status FapTextReader::parse_values(FapFrame* frame, int set_count) {
  int expected = 1 + set_count;
  if (frame->mask[0]) expected += kFapValueCount[0] - 1;
  if (frame->mask[1]) expected += kFapValueCount[1] - 1;
  if (in_.token_count() != expected)
    return in_.fail(in_.token_count() < expected ? Errc::kTruncated : Errc::kSyntax,
                    "value line has " + std::to_string(in_.token_count() - 1) + " values, the mask needs " +
                        std::to_string(expected - 1));
  Status s = parse_frame_number(in_, last_frame_number_, frames_read_ == 0, &frame->frame_number, &warnings_);
  if (!s.ok()) return s;
  last_frame_number_ = frame->frame_number;

  int t = 1;
  auto next_int = [&](const char* what, std::int32_t* out) -> Status {
    const std::string_view tok = in_.token(t++);
    bool was_float = false;
    if (!parse_integer(tok, true, out, &was_float))
      return in_.fail(Errc::kSyntax, std::string(what) + " value '" + std::string(tok) + "' is not a number");
    if (was_float)
      warnings_.once(kWarnFloatValue, in_.where("non-integer values are rounded (first: " + std::string(what) +
                                                " '" + std::string(tok) + "')"));
    return Status::success();
  };
  auto field = [&](const FieldRange& f, int* out) -> Status {
    std::int32_t v = 0;
    Status st = next_int(f.name, &v);
    if (!st.ok()) return st;
    if (v < 0 || v > f.max)
      return in_.fail(Errc::kOutOfRange, std::string(f.name) + " = " + std::to_string(v) + " outside 0.." +
                                             std::to_string(f.max));
    *out = v;
    return Status::success();
  };
  if (frame->mask[0]) {
    Viseme& v = frame->viseme;
    int* f[4] = {&v.viseme_select1, &v.viseme_select2, &v.viseme_blend, &v.viseme_def};
    for (int i = 0; i < 4; ++i)
      if (Status st = field(kVisemeFields[i], f[i]); !st.ok()) return st;
  }
  if (frame->mask[1]) {
    Expression& e = frame->expression;
    int* f[6] = {&e.expression_select1, &e.expression_intensity1, &e.expression_select2,
                 &e.expression_intensity2, &e.init_face, &e.expression_def};
    for (int i = 0; i < 6; ++i)
      if (Status st = field(kExpressionFields[i], f[i]); !st.ok()) return st;
  }
  for (int n = 3; n <= kNumFaps; ++n) {
    if (!frame->mask[n - 1]) {
      frame->value[n - 1] = 0;
      continue;
    }
    std::int32_t v = 0;
    if (Status st = next_int(fap_info(n).name, &v); !st.ok()) return st;
    const std::int32_t limit = fap_value_limit(n);
    if (v < -limit || v > limit)
      warnings_.once(kWarnValueRange, in_.where("FAP " + std::to_string(n) + " " + fap_info(n).name + " = " +
                                                std::to_string(v) + " is outside the intra-codable range -" +
                                                std::to_string(limit) + ".." + std::to_string(limit) +
                                                " (31*60 steps of QP " + std::to_string(fap_info(n).qp) +
                                                "); kept as is"));
    frame->value[n - 1] = v;
  }
  return Status::success();
}

Status FapTextWriter::open(const std::string& path, const std::string& name, double frame_rate,
                           const std::string& comment) {
  if (!(frame_rate > 0))
    return Status::error(Errc::kInvalidArgument, path + ": frame rate must be positive");
  name_ = name.empty() ? "fba" : name;
  comment_ = comment;
  frame_rate_ = frame_rate;
  frames_ = 0;
  return sink_.open(path);
}

Status FapTextWriter::write(const FapFrame& frame) {
  if (Status st = sink_.begin_frame(frame.frame_number, frame.mask.data(), kNumFaps, &line_); !st.ok()) return st;
  if (frame.mask[0]) {
    const Viseme& v = frame.viseme;
    for (int x : {v.viseme_select1, v.viseme_select2, v.viseme_blend, v.viseme_def}) {
      line_ += ' ';
      append_int(line_, x);
    }
  }
  if (frame.mask[1]) {
    const Expression& e = frame.expression;
    for (int x : {e.expression_select1, e.expression_intensity1, e.expression_select2, e.expression_intensity2,
                  e.init_face, e.expression_def}) {
      line_ += ' ';
      append_int(line_, x);
    }
  }
  for (int i = 2; i < kNumFaps; ++i) {
    if (!frame.mask[i]) continue;
    line_ += ' ';
    append_int(line_, frame.value[i]);
  }
  line_ += '\n';
  sink_.append(line_.data(), line_.size());
  ++frames_;
  return Status::success();
}

Status FapTextWriter::finish() {
  std::string header = "2.1 " + name_ + " " + format_rate(frame_rate_) + " " + std::to_string(frames_);
  return sink_.finish(comment_, header);
}

}  // namespace fba::codec
