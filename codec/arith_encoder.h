// ArithEncoder: the FBA adaptive arithmetic encoder, the mirror of ArithDecoder.
//
// Based on: shared/spec/mpeg4-fba.md §5.7 (visage/reference AR_Encode(),
// bit_opp_bits(), encoder_flush()) and §5.2 (bit_in_psc_layer(): a '1' is
// inserted before the next bit once 22 zeros have been written in a row).
//
// Use: reset() at a segment start, encode() per symbol, flush() at the segment
// end (writes the 2+ termination bits; the next fixed-length field follows
// directly). The caller keeps the models and updates them (ArithModel::update).
#pragma once

#include <cstdint>

#include "codec/arith_model.h"
#include "codec/bit_writer.h"

namespace fba::codec {

class ArithEncoder {
 public:
  void reset();
  // Encodes symbol (0..m.size()-1) with model m.
  void encode(int symbol, const ArithModel& m, BitWriter* out);
  // Encodes a symbol of a fresh (uniform) model of n symbols (cumul[j] = n - j).
  void encode_uniform(int symbol, int n, BitWriter* out);
  // encoder_flush(): terminates the segment; then reset() state.
  void flush(BitWriter* out);

 private:
  void bit_in_psc_layer(std::uint32_t bit, BitWriter* out);
  void bit_opp_bits(std::uint32_t bit, BitWriter* out);
  void narrow(std::uint32_t cumul_hi, std::uint32_t cumul_lo, std::uint32_t total, BitWriter* out);

  std::uint32_t low_ = 0, high_ = 0xFFFF;
  std::uint32_t opposite_bits_ = 0;
  int zerorun_ = 0;
};

}  // namespace fba::codec
