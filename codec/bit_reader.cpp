#include "codec/bit_reader.h"

#include <cassert>
#include <cerrno>
#include <cstring>

#include "codec/read_some.h"

namespace fba::codec {

BitReader::~BitReader() {
  if (file_) std::fclose(file_);
}

void BitReader::open_memory(const std::uint8_t* data, size_t size) {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  buffer_.reset();
  data_ = data;
  window_start_ = 0;
  window_end_ = size;
  eof_ = true;
  pos_ = 0;
  overrun_ = false;
  overrun_bit_ = 0;
  io_error_ = false;
}

Status BitReader::open_file(const std::string& path) {
  open_memory(nullptr, 0);
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) return Status::error(Errc::kIoError, path + ": cannot open: " + std::strerror(errno));
  // The window holds the rewind margin plus one chunk.
  buffer_.reset(new std::uint8_t[kChunkBytes + kRewindBits / 8 + 8]);
  data_ = buffer_.get();
  eof_ = false;
  return Status::success();
}

bool BitReader::refill(std::uint64_t need_byte) {
  // Keep kRewindBits/8 bytes before the current position, move them to the
  // front, then append one chunk. Only the file mode gets here.
  const std::uint64_t cur = pos_ >> 3;
  std::uint64_t keep_from = cur > kRewindBits / 8 ? cur - kRewindBits / 8 : 0;
  if (keep_from < window_start_) keep_from = window_start_;
  if (keep_from > window_end_) keep_from = window_end_;
  const size_t kept = static_cast<size_t>(window_end_ - keep_from);
  std::memmove(buffer_.get(), buffer_.get() + (keep_from - window_start_), kept);
  window_start_ = keep_from;
  window_end_ = keep_from + kept;
  while (!eof_ && window_end_ <= need_byte) {
    const size_t room = kChunkBytes + kRewindBits / 8 + 8 - static_cast<size_t>(window_end_ - window_start_);
    if (room == 0) break;
    // read_some: a live pipe or socket delivers what has arrived, without
    // waiting for a whole chunk (codec/read_some.h).
    bool failed = false;
    const size_t got = read_some(file_, buffer_.get() + (window_end_ - window_start_), room, &failed);
    window_end_ += got;
    if (got == 0) {
      io_error_ = failed;
      eof_ = true;
    }
  }
  data_ = buffer_.get();
  return need_byte < window_end_;
}

bool BitReader::ensure(std::uint64_t bit_pos) {
  const std::uint64_t byte = bit_pos >> 3;
  if (byte < window_end_) return true;
  if (eof_ || !file_) return false;
  return refill(byte);
}

std::uint32_t BitReader::read(int n) {
  assert(n >= 0 && n <= 32);
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 1) | read_bit();
  return v;
}

std::uint32_t BitReader::peek(int n) {
  const std::uint64_t save = pos_;
  const bool save_overrun = overrun_;
  const std::uint64_t save_bit = overrun_bit_;
  const std::uint32_t v = read(n);
  pos_ = save;
  overrun_ = save_overrun;
  overrun_bit_ = save_bit;
  return v;
}

void BitReader::seek(std::uint64_t bit_pos) {
  assert(bit_pos >> 3 >= window_start_ || bit_pos >= pos_);
  pos_ = bit_pos;
}

bool BitReader::at_end() { return !ensure(pos_); }

bool BitReader::bits_left_at_most(std::uint64_t limit, std::uint64_t* left) {
  if (!ensure(pos_ + limit)) {
    const std::uint64_t end_bit = window_end_ * 8;
    *left = end_bit > pos_ ? end_bit - pos_ : 0;
    return true;
  }
  return false;
}

}  // namespace fba::codec
