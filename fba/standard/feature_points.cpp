#include "fba/standard/feature_points.h"

#include <charconv>

namespace fba {
namespace {

constexpr std::array<int, 12> kGroupSize = {0, 0, 14, 14, 6, 4, 4, 1, 10, 15, 10, 6};

constexpr Side L = Side::kLeft;
constexpr Side R = Side::kRight;
constexpr Side C = Side::kCenter;

// Descriptions: spec §3 (UNVERIFIED wording, recalled from Annex C). Twins follow
// the left/right wording of each description.
const std::array<FpInfo, kNumFeaturePoints> kTable = {{
    {{2, 1}, "bottom of the chin", C, {2, 1}},
    {{2, 2}, "middle point of inner upper lip contour", C, {2, 2}},
    {{2, 3}, "middle point of inner lower lip contour", C, {2, 3}},
    {{2, 4}, "left corner of inner lip contour", L, {2, 5}},
    {{2, 5}, "right corner of inner lip contour", R, {2, 4}},
    {{2, 6}, "midpoint between 2.2 and 2.4 (inner upper lip)", L, {2, 7}},
    {{2, 7}, "midpoint between 2.2 and 2.5 (inner upper lip)", R, {2, 6}},
    {{2, 8}, "midpoint between 2.3 and 2.4 (inner lower lip)", L, {2, 9}},
    {{2, 9}, "midpoint between 2.3 and 2.5 (inner lower lip)", R, {2, 8}},
    {{2, 10}, "chin boss", C, {2, 10}},
    {{2, 11}, "chin left corner", L, {2, 12}},
    {{2, 12}, "chin right corner", R, {2, 11}},
    {{2, 13}, "left corner of jaw bone", L, {2, 14}},
    {{2, 14}, "right corner of jaw bone", R, {2, 13}},
    {{3, 1}, "center of upper inner left eyelid", L, {3, 2}},
    {{3, 2}, "center of upper inner right eyelid", R, {3, 1}},
    {{3, 3}, "center of lower inner left eyelid", L, {3, 4}},
    {{3, 4}, "center of lower inner right eyelid", R, {3, 3}},
    {{3, 5}, "center of the pupil of left eye", L, {3, 6}},
    {{3, 6}, "center of the pupil of right eye", R, {3, 5}},
    {{3, 7}, "left corner of left eye (outer)", L, {3, 12}},
    {{3, 8}, "left corner of right eye (inner)", R, {3, 11}},
    {{3, 9}, "center of lower outer left eyelid", L, {3, 10}},
    {{3, 10}, "center of lower outer right eyelid", R, {3, 9}},
    {{3, 11}, "right corner of left eye (inner)", L, {3, 8}},
    {{3, 12}, "right corner of right eye (outer)", R, {3, 7}},
    {{3, 13}, "center of upper outer left eyelid", L, {3, 14}},
    {{3, 14}, "center of upper outer right eyelid", R, {3, 13}},
    {{4, 1}, "right corner of left eyebrow (inner)", L, {4, 2}},
    {{4, 2}, "left corner of right eyebrow (inner)", R, {4, 1}},
    {{4, 3}, "uppermost point of the left eyebrow", L, {4, 4}},
    {{4, 4}, "uppermost point of the right eyebrow", R, {4, 3}},
    {{4, 5}, "left corner of left eyebrow (outer)", L, {4, 6}},
    {{4, 6}, "right corner of right eyebrow (outer)", R, {4, 5}},
    {{5, 1}, "center of the left cheek", L, {5, 2}},
    {{5, 2}, "center of the right cheek", R, {5, 1}},
    {{5, 3}, "left cheek bone", L, {5, 4}},
    {{5, 4}, "right cheek bone", R, {5, 3}},
    {{6, 1}, "tip of the tongue", C, {6, 1}},
    {{6, 2}, "center of the tongue body", C, {6, 2}},
    {{6, 3}, "left border of the tongue", L, {6, 4}},
    {{6, 4}, "right border of the tongue", R, {6, 3}},
    {{7, 1}, "top of spine (center of head rotation)", C, {7, 1}},
    {{8, 1}, "middle point of outer upper lip contour", C, {8, 1}},
    {{8, 2}, "middle point of outer lower lip contour", C, {8, 2}},
    {{8, 3}, "left corner of outer lip contour", L, {8, 4}},
    {{8, 4}, "right corner of outer lip contour", R, {8, 3}},
    {{8, 5}, "midpoint between 8.3 and 8.1 (outer upper lip)", L, {8, 6}},
    {{8, 6}, "midpoint between 8.4 and 8.1 (outer upper lip)", R, {8, 5}},
    {{8, 7}, "midpoint between 8.3 and 8.2 (outer lower lip)", L, {8, 8}},
    {{8, 8}, "midpoint between 8.4 and 8.2 (outer lower lip)", R, {8, 7}},
    {{8, 9}, "right high point of Cupid's bow", R, {8, 10}},
    {{8, 10}, "left high point of Cupid's bow", L, {8, 9}},
    {{9, 1}, "left nostril border", L, {9, 2}},
    {{9, 2}, "right nostril border", R, {9, 1}},
    {{9, 3}, "nose tip", C, {9, 3}},
    {{9, 4}, "bottom right edge of nose", R, {9, 5}},
    {{9, 5}, "bottom left edge of nose", L, {9, 4}},
    {{9, 6}, "right upper edge of nose bone", R, {9, 7}},
    {{9, 7}, "left upper edge of nose bone", L, {9, 6}},
    {{9, 8}, "top of the upper teeth", C, {9, 8}},
    {{9, 9}, "bottom of the lower teeth", C, {9, 9}},
    {{9, 10}, "bottom of the upper teeth", C, {9, 10}},
    {{9, 11}, "top of the lower teeth", C, {9, 11}},
    {{9, 12}, "middle lower edge of nose bone (nose bump)", C, {9, 12}},
    {{9, 13}, "left lower edge of nose bone", L, {9, 14}},
    {{9, 14}, "right lower edge of nose bone", R, {9, 13}},
    {{9, 15}, "bottom middle edge of nose", C, {9, 15}},
    {{10, 1}, "top of left ear", L, {10, 2}},
    {{10, 2}, "top of right ear", R, {10, 1}},
    {{10, 3}, "back of left ear", L, {10, 4}},
    {{10, 4}, "back of right ear", R, {10, 3}},
    {{10, 5}, "bottom of left ear lobe", L, {10, 6}},
    {{10, 6}, "bottom of right ear lobe", R, {10, 5}},
    {{10, 7}, "lower contact point between left lobe and face", L, {10, 8}},
    {{10, 8}, "lower contact point between right lobe and face", R, {10, 7}},
    {{10, 9}, "upper contact point between left ear and face", L, {10, 10}},
    {{10, 10}, "upper contact point between right ear and face", R, {10, 9}},
    {{11, 1}, "middle border between hair and forehead", C, {11, 1}},
    {{11, 2}, "right border between hair and forehead", R, {11, 3}},
    {{11, 3}, "left border between hair and forehead", L, {11, 2}},
    {{11, 4}, "top of skull", C, {11, 4}},
    {{11, 5}, "hair thickness over 11.4", C, {11, 5}},
    {{11, 6}, "back of skull", C, {11, 6}},
}};

}  // namespace

int fp_group_size(int group) {
  return (group >= kFirstFpGroup && group <= kLastFpGroup) ? kGroupSize[group] : 0;
}

bool is_valid_fp(FpId id) { return id.index >= 1 && id.index <= fp_group_size(id.group); }

int fp_dense_index(FpId id) {
  if (!is_valid_fp(id)) return -1;
  int base = 0;
  for (int g = kFirstFpGroup; g < id.group; ++g) base += kGroupSize[g];
  return base + id.index - 1;
}

FpId fp_from_dense_index(int dense) { return kTable[dense].id; }

const FpInfo& fp_info(FpId id) { return kTable[fp_dense_index(id)]; }

const std::array<FpInfo, kNumFeaturePoints>& fp_table() { return kTable; }

std::string to_string(FpId id) { return std::to_string(id.group) + "." + std::to_string(id.index); }

std::optional<FpId> parse_fp_id(std::string_view text) {
  const auto dot = text.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 >= text.size()) return std::nullopt;
  int g = 0, i = 0;
  const char* b = text.data();
  const char* e = text.data() + text.size();
  auto r1 = std::from_chars(b, b + dot, g);
  if (r1.ec != std::errc() || r1.ptr != b + dot) return std::nullopt;
  auto r2 = std::from_chars(b + dot + 1, e, i);
  if (r2.ec != std::errc() || r2.ptr != e) return std::nullopt;
  if (g < 0 || g > 255 || i < 0 || i > 255) return std::nullopt;
  FpId id{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(i)};
  if (!is_valid_fp(id)) return std::nullopt;
  return id;
}

}  // namespace fba
