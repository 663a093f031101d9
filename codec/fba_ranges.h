// FbaRangeState: the symbol ranges (min/max in quantized units) that an FBA
// decoder and encoder keep per parameter, and the quantiser steps.
//
// Based on: shared/spec/mpeg4-fba.md §5.5 (decode_new_minmax(): range = code *
// 60 / quant, defaults ceil(default/60)*60 / fap_quant set once per decoder as
// visage does), §5.6 (dequantisation Q * QP * fap_quant, viseme/expression
// ranges), Appendix A (BAPs: Q * BQP * pred_scale[bap_quant]; no defaults).
//
// Ranges are state: an intra plane without a new-min/max flag keeps the
// previous values. The decoder and the encoder both use this one class, so
// they cannot disagree.
#pragma once

#include <array>
#include <cstdint>

#include "codec/fba_syntax.h"
#include "fba/standard/status.h"

namespace fba::codec {

struct ParamRange {
  std::int32_t i_max = 0, i_min = 0, p_max = 0, p_min = 0;  // quantized units, min <= 0 <= max
};

// Index of the 7 viseme/expression fields in coding order.
enum VeField { kViseme1, kViseme2, kVisemeBlend, kExpr1, kIntensity1, kExpr2, kIntensity2, kNumVe };

// 1 when q is 0 (no quantisation), else q.
inline int quant_scale(int q) { return q ? q : 1; }
// Dequantisation step of FAP n (3..68): QP * fap_quant, or 1 at fap_quant 0.
std::int64_t fap_step(int fap, int fap_quant);
// Step of BAP n (1..296): BQP * pred_scale[bap_quant], or 1 at bap_quant 0.
std::int64_t bap_step(int bap, int bap_quant);
// Step of the blend/intensity fields: fap_quant (1 at 0); selects have step 1.
inline std::int64_t ve_step(int field, int fap_quant) {
  return (field == kVisemeBlend || field == kIntensity1 || field == kIntensity2) ? quant_scale(fap_quant) : 1;
}
// Largest range a 5-bit code can give: 31 * 60 / scale.
inline std::int32_t max_codable_range(int scale) { return 31 * kRangeDelta / quant_scale(scale); }
// Smallest code (0..31) whose range covers `need` (>= 0), or -1 if none.
int range_code_for(std::int32_t need, int scale);

class FbaRangeState {
 public:
  void reset();
  // Face part of an intra plane: defaults (first time only), then the new
  // min/max codes of masked FAPs; viseme/expression ranges for its fap_quant.
  void apply_fap_intra(const FapIntraSyntax& s);
  // Body part: the new min/max codes of masked BAPs. kOutOfRange (message
  // without location) when a masked BAP has never had all four ranges.
  Status apply_bap_intra(const BapIntraSyntax& s);

  const ParamRange& fap(int index0) const { return fap_[index0]; }
  const ParamRange& ve(int field) const { return ve_[field]; }
  const ParamRange& bap(int index0) const { return bap_[index0]; }

 private:
  std::array<ParamRange, kNumFaps> fap_{};
  std::array<ParamRange, kNumVe> ve_{};
  std::array<ParamRange, kNumBaps> bap_{};
  std::array<std::uint8_t, kNumBaps> bap_known_{};  // bit k: range k ever sent
  bool fap_defaults_set_ = false;
};

}  // namespace fba::codec
