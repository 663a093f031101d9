// The 296 MPEG-4 Body Animation Parameters as the FBA bitstream codes them:
// 24 BAP groups (membership and coding order), the quantiser step BQP of each
// BAP and the prediction scale per bap_quant.
//
// Based on: shared/spec/mpeg4-fba.md Appendix A (visage FBADecoder init():
// bap_mask_index[24][..]; FBACodecCommon.h: fba_cooondef_BQP[296], the active
// "experiment -edp" variant, and fba_cooondef_bap_pred_scale[32]).
//
// BAP numbers are 1-based (1..296). Values are integer BAP units; a BAP's
// reconstructed value is Q * bqp * pred_scale[bap_quant] (spec Appendix A).
#pragma once

#include "fba/standard/fap_frame.h"  // kNumBaps

namespace fba {

constexpr int kNumBapGroups = 24;
constexpr int kNumBapQuant = 32;  // bap_quant is 5 bits

struct BapGroup {
  const int* baps;  // BAP numbers in coding order
  int size;
};

// Group g (1..24).
BapGroup bap_group(int group);
// Group (1..24) that BAP n (1..296) belongs to.
int bap_group_of(int n);
// BQP of BAP n (1..296): 1, 2, 170, 256 or 512.
int bap_bqp(int n);
// pred_scale[bap_quant] for bap_quant 0..31 (0 at 0: no quantisation).
int bap_pred_scale(int bap_quant);

}  // namespace fba
