#include "codec/text_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "codec/read_some.h"

namespace fba::codec {
namespace {

constexpr size_t kChunkBytes = 1 << 16;

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace

LineReader::~LineReader() {
  if (file_ && owns_file_) std::fclose(file_);
}

Status LineReader::open_file(const std::string& path) {
  name_ = path;
  if (path == "-") {
    file_ = stdin;
    owns_file_ = false;
  } else {
    file_ = std::fopen(path.c_str(), "rb");
    owns_file_ = true;
    if (!file_) {
      status_ = Status::error(Errc::kIoError, path + ": cannot open: " + std::strerror(errno));
      return status_;
    }
  }
  capacity_ = kMaxLineBytes + kChunkBytes;
  buffer_.reset(new char[capacity_]);
  data_ = end_ = buffer_.get();
  eof_ = false;
  line_number_ = 0;
  status_ = Status::success();
  return status_;
}

void LineReader::open_memory(std::string_view data, std::string name) {
  name_ = std::move(name);
  file_ = nullptr;
  data_ = data.data();
  end_ = data.data() + data.size();
  eof_ = true;
  line_number_ = 0;
  status_ = Status::success();
}

bool LineReader::fill() {
  if (eof_ || !file_) return false;
  // Move the unread tail to the front, then read a chunk after it.
  const size_t unread = static_cast<size_t>(end_ - data_);
  if (data_ != buffer_.get()) std::memmove(buffer_.get(), data_, unread);
  data_ = buffer_.get();
  end_ = data_ + unread;
  const size_t room = capacity_ - unread;
  if (room == 0) return false;
  // read_some: a live pipe or socket delivers its lines as they arrive (codec/read_some.h).
  bool failed = false;
  const size_t got = read_some(file_, buffer_.get() + unread, std::min(room, kChunkBytes), &failed);
  end_ += got;
  if (got == 0) {
    eof_ = true;
    if (failed) status_ = Status::error(Errc::kIoError, name_ + ": read error");
    return false;
  }
  return true;
}

bool LineReader::next_tokens() {
  if (!status_.ok()) return false;
  for (;;) {
    // Find the end of the next line, reading more input as needed.
    size_t scanned = 0;
    const char* nl = nullptr;
    for (;;) {
      nl = static_cast<const char*>(std::memchr(data_ + scanned, '\n', static_cast<size_t>(end_ - data_) - scanned));
      if (nl) break;
      scanned = static_cast<size_t>(end_ - data_);
      if (scanned > kMaxLineBytes) {
        ++line_number_;
        (void)fail(Errc::kSyntax, "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
        return false;
      }
      if (!fill()) break;
    }
    if (!status_.ok()) return false;
    const char* begin = data_;
    const char* stop = nl ? nl : end_;
    if (!nl && begin == end_) return false;  // end of input
    data_ = nl ? nl + 1 : end_;
    ++line_number_;

    if (const void* hash = std::memchr(begin, '#', static_cast<size_t>(stop - begin)))
      stop = static_cast<const char*>(hash);
    token_count_ = 0;
    const char* p = begin;
    const char* first = nullptr;
    const char* last = nullptr;
    while (p < stop) {
      while (p < stop && is_blank(*p)) ++p;
      if (p >= stop) break;
      const char* t = p;
      while (p < stop && !is_blank(*p)) ++p;
      if (token_count_ == kMaxTokens) {
        (void)fail(Errc::kSyntax, "more than " + std::to_string(kMaxTokens) + " fields on one line");
        return false;
      }
      tokens_[token_count_++] = std::string_view(t, static_cast<size_t>(p - t));
      if (!first) first = t;
      last = p;
    }
    if (token_count_ > 0) {
      line_ = std::string_view(first, static_cast<size_t>(last - first));
      return true;
    }
  }
}

std::string LineReader::where(const std::string& what) const {
  return name_ + ":" + std::to_string(line_number_) + ": " + what;
}

Status LineReader::fail(Errc code, const std::string& what) {
  status_ = Status::error(code, where(what));
  return status_;
}

bool parse_integer(std::string_view token, bool allow_float, std::int32_t* out, bool* was_float) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;  // from_chars does not take a leading '+'
  std::int32_t v = 0;
  auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc() && r.ptr == e) {
    *out = v;
    if (was_float) *was_float = false;
    return true;
  }
  if (!allow_float) return false;
  double d = 0;
  if (!parse_real(token, &d)) return false;
  const double rounded = std::round(d);  // half away from zero
  if (!(rounded >= -2147483648.0 && rounded <= 2147483647.0)) return false;
  *out = static_cast<std::int32_t>(rounded);
  if (was_float) *was_float = true;
  return true;
}

bool parse_real(std::string_view token, double* out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  double d = 0;
  auto r = std::from_chars(b, e, d);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(d)) return false;
  *out = d;
  return true;
}

}  // namespace fba::codec
