// ArithDecoder: the FBA adaptive arithmetic decoder (16-bit, H.263 Annex E
// style) with start-code emulation prevention and segment realignment.
//
// Based on: shared/spec/mpeg4-fba.md §5.7 (visage decode_a_symbol(),
// decoder_reset(), adjust_bits()) and §5.2 (bit_out_psc_layer(): a stuffing
// '1' follows every run of 22 zeros inside arithmetic-coded data).
//
// Use: reset() at a segment start reads the 16-bit look-ahead; decode() per
// symbol; finish() at the segment end moves the reader back to the bit right
// after the encoder's flush bits (the decoder reads 14 bits ahead of them).
// The realignment uses the recorded positions of the de-stuffed bits, so it
// stays exact when a stuffing bit falls inside the look-ahead.
//
// Errors: a stuffing bit that is 0 inside the segment (not in the look-ahead)
// is reported by finish() as kCorrupt with its bit offset. Reading past the
// end of the stream shows as BitReader::overrun().
#pragma once

#include <array>
#include <cstdint>

#include "codec/arith_model.h"
#include "codec/bit_reader.h"
#include "fba/standard/status.h"

namespace fba::codec {

constexpr int kStuffingZeroRun = 22;  // zeros after which a stuffing 1 is inserted

class ArithDecoder {
 public:
  // decoder_reset(): low = 0, high = 65535, 16 bits into code_value.
  void reset(BitReader* in);
  // Decodes one symbol with model m (index 0..m.size()-1). Never fails: any
  // bit pattern decodes to some symbol.
  int decode(const ArithModel& m);
  // Decodes one symbol of a fresh (uniform) model of n symbols without
  // building it: cumul[j] = n - j (intra symbols).
  int decode_uniform(int n);
  // adjust_bits(): positions the reader at the end of the segment. Returns
  // kCorrupt if a stuffing bit inside the segment was 0.
  Status finish();

 private:
  std::uint32_t next_bit();  // bit_out_psc_layer()
  // Narrows to [cumul_lo, cumul_hi) of `total` and renormalises.
  void narrow(std::uint32_t cumul_hi, std::uint32_t cumul_lo, std::uint32_t total, std::uint32_t length);

  BitReader* in_ = nullptr;
  std::uint32_t low_ = 0, high_ = 0xFFFF, code_ = 0;
  int zerorun_ = 0;
  std::uint64_t count_ = 0;                // de-stuffed bits read since reset
  std::array<std::uint64_t, 16> after_{};  // reader position after de-stuffed bit j (ring, j & 15)
  std::uint64_t bad_stuffing_index_ = 0;   // de-stuffed index before which a 0 stuffing bit was seen (0: none)
  std::uint64_t bad_stuffing_bit_ = 0;
};

}  // namespace fba::codec
