// Based on: shared/spec/mpeg4-fba.md §5.5, §5.6, Appendix A (see header).
#include "codec/fba_ranges.h"

#include <string>

#include "fba/standard/bap_table.h"
#include "fba/standard/fap_table.h"

namespace fba::codec {
namespace {

std::int32_t default_range(int table_max, int fap_quant) {
  const int rounded = (table_max + kRangeDelta - 1) / kRangeDelta * kRangeDelta;
  return rounded / quant_scale(fap_quant);
}

template <int N>
void apply_codes(const NewMinMax<N>& m, const std::array<bool, N>& mask, int scale,
                 std::array<ParamRange, N>* ranges, std::uint8_t* known) {
  for (int i = 0; i < N; ++i) {
    if (!mask[i]) continue;
    ParamRange& r = (*ranges)[i];
    if (m.is_i_new_max) r.i_max = m.i_new_max[i] * kRangeDelta / scale;
    if (m.is_i_new_min) r.i_min = -(m.i_new_min[i] * kRangeDelta / scale);
    if (m.is_p_new_max) r.p_max = m.p_new_max[i] * kRangeDelta / scale;
    if (m.is_p_new_min) r.p_min = -(m.p_new_min[i] * kRangeDelta / scale);
    if (known)
      known[i] |= static_cast<std::uint8_t>((m.is_i_new_max ? 1 : 0) | (m.is_i_new_min ? 2 : 0) |
                                            (m.is_p_new_max ? 4 : 0) | (m.is_p_new_min ? 8 : 0));
  }
}

}  // namespace

std::int64_t fap_step(int fap, int fap_quant) {
  return fap_quant ? std::int64_t{fap_info(fap).qp} * fap_quant : 1;
}

std::int64_t bap_step(int bap, int bap_quant) {
  const int ps = bap_pred_scale(bap_quant);
  return ps ? std::int64_t{bap_bqp(bap)} * ps : 1;
}

int range_code_for(std::int32_t need, int scale) {
  for (int code = 0; code < 32; ++code)
    if (code * kRangeDelta / quant_scale(scale) >= need) return code;
  return -1;
}

void FbaRangeState::reset() { *this = FbaRangeState{}; }

void FbaRangeState::apply_fap_intra(const FapIntraSyntax& s) {
  if (!fap_defaults_set_) {
    // visage sets the defaults once per decoder, with the first fap_quant.
    for (int n = 3; n <= kNumFaps; ++n) {
      const FapInfo& info = fap_info(n);
      ParamRange& r = fap_[n - 1];
      r.i_max = default_range(info.i_max, s.fap_quant);
      r.i_min = -r.i_max;
      r.p_max = default_range(info.p_max, s.fap_quant);
      r.p_min = -r.p_max;
    }
    fap_defaults_set_ = true;
  }
  std::array<bool, kNumFaps> low_level = s.fap_mask;
  low_level[0] = low_level[1] = false;
  apply_codes<kNumFaps>(s.minmax, low_level, quant_scale(s.fap_quant), &fap_, nullptr);
  const int fq = quant_scale(s.fap_quant);
  const std::int32_t b = (63 + s.fap_quant / 2) / fq;
  const std::int32_t ve_max[kNumVe] = {14, 14, b, 6, b, 6, b};
  for (int k = 0; k < kNumVe; ++k) ve_[k] = ParamRange{ve_max[k], 0, ve_max[k], -ve_max[k]};
}

Status FbaRangeState::apply_bap_intra(const BapIntraSyntax& s) {
  apply_codes<kNumBaps>(s.minmax, s.bap_mask, quant_scale(bap_pred_scale(s.bap_quant)), &bap_,
                        bap_known_.data());
  for (int i = 0; i < kNumBaps; ++i)
    if (s.bap_mask[i] && bap_known_[i] != 15)
      return Status::error(Errc::kOutOfRange,
                           "BAP " + std::to_string(i + 1) +
                               " is masked but its ranges were never sent (BAPs have no default ranges)");
  return Status::success();
}

}  // namespace fba::codec
