#include "fba/standard/fap_table.h"

namespace fba {
namespace {

// clang-format off
// Columns: number, name, description, unit, fp, motion, axis, sign, unidirectional,
// group, qp, i_max, p_max, twin.
// UNVERIFIED (spec §1.2): FAP 41, 42 and 47 are marked unidirectional from memory
// of ISO Table C-1; 3 and 14 are unidirectional per Greta's ranges (0..1080, 0..600).
// UNVERIFIED: FAP 67/68 (pull ear) act on 10.3/10.4 (back of the ear) per the
// recalled standard; Greta's editor labels them 10.1/10.2 by copy-paste.
// FAP 19 uses IRISD (Greta, the standard); Xface's MNS is a bug (spec §1.1).
// FAP 29/30 (pupil dilation) unit IRISD as in Xface; their FP is the pupil centre.
// FAP 47 tongue_roll: ranges are visage's (+-1080/+-420); Greta uses +-300.
// FAP 41/42 lift_cheek: I range +-600 is visage's; Greta uses +-900.
const std::array<FapInfo, kNumFaps> kTable = {{
    {1, "fap1_viseme", "FAP 1 - Viseme.", FapuKind::kNone, FpId{0, 0}, Motion::kHighLevel, Axis::kNone, 0, false, 1, 1, 0, 0, 0},
    {2, "fap2_expression", "FAP 2 - Expression.", FapuKind::kNone, FpId{0, 0}, Motion::kHighLevel, Axis::kNone, 0, false, 1, 1, 0, 0, 0},
    {3, "open_jaw", "Vertical jaw displacement (does not affect mouth opening).", FapuKind::kMNS, FpId{2, 1}, Motion::kTranslation, Axis::kY, -1, true, 2, 4, 1080, 360, 0},
    {4, "lower_t_midlip", "Vertical top middle inner lip displacement.", FapuKind::kMNS, FpId{2, 2}, Motion::kTranslation, Axis::kY, -1, false, 2, 2, 600, 180, 0},
    {5, "raise_b_midlip", "Vertical bottom middle inner lip displacement.", FapuKind::kMNS, FpId{2, 3}, Motion::kTranslation, Axis::kY, 1, false, 2, 2, 1860, 600, 0},
    {6, "stretch_l_cornerlip", "Horizontal displacement of left inner lip corner.", FapuKind::kMW, FpId{2, 4}, Motion::kTranslation, Axis::kX, 1, false, 2, 2, 600, 180, 7},
    {7, "stretch_r_cornerlip", "Horizontal displacement of right inner lip corner.", FapuKind::kMW, FpId{2, 5}, Motion::kTranslation, Axis::kX, -1, false, 2, 2, 600, 180, 6},
    {8, "lower_t_lip_lm", "Vertical displacement of midpoint between left corner and middle of top inner lip.", FapuKind::kMNS, FpId{2, 6}, Motion::kTranslation, Axis::kY, -1, false, 2, 2, 600, 180, 9},
    {9, "lower_t_lip_rm", "Vertical displacement of midpoint between right corner and middle of top inner lip.", FapuKind::kMNS, FpId{2, 7}, Motion::kTranslation, Axis::kY, -1, false, 2, 2, 600, 180, 8},
    {10, "raise_b_lip_lm", "Vertical displacement of midpoint between left corner and middle of bottom inner lip.", FapuKind::kMNS, FpId{2, 8}, Motion::kTranslation, Axis::kY, 1, false, 2, 2, 1860, 600, 11},
    {11, "raise_b_lip_rm", "Vertical displacement of midpoint between right corner and middle of bottom inner lip.", FapuKind::kMNS, FpId{2, 9}, Motion::kTranslation, Axis::kY, 1, false, 2, 2, 1860, 600, 10},
    {12, "raise_l_cornerlip", "Vertical displacement of left inner lip corner.", FapuKind::kMNS, FpId{2, 4}, Motion::kTranslation, Axis::kY, 1, false, 2, 2, 600, 180, 13},
    {13, "raise_r_cornerlip", "Vertical displacement of right inner lip corner.", FapuKind::kMNS, FpId{2, 5}, Motion::kTranslation, Axis::kY, 1, false, 2, 2, 600, 180, 12},
    {14, "thrust_jaw", "Depth displacement of jaw.", FapuKind::kMNS, FpId{2, 1}, Motion::kTranslation, Axis::kZ, 1, true, 2, 1, 600, 180, 0},
    {15, "shift_jaw", "Side to side displacement of jaw.", FapuKind::kMW, FpId{2, 1}, Motion::kTranslation, Axis::kX, -1, false, 2, 1, 1080, 360, 0},
    {16, "push_b_lip", "Depth displacement of bottom middle lip.", FapuKind::kMNS, FpId{2, 3}, Motion::kTranslation, Axis::kZ, 1, false, 2, 1, 1080, 360, 0},
    {17, "push_t_lip", "Depth displacement of top middle lip.", FapuKind::kMNS, FpId{2, 2}, Motion::kTranslation, Axis::kZ, 1, false, 2, 1, 1080, 360, 0},
    {18, "depress_chin", "Upward and compressing movement of the chin (like in sadness).", FapuKind::kMNS, FpId{2, 10}, Motion::kTranslation, Axis::kY, 1, false, 2, 1, 420, 180, 0},
    {19, "close_t_l_eyelid", "Vertical displacement of top left eyelid.", FapuKind::kIRISD, FpId{3, 1}, Motion::kTranslation, Axis::kY, -1, false, 3, 1, 1080, 600, 20},
    {20, "close_t_r_eyelid", "Vertical displacement of top right eyelid.", FapuKind::kIRISD, FpId{3, 2}, Motion::kTranslation, Axis::kY, -1, false, 3, 1, 1080, 600, 19},
    {21, "close_b_l_eyelid", "Vertical displacement of bottom left eyelid.", FapuKind::kIRISD, FpId{3, 3}, Motion::kTranslation, Axis::kY, 1, false, 3, 1, 600, 240, 22},
    {22, "close_b_r_eyelid", "Vertical displacement of bottom right eyelid.", FapuKind::kIRISD, FpId{3, 4}, Motion::kTranslation, Axis::kY, 1, false, 3, 1, 600, 240, 21},
    {23, "yaw_l_eyeball", "Horizontal orientation of left eyeball; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{3, 5}, Motion::kRotation, Axis::kY, 1, false, 3, 128, 1200, 420, 24},
    {24, "yaw_r_eyeball", "Horizontal orientation of right eyeball; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{3, 6}, Motion::kRotation, Axis::kY, 1, false, 3, 128, 1200, 420, 23},
    {25, "pitch_l_eyeball", "Vertical orientation of left eyeball; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{3, 5}, Motion::kRotation, Axis::kX, 1, false, 3, 128, 900, 300, 26},
    {26, "pitch_r_eyeball", "Vertical orientation of right eyeball; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{3, 6}, Motion::kRotation, Axis::kX, 1, false, 3, 128, 900, 300, 25},
    {27, "thrust_l_eyeball", "Depth displacement of left eyeball.", FapuKind::kES, FpId{3, 5}, Motion::kTranslation, Axis::kZ, 1, false, 3, 1, 600, 180, 28},
    {28, "thrust_r_eyeball", "Depth displacement of right eyeball.", FapuKind::kES, FpId{3, 6}, Motion::kTranslation, Axis::kZ, 1, false, 3, 1, 600, 180, 27},
    {29, "dilate_l_pupil", "Dilation of left pupil.", FapuKind::kIRISD, FpId{3, 5}, Motion::kScale, Axis::kNone, 1, false, 3, 1, 420, 120, 30},
    {30, "dilate_r_pupil", "Dilation of right pupil.", FapuKind::kIRISD, FpId{3, 6}, Motion::kScale, Axis::kNone, 1, false, 3, 1, 420, 120, 29},
    {31, "raise_l_i_eyebrow", "Vertical displacement of left inner eyebrow.", FapuKind::kENS, FpId{4, 1}, Motion::kTranslation, Axis::kY, 1, false, 4, 2, 900, 360, 32},
    {32, "raise_r_i_eyebrow", "Vertical displacement of right inner eyebrow.", FapuKind::kENS, FpId{4, 2}, Motion::kTranslation, Axis::kY, 1, false, 4, 2, 900, 360, 31},
    {33, "raise_l_m_eyebrow", "Vertical displacement of left middle eyebrow.", FapuKind::kENS, FpId{4, 3}, Motion::kTranslation, Axis::kY, 1, false, 4, 2, 900, 360, 34},
    {34, "raise_r_m_eyebrow", "Vertical displacement of right middle eyebrow.", FapuKind::kENS, FpId{4, 4}, Motion::kTranslation, Axis::kY, 1, false, 4, 2, 900, 360, 33},
    {35, "raise_l_o_eyebrow", "Vertical displacement of left outer eyebrow.", FapuKind::kENS, FpId{4, 5}, Motion::kTranslation, Axis::kY, 1, false, 4, 2, 900, 360, 36},
    {36, "raise_r_o_eyebrow", "Vertical displacement of right outer eyebrow.", FapuKind::kENS, FpId{4, 6}, Motion::kTranslation, Axis::kY, 1, false, 4, 2, 900, 360, 35},
    {37, "squeeze_l_eyebrow", "Horizontal displacement of left eyebrow.", FapuKind::kES, FpId{4, 1}, Motion::kTranslation, Axis::kX, -1, false, 4, 1, 900, 300, 38},
    {38, "squeeze_r_eyebrow", "Horizontal displacement of right eyebrow.", FapuKind::kES, FpId{4, 2}, Motion::kTranslation, Axis::kX, 1, false, 4, 1, 900, 300, 37},
    {39, "puff_l_cheek", "Horizontal displacement of left cheeck.", FapuKind::kES, FpId{5, 1}, Motion::kTranslation, Axis::kX, 1, false, 5, 2, 900, 300, 40},
    {40, "puff_r_cheek", "Horizontal displacement of right cheeck.", FapuKind::kES, FpId{5, 2}, Motion::kTranslation, Axis::kX, -1, false, 5, 2, 900, 300, 39},
    {41, "lift_l_cheek", "Vertical displacement of left cheek.", FapuKind::kENS, FpId{5, 3}, Motion::kTranslation, Axis::kY, 1, true, 5, 2, 600, 180, 42},
    {42, "lift_r_cheek", "Vertical displacement of right cheek.", FapuKind::kENS, FpId{5, 4}, Motion::kTranslation, Axis::kY, 1, true, 5, 2, 600, 180, 41},
    {43, "shift_tongue_tip", "Horizontal displacement of tongue tip.", FapuKind::kMW, FpId{6, 1}, Motion::kTranslation, Axis::kX, -1, false, 6, 1, 1080, 420, 0},
    {44, "raise_tongue_tip", "Vertical displacement of tongue tip.", FapuKind::kMNS, FpId{6, 1}, Motion::kTranslation, Axis::kY, 1, false, 6, 1, 1080, 420, 0},
    {45, "thrust_tongue_tip", "Depth displacement of tongue tip.", FapuKind::kMW, FpId{6, 1}, Motion::kTranslation, Axis::kZ, 1, false, 6, 1, 1080, 420, 0},
    {46, "raise_tongue", "Vertical displacement of tongue.", FapuKind::kMNS, FpId{6, 2}, Motion::kTranslation, Axis::kY, 1, false, 6, 1, 1080, 420, 0},
    {47, "tongue_roll", "Rolling of the tongue into U shape; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{6, 3}, Motion::kRotation, Axis::kNone, 1, true, 6, 512, 1080, 420, 0},
    {48, "head_pitch", "Head pitch angle from top of spine; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{7, 1}, Motion::kRotation, Axis::kX, 1, false, 7, 170, 1860, 600, 0},
    {49, "head_yaw", "Head yaw angle from top of spine; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{7, 1}, Motion::kRotation, Axis::kY, 1, false, 7, 170, 1860, 600, 0},
    {50, "head_roll", "Head roll angle from top of spine; NOTE: the unit for rotation in 1e-5 rad.", FapuKind::kAU, FpId{7, 1}, Motion::kRotation, Axis::kZ, 1, false, 7, 170, 1860, 600, 0},
    {51, "lower_t_midlip_o", "Vertical top middle outer lip displacement.", FapuKind::kMNS, FpId{8, 1}, Motion::kTranslation, Axis::kY, -1, false, 8, 2, 600, 180, 0},
    {52, "raise_b_midlip_o", "Vertical bottom middle outer lip displacement.", FapuKind::kMNS, FpId{8, 2}, Motion::kTranslation, Axis::kY, 1, false, 8, 2, 1860, 600, 0},
    {53, "stretch_l_cornerlip_o", "Horizontal displacement of left outer lip corner.", FapuKind::kMW, FpId{8, 3}, Motion::kTranslation, Axis::kX, 1, false, 8, 2, 600, 180, 54},
    {54, "stretch_r_cornerlip_o", "Horizontal displacement of right outer lip corner.", FapuKind::kMW, FpId{8, 4}, Motion::kTranslation, Axis::kX, -1, false, 8, 2, 600, 180, 53},
    {55, "lower_t_lip_lm_o", "Vertical displacement of midpoint between left corner and middle of top outer lip.", FapuKind::kMNS, FpId{8, 5}, Motion::kTranslation, Axis::kY, -1, false, 8, 2, 600, 180, 56},
    {56, "lower_t_lip_rm_o", "Vertical displacement of midpoint between right corner and middle of top outer lip.", FapuKind::kMNS, FpId{8, 6}, Motion::kTranslation, Axis::kY, -1, false, 8, 2, 600, 180, 55},
    {57, "raise_b_lip_lm_o", "Vertical displacement of midpoint between left corner and middle of bottom outer lip.", FapuKind::kMNS, FpId{8, 7}, Motion::kTranslation, Axis::kY, 1, false, 8, 2, 1860, 600, 58},
    {58, "raise_b_lip_rm_o", "Vertical displacement of midpoint between right corner and middle of bottom outer lip.", FapuKind::kMNS, FpId{8, 8}, Motion::kTranslation, Axis::kY, 1, false, 8, 2, 1860, 600, 57},
    {59, "raise_l_cornerlip_o", "Vertical displacement of left outer lip corner.", FapuKind::kMNS, FpId{8, 3}, Motion::kTranslation, Axis::kY, 1, false, 8, 2, 600, 180, 60},
    {60, "raise_r_cornerlip_o", "Vertical displacement of right outer lip corner.", FapuKind::kMNS, FpId{8, 4}, Motion::kTranslation, Axis::kY, 1, false, 8, 2, 600, 180, 59},
    {61, "stretch_l_nose", "Horizontal displacement of left side of nose.", FapuKind::kENS, FpId{9, 1}, Motion::kTranslation, Axis::kX, 1, false, 9, 1, 540, 120, 62},
    {62, "stretch_r_nose", "Horizontal displacement of right side of nose.", FapuKind::kENS, FpId{9, 2}, Motion::kTranslation, Axis::kX, -1, false, 9, 1, 540, 120, 61},
    {63, "raise_nose", "Vertical displacement of nose tip.", FapuKind::kENS, FpId{9, 3}, Motion::kTranslation, Axis::kY, 1, false, 9, 1, 680, 180, 0},
    {64, "bend_nose", "Horizontal displacement of nose tip.", FapuKind::kENS, FpId{9, 3}, Motion::kTranslation, Axis::kX, -1, false, 9, 1, 900, 180, 0},
    {65, "raise_l_ear", "Vertical displacement of left ear.", FapuKind::kENS, FpId{10, 1}, Motion::kTranslation, Axis::kY, 1, false, 10, 1, 900, 240, 66},
    {66, "raise_r_ear", "Vertical displacement of right ear.", FapuKind::kENS, FpId{10, 2}, Motion::kTranslation, Axis::kY, 1, false, 10, 1, 900, 240, 65},
    {67, "pull_l_ear", "Horizontal displacement of left ear.", FapuKind::kENS, FpId{10, 3}, Motion::kTranslation, Axis::kX, 1, false, 10, 1, 900, 300, 68},
    {68, "pull_r_ear", "Horizontal displacement of right ear.", FapuKind::kENS, FpId{10, 4}, Motion::kTranslation, Axis::kX, -1, false, 10, 1, 900, 300, 67},
}};
// clang-format on

// 1-based FAP number of the first FAP of each group, plus the end (mask_index[] + 1).
constexpr std::array<int, kNumFapGroups + 1> kGroupStart = {1, 3, 19, 31, 39, 43, 48, 51, 61, 65, 69};

}  // namespace

const FapInfo& fap_info(int n) { return kTable[n - 1]; }

const std::array<FapInfo, kNumFaps>& fap_table() { return kTable; }

std::optional<int> fap_by_name(std::string_view name) {
  for (const FapInfo& f : kTable)
    if (name == f.name) return f.number;
  return std::nullopt;
}

int fap_group_begin(int group) { return kGroupStart[group - 1]; }
int fap_group_end(int group) { return kGroupStart[group]; }

const char* to_string(FapuKind unit) {
  switch (unit) {
    case FapuKind::kNone: return "-";
    case FapuKind::kES: return "ES";
    case FapuKind::kIRISD: return "IRISD";
    case FapuKind::kENS: return "ENS";
    case FapuKind::kMNS: return "MNS";
    case FapuKind::kMW: return "MW";
    case FapuKind::kAU: return "AU";
  }
  return "?";
}

glm::dvec3 axis_vector(Axis a) {
  switch (a) {
    case Axis::kX: return {1, 0, 0};
    case Axis::kY: return {0, 1, 0};
    case Axis::kZ: return {0, 0, 1};
    case Axis::kNone: break;
  }
  return {0, 0, 0};
}

}  // namespace fba
