// Based on: shared/spec/mpeg4-fba.md Appendix A (tables of the visage|SDK FBA
// decoder, which decodes all 79 public sample streams with them).
#include "fba/standard/bap_table.h"

#include <array>
#include <cassert>

namespace fba {
namespace {

// clang-format off
constexpr int kGroup1[] = {1, 2, 3};
constexpr int kGroup2[] = {4, 6, 10, 14};
constexpr int kGroup3[] = {5, 7, 11, 15};
constexpr int kGroup4[] = {8, 12, 16, 18, 20, 22};
constexpr int kGroup5[] = {9, 13, 17, 19, 21, 23};
constexpr int kGroup6[] = {32, 34, 36, 38, 42};
constexpr int kGroup7[] = {33, 35, 37, 39, 43};
constexpr int kGroup8[] = {24, 26, 28, 30, 40, 44, 46};
constexpr int kGroup9[] = {25, 27, 29, 31, 41, 45, 47};
constexpr int kGroup10[] = {48, 49, 50, 60, 61, 62, 87, 88, 89, 114, 115, 116};
constexpr int kGroup11[] = {54, 55, 56, 72, 73, 74, 99, 100, 101, 108, 109, 110, 120, 121, 122};
constexpr int kGroup12[] = {57, 58, 59, 66, 67, 68, 81, 82, 83, 93, 94, 95, 105, 106, 107, 117, 118, 119};
constexpr int kGroup13[] = {63, 64, 65, 69, 70, 71, 75, 76, 77, 90, 91, 92, 102, 103, 104, 111, 112, 113};
constexpr int kGroup14[] = {51, 52, 53, 78, 79, 80, 84, 85, 86, 96, 97, 98};
constexpr int kGroup15[] = {125, 131, 133, 137, 143, 145, 149, 155, 157, 161, 167, 169, 171, 173, 177, 179};
constexpr int kGroup16[] = {126, 132, 134, 138, 144, 146, 150, 156, 158, 162, 168, 170, 172, 174, 178, 180};
constexpr int kGroup17[] = {123, 127, 129, 135, 139, 141, 147, 151, 153, 159, 163, 165, 175};
constexpr int kGroup18[] = {124, 128, 130, 136, 140, 142, 148, 152, 154, 160, 164, 166, 176};
constexpr int kGroup19[] = {181, 182, 183, 184, 185, 186};
constexpr int kGroup20[] = {187, 188, 189, 190, 191, 192, 193, 194, 195, 196, 197, 198, 199, 200, 201, 202, 203, 204, 205, 206, 207, 208};
constexpr int kGroup21[] = {209, 210, 211, 212, 213, 214, 215, 216, 217, 218, 219, 220, 221, 222, 223, 224, 225, 226, 227, 228, 229, 230};
constexpr int kGroup22[] = {231, 232, 233, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244, 245, 246, 247, 248, 249, 250, 251, 252};
constexpr int kGroup23[] = {253, 254, 255, 256, 257, 258, 259, 260, 261, 262, 263, 264, 265, 266, 267, 268, 269, 270, 271, 272, 273, 274};
constexpr int kGroup24[] = {275, 276, 277, 278, 279, 280, 281, 282, 283, 284, 285, 286, 287, 288, 289, 290, 291, 292, 293, 294, 295, 296};
constexpr BapGroup kGroups[kNumBapGroups] = {
    {kGroup1, 3},
    {kGroup2, 4},
    {kGroup3, 4},
    {kGroup4, 6},
    {kGroup5, 6},
    {kGroup6, 5},
    {kGroup7, 5},
    {kGroup8, 7},
    {kGroup9, 7},
    {kGroup10, 12},
    {kGroup11, 15},
    {kGroup12, 18},
    {kGroup13, 18},
    {kGroup14, 12},
    {kGroup15, 16},
    {kGroup16, 16},
    {kGroup17, 13},
    {kGroup18, 13},
    {kGroup19, 6},
    {kGroup20, 22},
    {kGroup21, 22},
    {kGroup22, 22},
    {kGroup23, 22},
    {kGroup24, 22},
};

// BQP of BAP 1..296, 16 per row.
constexpr int kBqp[kNumBaps] = {
    170, 170, 170, 170, 170, 170, 170, 256, 256, 170, 170, 256, 256, 170, 170, 256,
    256, 256, 256, 256, 256, 256, 256, 170, 170, 170, 170, 170, 170, 170, 170, 170,
    170, 170, 170, 256, 256, 170, 170, 256, 256, 170, 170, 170, 170, 256, 256, 170,
    170, 170, 256, 256, 256, 170, 170, 170, 256, 256, 256, 170, 170, 170, 256, 256,
    256, 256, 256, 256, 256, 256, 256, 170, 170, 170, 256, 256, 256, 256, 256, 256,
    256, 256, 256, 256, 256, 256, 170, 170, 170, 256, 256, 256, 256, 256, 256, 256,
    256, 256, 170, 170, 170, 256, 256, 256, 256, 256, 256, 170, 170, 170, 256, 256,
    256, 170, 170, 170, 256, 256, 256, 170, 170, 170, 512, 512, 170, 170, 170, 170,
    256, 256, 170, 170, 170, 170, 256, 256, 170, 170, 170, 170, 256, 256, 170, 170,
    170, 170, 256, 256, 170, 170, 170, 170, 256, 256, 170, 170, 170, 170, 256, 256,
    170, 170, 170, 170, 256, 256, 170, 170, 170, 170, 170, 170, 170, 170, 256, 256,
    170, 170, 170, 170, 2, 2, 2, 170, 170, 170, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1,
};
constexpr int kPredScale[kNumBapQuant] = {0, 1, 2, 3, 5, 7, 9, 11, 14, 17, 20, 23, 27, 31, 35, 39,
                                           43, 47, 52, 57, 62, 67, 72, 77, 82, 88, 94, 100, 106, 113, 120, 127};
// clang-format on

std::array<unsigned char, kNumBaps> make_group_of() {
  std::array<unsigned char, kNumBaps> g{};
  for (int i = 0; i < kNumBapGroups; ++i)
    for (int j = 0; j < kGroups[i].size; ++j) g[kGroups[i].baps[j] - 1] = static_cast<unsigned char>(i + 1);
  return g;
}

}  // namespace

BapGroup bap_group(int group) {
  assert(group >= 1 && group <= kNumBapGroups);
  return kGroups[group - 1];
}

int bap_group_of(int n) {
  static const std::array<unsigned char, kNumBaps> kGroupOf = make_group_of();
  assert(n >= 1 && n <= kNumBaps);
  return kGroupOf[n - 1];
}

int bap_bqp(int n) {
  assert(n >= 1 && n <= kNumBaps);
  return kBqp[n - 1];
}

int bap_pred_scale(int bap_quant) {
  assert(bap_quant >= 0 && bap_quant < kNumBapQuant);
  return kPredScale[bap_quant];
}

}  // namespace fba
