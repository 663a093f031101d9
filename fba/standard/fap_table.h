// The 68 MPEG-4 Facial Animation Parameters: one table, the single source of truth.
//
// Based on: shared/spec/mpeg4-fba.md §1.1 (names: visage FBAPs.h; units, FPs, axes
// and signs: Greta Face.java; groups: mask_index[]; QP and default I/P ranges:
// visage FBADecoder init()), §1.2 (twins, unidirectional FAPs).
//
// Frame: MPEG-4 neutral face, +X = face's left, +Y up, +Z towards the viewer.
// Translation FAPs: value v moves `fp` by v * FAPU along `axis`, times `sign`.
// Rotation FAPs (eyeballs, head): v * 1e-5 rad about +`axis` (right-hand rule),
// which gives: eyeball yaw left, eyeball pitch down, head pitch down (nod),
// head yaw left, head roll right, for positive values.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

#include "fba/standard/feature_points.h"

namespace fba {

constexpr int kNumFaps = 68;
constexpr int kNumFapGroups = 10;

enum class FapuKind : std::uint8_t { kNone, kES, kIRISD, kENS, kMNS, kMW, kAU };

enum class Axis : std::uint8_t { kNone, kX, kY, kZ };

// The unit vector along `a` in the MPEG-4 frame ((1, 0, 0) for kX); (0, 0, 0) for kNone.
glm::dvec3 axis_vector(Axis a);

enum class Motion : std::uint8_t {
  kHighLevel,    // FAP 1 (viseme), FAP 2 (expression)
  kTranslation,  // moves fp along axis
  kRotation,     // rotates about axis (tongue roll: axis kNone, a bending)
  kScale,        // pupil dilation (FAP 29/30): grows the pupil
};

struct FapInfo {
  int number;               // 1..68
  const char* name;         // e.g. "open_jaw"
  const char* description;  // the standard's one-line description (visage FBAPs.h)
  FapuKind unit;
  FpId fp;                  // feature point moved ({0,0} for FAP 1/2)
  Motion motion;
  Axis axis;
  int sign;                 // +1/-1: direction of a positive value along +axis (0 for FAP 1/2)
  bool unidirectional;      // only positive values are meaningful
  int group;                // FAP group 1..10 (mask_index[])
  int qp;                   // quantiser step (QP == IQP in visage)
  int i_max;                // default intra range, quantized units, symmetric (min = -max)
  int p_max;                // default inter range, quantized units, symmetric
  int twin;                 // left/right partner FAP number, 0 if none
};

// Table entry for FAP n (1..68). n outside 1..68 is a programming error.
const FapInfo& fap_info(int n);

// All 68 entries, index n-1.
const std::array<FapInfo, kNumFaps>& fap_table();

// FAP number for a name such as "open_jaw", or nullopt.
std::optional<int> fap_by_name(std::string_view name);

// First FAP number of group g (1..10) and one past its last: group g holds
// FAPs [fap_group_begin(g), fap_group_end(g)).
int fap_group_begin(int group);
int fap_group_end(int group);
inline int fap_group_size(int group) { return fap_group_end(group) - fap_group_begin(group); }

const char* to_string(FapuKind unit);

}  // namespace fba
