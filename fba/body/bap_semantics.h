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
//          rotations/translations on its swapped world axes, 1/300 m per unit.
//          vreng's fixed +-90 degree arm frames belong to its own model and are
//          not applied (the axes are given in the H-Anim frame).
// Units: 1e-5 rad for all three; vreng's own "3.2" text files use
// value/555 degrees (kVrengV32RadiansPerUnit), chosen by the caller.
// Extension BAPs 187-296 have no generic meaning (body-definition specific):
// kind kNone in every convention.
//
// Based on: shared/spec/mpeg4-bap.md §1.2 (master table: joint, visage axis,
// Greta axis), §3.1-§3.4 (composition orders, units, vreng's renderer table).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "fba/standard/fap_frame.h"  // kNumBaps, BapFrame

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

// Default units of a convention (vreng: 1/300 m per translation unit).
BapUnits default_bap_units(BapConvention c);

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
