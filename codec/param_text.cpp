#include "codec/param_text.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace fba::codec {

Status parse_header(LineReader& in, const std::vector<std::string>& versions, const char* kind,
                    ParamFileHeader* out, Warnings* warnings) {
  const int n = in.token_count();
  if (n < 4)
    return in.fail(Errc::kSyntax, std::string("header has ") + std::to_string(n) +
                                      " fields, expected '<version> <name> <frame_rate> <number_of_frames>'");
  ParamFileHeader h;
  h.version = std::string(in.token(0));
  double v = 0;
  if (!parse_real(in.token(0), &v))
    return in.fail(Errc::kSyntax, "version '" + h.version + "' is not a number");
  bool known = false;
  for (const std::string& s : versions) known |= (s == h.version);
  if (!known) {
    const int major = static_cast<int>(std::floor(v));
    const int want_major = std::atoi(versions.front().c_str());
    if (major != want_major)
      return in.fail(Errc::kUnsupported, std::string("version ") + h.version + " is not a " + kind +
                                             " file version (expected " + versions.front() + "..." +
                                             versions.back() + ")");
    warnings->once(kWarnVersion, in.where(std::string("unknown ") + kind + " version " + h.version +
                                          ", reading it as " + versions.back()));
  }
  // The name is everything between the version and the last two fields, spaces kept.
  const std::string_view first_name = in.token(1);
  const std::string_view last_name = in.token(n - 3);
  h.name = std::string(first_name.data(),
                       static_cast<size_t>(last_name.data() + last_name.size() - first_name.data()));
  double rate = 0;
  if (!parse_real(in.token(n - 2), &rate))
    return in.fail(Errc::kSyntax, "frame rate '" + std::string(in.token(n - 2)) + "' is not a number");
  if (rate < 0) {
    warnings->once(kWarnNegativeRate, in.where("negative frame rate " + std::string(in.token(n - 2)) +
                                               ", using its magnitude"));
    rate = -rate;
  }
  if (rate == 0 || rate > 100000)
    return in.fail(Errc::kOutOfRange, "frame rate " + std::string(in.token(n - 2)) + " is not usable");
  h.frame_rate = rate;
  const std::string_view count = in.token(n - 1);
  auto r = std::from_chars(count.data(), count.data() + count.size(), h.frame_count);
  if (r.ec != std::errc() || r.ptr != count.data() + count.size() || h.frame_count < 0)
    return in.fail(Errc::kSyntax, "number of frames '" + std::string(count) + "' is not a non-negative integer");
  *out = std::move(h);
  return Status::success();
}

Status parse_mask(LineReader& in, int count, int extra_allowed, bool* mask, int* set_count,
                  Warnings* warnings) {
  const int n = in.token_count();
  if (n < count || n > count + extra_allowed)
    return in.fail(Errc::kSyntax, "mask line has " + std::to_string(n) + " flags, expected " +
                                      std::to_string(count));
  if (n > count)
    warnings->once(kWarnExtraMaskFlag, in.where("mask line has " + std::to_string(n) + " flags, ignoring the last " +
                                                std::to_string(n - count) + " (a Greta quirk)"));
  int set = 0;
  for (int i = 0; i < n; ++i) {
    const std::string_view t = in.token(i);
    if (t.size() != 1 || (t[0] != '0' && t[0] != '1'))
      return in.fail(Errc::kSyntax, "mask flag " + std::to_string(i + 1) + " is '" + std::string(t) +
                                        "', expected 0 or 1");
    if (i < count) {
      mask[i] = t[0] == '1';
      set += mask[i];
    }
  }
  *set_count = set;
  return Status::success();
}

Status parse_frame_number(LineReader& in, std::int64_t previous, bool first, std::int64_t* out,
                          Warnings* warnings) {
  const std::string_view t = in.token(0);
  std::int32_t v = 0;
  bool was_float = false;
  if (!parse_integer(t, true, &v, &was_float) || v < 0)
    return in.fail(Errc::kSyntax, "frame number '" + std::string(t) + "' is not a non-negative integer");
  if (was_float) warnings->once(kWarnFloatFrameNumber, in.where("frame number '" + std::string(t) + "' rounded"));
  if (!first && v < previous)
    return in.fail(Errc::kSyntax, "frame number " + std::to_string(v) + " goes back (previous frame " +
                                      std::to_string(previous) + ")");
  if (!first && v == previous)
    warnings->once(kWarnRepeatedFrame, in.where("frame number " + std::to_string(v) + " repeats"));
  *out = v;
  return Status::success();
}

