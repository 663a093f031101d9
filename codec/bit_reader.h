// BitReader: MSB-first bit access to a byte stream (file or memory), with a
// sticky error flag and the bit offset of every position.
//
// Based on: shared/spec/mpeg4-fba.md §5 ("Bits are MSB-first"), §5.2
// (next_start_code / nextbits_bytealigned semantics of the FBA syntax).
//
// Memory: a file is read in fixed chunks (kChunkBytes) through a sliding
// window, so memory use does not depend on the stream length. The window keeps
// at least kRewindBits behind the current position, which is all the FBA
// syntax ever needs to go back (arithmetic-decoder realignment: 14 bits).
//
// Errors: reading past the end returns zero bits and sets overrun() (sticky);
// the offset of the first bit that was not there is overrun_bit(). Seeking
// back further than the window allows is a programming error (asserted).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "fba/standard/status.h"

namespace fba::codec {

class BitReader {
 public:
  static constexpr size_t kChunkBytes = 64 * 1024;
  static constexpr uint64_t kRewindBits = 256;

  BitReader() = default;
  ~BitReader();
  BitReader(const BitReader&) = delete;
  BitReader& operator=(const BitReader&) = delete;

  // Reads from memory that outlives the reader.
  void open_memory(const std::uint8_t* data, size_t size);
  // Opens a file for streaming reads. Errors: kIoError naming the path.
  Status open_file(const std::string& path);

  // Reads n bits (0..32), MSB first. Past the end: zeros, and overrun() is set.
  std::uint32_t read(int n);
  // Reads one bit (hot path).
  inline std::uint32_t read_bit();
  // The next n bits (0..32) without consuming them; zeros past the end (no error).
  std::uint32_t peek(int n);

  // Bit offset from the start of the stream.
  std::uint64_t position() const { return pos_; }
  // Moves to an absolute bit offset no further back than kRewindBits.
  void seek(std::uint64_t bit_pos);
  void skip(std::uint64_t bits) { seek(pos_ + bits); }

  bool byte_aligned() const { return (pos_ & 7) == 0; }
  // True when no bit is left (the whole stream has been consumed).
  bool at_end();
  // Bits left, as far as known (exact for memory; for files once EOF is seen).
  // Returns true and the count when the end is known within `limit` bits ahead.
  bool bits_left_at_most(std::uint64_t limit, std::uint64_t* left);

  bool overrun() const { return overrun_; }
  // Clears the overrun flag when the first missing bit lies at or after `bit`
  // (it was only read ahead, e.g. by the arithmetic decoder's look-ahead).
  void forgive_overrun_from(std::uint64_t bit) {
    if (overrun_ && overrun_bit_ >= bit) overrun_ = false;
  }
  std::uint64_t overrun_bit() const { return overrun_bit_; }
  // I/O error while reading the file (reported as kIoError by callers).
  bool io_error() const { return io_error_; }

 private:
  // Makes the byte holding bit `bit_pos` available; false at end of stream.
  bool ensure(std::uint64_t bit_pos);
  bool refill(std::uint64_t need_byte);

  const std::uint8_t* data_ = nullptr;  // window start (byte window_start_ of the stream)
  std::uint64_t window_start_ = 0;      // stream byte offset of data_[0]
  std::uint64_t window_end_ = 0;        // stream byte offset one past the window
  std::uint64_t pos_ = 0;               // bit position
  bool eof_ = true;                     // no more bytes beyond window_end_
  std::FILE* file_ = nullptr;
  std::unique_ptr<std::uint8_t[]> buffer_;  // file mode only
  bool overrun_ = false;
  std::uint64_t overrun_bit_ = 0;
  bool io_error_ = false;
};

inline std::uint32_t BitReader::read_bit() {
  const std::uint64_t byte = pos_ >> 3;
  if (byte >= window_end_ && !ensure(pos_)) {
    if (!overrun_) {
      overrun_ = true;
      overrun_bit_ = pos_;
    }
    ++pos_;
    return 0;
  }
  const std::uint32_t bit = (data_[byte - window_start_] >> (7 - (pos_ & 7))) & 1u;
  ++pos_;
  return bit;
}

}  // namespace fba::codec
