// Based on: shared/spec/mpeg4-fba.md §5.7 (AR_Encode with bit-plus-follow,
// encoder_flush), §5.2 (stuffing after 22 zeros).
#include "codec/arith_encoder.h"

#include "codec/arith_decoder.h"  // kStuffingZeroRun

namespace fba::codec {
namespace {
constexpr std::uint32_t kQ1 = 16384, kQ2 = 32768, kQ3 = 49152, kTop = 65535;
}

void ArithEncoder::reset() {
  low_ = 0;
  high_ = kTop;
  opposite_bits_ = 0;
  zerorun_ = 0;
}

void ArithEncoder::bit_in_psc_layer(std::uint32_t bit, BitWriter* out) {
  if (zerorun_ == kStuffingZeroRun) {
    out->write_bit(1);
    zerorun_ = 0;
  }
  out->write_bit(bit);
  zerorun_ = bit ? 0 : zerorun_ + 1;
}

void ArithEncoder::bit_opp_bits(std::uint32_t bit, BitWriter* out) {
  bit_in_psc_layer(bit, out);
  for (; opposite_bits_ > 0; --opposite_bits_) bit_in_psc_layer(!bit, out);
}

void ArithEncoder::encode(int symbol, const ArithModel& m, BitWriter* out) {
  const std::uint32_t hi = m.cumul(symbol);
  narrow(hi, hi - m.freq(symbol), m.total(), out);
}

void ArithEncoder::encode_uniform(int symbol, int n, BitWriter* out) {
  const std::uint32_t hi = static_cast<std::uint32_t>(n - symbol);
  narrow(hi, hi - 1, static_cast<std::uint32_t>(n), out);
}

void ArithEncoder::narrow(std::uint32_t cumul_hi, std::uint32_t cumul_lo, std::uint32_t total, BitWriter* out) {
  const std::uint32_t length = high_ - low_ + 1;
  high_ = low_ - 1 + (length * cumul_hi) / total;
  low_ += (length * cumul_lo) / total;
  for (;;) {
    if (high_ < kQ2) {
      bit_opp_bits(0, out);
    } else if (low_ >= kQ2) {
      bit_opp_bits(1, out);
      low_ -= kQ2;
      high_ -= kQ2;
    } else if (low_ >= kQ1 && high_ < kQ3) {
      ++opposite_bits_;
      low_ -= kQ1;
      high_ -= kQ1;
    } else {
      break;
    }
    low_ <<= 1;
    high_ = (high_ << 1) | 1u;
  }
}

void ArithEncoder::flush(BitWriter* out) {
  ++opposite_bits_;
  bit_opp_bits(low_ < kQ1 ? 0u : 1u, out);
  reset();
}

}  // namespace fba::codec
