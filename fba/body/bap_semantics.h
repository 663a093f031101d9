// What a decoded BAP value means: which H-Anim joint it turns, about which
// axis, by how much, and in which order the BAPs of one joint compose.
//
// Every rotation BAP turns its joint about a signed unit axis of the joint's
// neutral frame (aligned with the body frame of fba/body/hanim.h in the
// neutral posture, carried along by all ancestor rotations), right-hand rule,
// by value * units.radians_per_unit. BAPs 181-183 translate HumanoidRoot along
// a body axis by value * units.metres_per_unit. Values are absolute (0 = the
// neutral posture); a BAP a frame does not carry keeps its last value
// (apply_bap_frame).
//
// The normative ISO table is not available and the public players disagree
// (spec §1.2, §3.4, §7), so the axes are a named convention:
//   visage (default): visage|SDK's BAPRotationAxis, composed in increasing BAP
//          number: local R = R(lowest) * ... * R(highest). The default because
//          visage is the encoder of the only binary body streams (EMMA), so
//          those streams were authored against it.
//   greta: Greta's JointType slots (+X/+Y/+Z), composed Rz * Ry * Rx.
//   vreng: vreng's renderer (Body::render): only the BAPs it draws (the others
//          have kind kNone), its per-side sign flips, its order; root
//          rotations/translations on its swapped world axes.
//          vreng's fixed +-90 degree arm frames belong to its own model and are
//          not applied (the axes are given in the H-Anim frame).
// A convention says only axes and order. The unit of the values is the
// file's dialect (BapDialect), a separate choice:
//   mpeg4 (default): 1e-5 rad per unit, HumanoidRoot translations 1 mm per
//          unit (visage, Greta, the EMMA streams, the project's reference
//          decodes; every .fba stream).
//   vreng: the values as VREng reads its own files: "3.2" files value/555
//          degrees (about pi * 1e-5 rad), "3.1" files value/1745 degrees
//          (about 1e-5 rad), translations value/300 m in both.
// A "3.2" .bap whose mask lines have 186 flags is VREng's (no other producer
// writes 3.2 with 186 flags: visage and the reference decodes write 296), so
// bap_dialect_of_layout() recognises it; 3.1 files look the same from either
// producer and are read as mpeg4 unless told otherwise.
// Extension BAPs 187-296 have no generic meaning (body-definition specific):
// kind kNone in every convention; a body may give them one
// (Body::extension_baps, applied by fba/body/body_rig.h).
//
// Based on: shared/spec/mpeg4-bap.md §1.2 (master table: joint, visage axis,
// Greta axis), §3.1-§3.4 (composition orders, units, vreng's renderer table),
// §4.1 (all 14 vreng files have 186 flags, the five 3.2 ones authored for
// value/555 deg), §7 item 4.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "fba/standard/fap_frame.h"  // kNumBaps, BapFrame
#include "fba/standard/status.h"

namespace fba {

enum class BapConvention : std::uint8_t { kVisage, kGreta, kVreng };

const char* to_string(BapConvention c);
std::optional<BapConvention> parse_bap_convention(std::string_view text);  // "visage", "greta", "vreng"

enum class BapDofKind : std::uint8_t { kNone, kRotation, kTranslation };

struct BapDof {
  BapDofKind kind = BapDofKind::kNone;
  int joint = -1;          // H-Anim joint index (fba/body/hanim.h); -1 for kNone
  glm::vec3 axis{0.0f};    // unit, joint's neutral frame: rotation axis or translation direction
};

struct BapUnits {
  double radians_per_unit = 1e-5;
  double metres_per_unit = 1e-3;  // HumanoidRoot translations (1 mm: visage, Greta)
};
constexpr double kVrengV32RadiansPerUnit = 3.14159265358979323846 / 180.0 / 555.0;
constexpr double kVrengV31RadiansPerUnit = 3.14159265358979323846 / 180.0 / 1745.0;
constexpr double kVrengMetresPerUnit = 1.0 / 300.0;

enum class BapDialect : std::uint8_t { kMpeg4, kVreng };

const char* to_string(BapDialect d);                                // "mpeg4", "vreng"
std::optional<BapDialect> parse_bap_dialect(std::string_view text);  // "mpeg4", "vreng"

// The dialect a .bap text file's own layout tells (version as written, mask
// flags per line as read, 0 when unknown): kVreng for a "3.2" header over
// 186-flag mask lines, kMpeg4 otherwise.
BapDialect bap_dialect_of_layout(std::string_view version, int mask_flags);

// Units of the values of a file of dialect d and header version (for .fba
// streams and unknown versions: pass "3.2").
BapUnits bap_units(BapDialect d, std::string_view version);
// One line for messages and `info`, e.g. "vreng 3.2 (rotations value/555 deg,
// translations value/300 m)".
std::string describe_bap_units(BapDialect d, std::string_view version);

// Rewrites the masked values of `in`, given in `from` units, in the mpeg4
// units (1e-5 rad, 1 mm), rounded half away from zero: translations 181-183 by
// the metre ratio, every other BAP (rotations, extension BAPs) by the radian
// ratio. Errors: kOutOfRange naming the BAP when a value leaves 32 bits.
Status to_mpeg4_units(const BapFrame& in, const BapUnits& from, BapFrame* out);

// BAP n (1..296) under convention c.
BapDof bap_dof(int n, BapConvention c);
// visage's name of BAP n (1..186), e.g. "l_shoulder_flexion"; "extensionBapN" above.
std::string bap_name(int n);

constexpr int kMaxBapsPerJoint = 6;  // HumanoidRoot: 3 translations + 3 rotations
struct JointBaps {
  int count = 0;
  std::array<int, kMaxBapsPerJoint> baps{};  // composition order: R = R(baps[0]) * R(baps[1]) * ...
};
// The rotation BAPs of H-Anim joint `joint` in composition order (c's order).
JointBaps joint_rotation_baps(int joint, BapConvention c);

// Complete BAP values of one output frame (value[n-1], BAP units).
using BapValues = std::array<std::int32_t, kNumBaps>;

// Copies the BAPs the frame carries into *values; the others keep their value.
void apply_bap_frame(const BapFrame& frame, BapValues* values);

// Local rotation of H-Anim joint `joint` from its own BAPs alone.
glm::quat joint_rotation(int joint, const BapValues& values, BapConvention c, const BapUnits& units);

}  // namespace fba
