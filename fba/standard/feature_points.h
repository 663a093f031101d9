// The 84 MPEG-4 facial feature points (FDP), groups 2..11.
//
// Based on: ISO/IEC 14496-2 Annex C FDP set, as compiled in shared/spec/mpeg4-fba.md §3.
// Group sizes {14,14,6,4,4,1,10,15,10,6} are verified (visage FDP.cpp); the
// descriptions are the spec's UNVERIFIED recalled list, cross-checked with the
// Greta labels and with Tables 1-2 of the paper (which fix 3.7/3.12 as outer eye
// corners, 3.8/3.11 as inner ones, 9.6/9.7 and 11.2/11.3 as right/left).
//
// Side convention: MPEG-4 "left" is the face's own left, +X in our frame.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace fba {

constexpr int kNumFeaturePoints = 84;
constexpr int kFirstFpGroup = 2;
constexpr int kLastFpGroup = 11;

// A feature point id "group.index", e.g. {2, 1} for 2.1 (bottom of the chin).
struct FpId {
  std::uint8_t group = 0;
  std::uint8_t index = 0;

  constexpr bool operator==(FpId o) const { return group == o.group && index == o.index; }
  constexpr bool operator!=(FpId o) const { return !(*this == o); }
};

enum class Side : std::uint8_t { kCenter, kLeft, kRight };

struct FpInfo {
  FpId id;
  const char* description;
  Side side;
  FpId twin;  // mirror-image point; equals id for points on the midline
};

// Number of points in group g (2..11), 0 for other groups.
int fp_group_size(int group);

// True when id names one of the 84 points.
bool is_valid_fp(FpId id);

// Dense index 0..83 (group-major order), or -1 when id is not valid.
int fp_dense_index(FpId id);

// Inverse of fp_dense_index; dense must be in 0..83.
FpId fp_from_dense_index(int dense);

// Table entry for a valid id (undefined for invalid ids: check is_valid_fp first).
const FpInfo& fp_info(FpId id);

// All 84 entries in dense order.
const std::array<FpInfo, kNumFeaturePoints>& fp_table();

// "2.1" for {2,1}.
std::string to_string(FpId id);

// Parses "2.1" (surrounding blanks not allowed). Returns nullopt unless the id is valid.
std::optional<FpId> parse_fp_id(std::string_view text);

}  // namespace fba
