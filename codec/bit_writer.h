// BitWriter: MSB-first bit output into a growing byte buffer.
//
// Based on: shared/spec/mpeg4-fba.md §5 (MSB-first putbits of the reference
// encoder), §5.2 (next_start_code stuffing).
//
// The buffer holds only bytes not yet taken: a streaming writer calls
// take_bytes() now and then, so memory does not grow with the stream.
#pragma once

#include <cstdint>
#include <vector>

namespace fba::codec {

class BitWriter {
 public:
  // Writes the low n bits of v (n 0..32), MSB first.
  void write(std::uint32_t v, int n) {
    for (int i = n - 1; i >= 0; --i) write_bit((v >> i) & 1u);
  }
  void write_bit(std::uint32_t bit) {
    cur_ = static_cast<std::uint8_t>((cur_ << 1) | (bit & 1u));
    if (++nbits_ == 8) {
      bytes_.push_back(cur_);
      cur_ = 0;
      nbits_ = 0;
    }
    ++pos_;
  }

  // MPEG-4 next_start_code(): a 0 then 1s up to the byte boundary, or 0111 1111
  // when already aligned.
  void stuff_to_byte() {
    write_bit(0);
    while (nbits_ != 0) write_bit(1);
  }
  // Zero bits up to the byte boundary (used for nothing in FBA; tests).
  void zero_pad_to_byte() {
    while (nbits_ != 0) write_bit(0);
  }

  bool byte_aligned() const { return nbits_ == 0; }
  // Bits written since construction.
  std::uint64_t position() const { return pos_; }

  // Complete bytes written and not yet taken.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  // Moves the complete bytes out (the partial byte stays).
  void take_bytes(std::vector<std::uint8_t>* out) {
    out->insert(out->end(), bytes_.begin(), bytes_.end());
    bytes_.clear();
  }
  void clear_bytes() { bytes_.clear(); }

 private:
  std::vector<std::uint8_t> bytes_;
  std::uint8_t cur_ = 0;
  int nbits_ = 0;
  std::uint64_t pos_ = 0;
};

}  // namespace fba::codec
