// Based on: shared/spec/mpeg4-fba.md §5.7 (decode_a_symbol, decoder_reset,
// adjust_bits), §5.2 (stuffing after 22 zeros).
#include "codec/arith_decoder.h"

#include <string>

namespace fba::codec {
namespace {
constexpr std::uint32_t kQ1 = 16384, kQ2 = 32768, kQ3 = 49152, kTop = 65535;
}

std::uint32_t ArithDecoder::next_bit() {
  if (zerorun_ == kStuffingZeroRun) {
    const std::uint64_t at = in_->position();
    if (in_->read_bit() == 0 && bad_stuffing_index_ == 0) {
      // Only an error if it turns out to lie inside the segment (see finish()).
      bad_stuffing_index_ = count_ + 1;
      bad_stuffing_bit_ = at;
    }
    zerorun_ = 0;
  }
  const std::uint32_t bit = in_->read_bit();
  zerorun_ = bit ? 0 : zerorun_ + 1;
  ++count_;
  after_[count_ & 15] = in_->position();
  return bit;
}

void ArithDecoder::reset(BitReader* in) {
  in_ = in;
  low_ = 0;
  high_ = kTop;
  zerorun_ = 0;
  count_ = 0;
  bad_stuffing_index_ = 0;
  code_ = 0;
  for (int i = 0; i < 16; ++i) code_ = (code_ << 1) | next_bit();
}

int ArithDecoder::decode(const ArithModel& m) {
  const std::uint32_t total = m.total();
  const std::uint32_t length = high_ - low_ + 1;
  const std::uint32_t cum = ((code_ - low_ + 1) * total - 1) / length;
  std::uint32_t cumul_s = 0;
  const int s = m.find(cum, &cumul_s);
  narrow(cumul_s, cumul_s - m.freq(s), total, length);
  return s;
}

int ArithDecoder::decode_uniform(int n) {
  const std::uint32_t total = static_cast<std::uint32_t>(n);
  const std::uint32_t length = high_ - low_ + 1;
  const std::uint32_t cum = ((code_ - low_ + 1) * total - 1) / length;
  const int s = n - 1 - static_cast<int>(cum);  // cumul[s] = n - s > cum >= n - s - 1
  narrow(total - static_cast<std::uint32_t>(s), total - static_cast<std::uint32_t>(s) - 1, total, length);
  return s;
}

void ArithDecoder::narrow(std::uint32_t cumul_hi, std::uint32_t cumul_lo, std::uint32_t total,
                          std::uint32_t length) {
  high_ = low_ - 1 + (length * cumul_hi) / total;
  low_ += (length * cumul_lo) / total;
  for (;;) {
    if (high_ < kQ2) {
    } else if (low_ >= kQ2) {
      code_ -= kQ2;
      low_ -= kQ2;
      high_ -= kQ2;
    } else if (low_ >= kQ1 && high_ < kQ3) {
      code_ -= kQ1;
      low_ -= kQ1;
      high_ -= kQ1;
    } else {
      break;
    }
    low_ <<= 1;
    high_ = (high_ << 1) | 1u;
    code_ = (code_ << 1) | next_bit();
  }
}

Status ArithDecoder::finish() {
  // The encoder wrote count_ - 14 de-stuffed bits for this segment (shifts + 2
  // flush bits; we read 16 + shifts). Resume right after the last of them.
  const std::uint64_t last = count_ - 14;
  in_->seek(after_[last & 15]);
  if (bad_stuffing_index_ != 0 && bad_stuffing_index_ <= last)
    return Status::error(Errc::kCorrupt, "bit " + std::to_string(bad_stuffing_bit_) +
                                             ": marker bit stuffing error (stuffing bit is 0 after " +
                                             std::to_string(kStuffingZeroRun) + " zeros)");
  return Status::success();
}

}  // namespace fba::codec