bool next_mask_line(LineReader& in, const ParamFileHeader& header, std::int64_t frames_read, Status* status) {
  if (!in.next_tokens()) {
    if (!in.status().ok()) {
      *status = in.status();
    } else if (frames_read != header.frame_count) {
      *status = Status::error(Errc::kSyntax, in.name() + ":" + std::to_string(in.line_number()) +
                                                 ": header declares " + std::to_string(header.frame_count) +
                                                 " frames, file has " + std::to_string(frames_read));
    }
    return false;
  }
  if (frames_read == header.frame_count) {
    *status = in.fail(Errc::kSyntax,
                      "more frames than the " + std::to_string(header.frame_count) + " the header declares");
    return false;
  }
  return true;
}

bool next_value_line(LineReader& in, Status* status) {
  if (!in.next_tokens()) {
    *status = in.status().ok() ? in.fail(Errc::kTruncated, "mask line without its value line") : in.status();
    return false;
  }
  return true;
}

bool begin_frame(LineReader& in, const ParamFileHeader& header, std::int64_t frames_read, int count,
                 int extra_allowed, bool* mask, int* set_count, Warnings* warnings, Status* status) {
  if (!next_mask_line(in, header, frames_read, status)) return false;
  *status = parse_mask(in, count, extra_allowed, mask, set_count, warnings);
  if (!status->ok()) return false;
  return next_value_line(in, status);
}

std::string format_rate(double rate) {
  char buf[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, rate);
    if (std::strtod(buf, nullptr) == rate && !std::strchr(buf, 'e')) break;
  }
  return buf;
}

ParamTextSink::~ParamTextSink() {
  if (body_) std::fclose(body_);
}

Status ParamTextSink::open(const std::string& path) {
  path_ = path;
  last_frame_number_ = -1;
  body_ = std::tmpfile();
  failed_ = false;
  if (!body_) return Status::error(Errc::kIoError, path + ": cannot create a temporary file: " + std::strerror(errno));
  return Status::success();
}

void ParamTextSink::append(const char* data, size_t size) {
  if (body_ && !failed_ && std::fwrite(data, 1, size, body_) != size) failed_ = true;
}

Status ParamTextSink::begin_frame(std::int64_t frame_number, const bool* mask, int count, std::string* line) {
  if (frame_number < 0 || frame_number < last_frame_number_)
    return Status::error(Errc::kInvalidArgument, "frame number " + std::to_string(frame_number) +
                                                     " goes back (previous " + std::to_string(last_frame_number_) +
                                                     ")");
  last_frame_number_ = frame_number;
  line->clear();
  for (int i = 0; i < count; ++i) {
    if (i) *line += ' ';
    *line += mask[i] ? '1' : '0';
  }
  *line += '\n';
  char buf[24];
  line->append(buf, std::to_chars(buf, buf + sizeof buf, frame_number).ptr);
  return Status::success();
}

Status ParamTextSink::finish(const std::string& comment, const std::string& header_line) {
  if (!body_) return Status::error(Errc::kIoError, path_ + ": writer not open");
  if (failed_ || std::fflush(body_) != 0)
    return Status::error(Errc::kIoError, path_ + ": cannot write the temporary body");
  std::rewind(body_);
  AtomicFile out;
  Status s = out.open(path_);
  if (!s.ok()) return s;
  if (!comment.empty()) {
    out.write("# ");
    out.write(comment);
    out.write("\n");
  }
  out.write(header_line);
  out.write("\n");
  char buf[1 << 16];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, body_)) > 0) out.write(buf, got);
  if (std::ferror(body_)) return Status::error(Errc::kIoError, path_ + ": cannot read the temporary body");
  std::fclose(body_);
  body_ = nullptr;
  return out.commit();
}

}  // namespace fba::codec
