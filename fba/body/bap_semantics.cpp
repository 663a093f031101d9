// Based on: shared/spec/mpeg4-bap.md §1.2 master table (BAP, name, joint,
// visage axis code, Greta axis slot; generated from the table: codes +-1/2/3 =
// rotation about +-X/Y/Z, 4/5/6 = translation along X/Y/Z; visage's BAP 99
// joint "vt_10" is read as H-Anim "vt10"), §3.1 (visage order: increasing BAP
// number), §3.2 (Greta: Rz * Ry * Rx), §3.3 (vreng renderer table and units).
#include "fba/body/bap_semantics.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "fba/body/hanim.h"

namespace fba {
namespace {

struct BapRow {
  int n;
  const char* name;
  const char* joint;
  int visage;  // axis code
  int greta;
};

const BapRow kRows[kNumBapsV31] = {
    {1, "sacroiliac_tilt", "sacroiliac", -1, 1},
    {2, "sacroiliac_torsion", "sacroiliac", 2, 2},
    {3, "sacroiliac_roll", "sacroiliac", 3, 3},
    {4, "l_hip_flexion", "l_hip", -1, 1},
    {5, "r_hip_flexion", "r_hip", -1, 1},
    {6, "l_hip_abduct", "l_hip", 3, 3},
    {7, "r_hip_abduct", "r_hip", 3, 3},
    {8, "l_hip_twisting", "l_hip", -2, 2},
    {9, "r_hip_twisting", "r_hip", -2, 2},
    {10, "l_knee_flexion", "l_knee", -1, 1},
    {11, "r_knee_flexion", "r_knee", -1, 1},
    {12, "l_knee_twisting", "l_knee", -2, 2},
    {13, "r_knee_twisting", "r_knee", -2, 2},
    {14, "l_ankle_flexion", "l_ankle", -1, 1},
    {15, "r_ankle_flexion", "r_ankle", -1, 1},
    {16, "l_ankle_twisting", "l_ankle", -2, 2},
    {17, "r_ankle_twisting", "r_ankle", -2, 2},
    {18, "l_subtalar_flexion", "l_subtalar", 3, 3},
    {19, "r_subtalar_flexion", "r_subtalar", 3, 3},
    {20, "l_midtarsal_twisting", "l_midtarsal", 3, 3},
    {21, "r_midtarsal_twisting", "r_midtarsal", 3, 3},
    {22, "l_metatarsal_flexion", "l_metatarsal", -1, 1},
    {23, "r_metatarsal_flexion", "r_metatarsal", -1, 1},
    {24, "l_sternoclavicular_abduct", "l_sternoclavicular", 3, 3},
    {25, "r_sternoclavicular_abduct", "r_sternoclavicular", 3, 3},
    {26, "l_sternoclavicular_rotate", "l_sternoclavicular", 2, 2},
    {27, "r_sternoclavicular_rotate", "r_sternoclavicular", 2, 2},
    {28, "l_acromioclavicular_abduct", "l_acromioclavicular", 3, 3},
    {29, "r_acromioclavicular_abduct", "r_acromioclavicular", 3, 3},
    {30, "l_acromioclavicular_rotate", "l_acromioclavicular", 2, 2},
    {31, "r_acromioclavicular_rotate", "r_acromioclavicular", 2, 2},
    {32, "l_shoulder_flexion", "l_shoulder", -1, 1},
    {33, "r_shoulder_flexion", "r_shoulder", -1, 1},
    {34, "l_shoulder_abduct", "l_shoulder", 3, 3},
    {35, "r_shoulder_abduct", "r_shoulder", 3, 3},
    {36, "l_shoulder_twisting", "l_shoulder", -2, 2},
    {37, "r_shoulder_twisting", "r_shoulder", -2, 2},
    {38, "l_elbow_flexion", "l_elbow", -1, 1},
    {39, "r_elbow_flexion", "r_elbow", -1, 1},
    {40, "l_elbow_twisting", "l_elbow", -2, 2},
    {41, "r_elbow_twisting", "r_elbow", -2, 2},
    {42, "l_wrist_flexion", "l_wrist", -3, 3},
    {43, "r_wrist_flexion", "r_wrist", -3, 3},
    {44, "l_wrist_pivot", "l_wrist", -1, 1},
    {45, "r_wrist_pivot", "r_wrist", -1, 1},
    {46, "l_wrist_twisting", "l_wrist", -2, 2},
    {47, "r_wrist_twisting", "r_wrist", -2, 2},
    {48, "skullbase_roll", "skullbase", 3, 3},
    {49, "skullbase_torsion", "skullbase", 2, 2},
    {50, "skullbase_tilt", "skullbase", -1, 1},
    {51, "vc1_roll", "vc1", 3, 3},
    {52, "vc1_torsion", "vc1", 2, 2},
    {53, "vc1_tilt", "vc1", -1, 1},
    {54, "vc2_roll", "vc2", 3, 3},
    {55, "vc2_torsion", "vc2", 2, 2},
    {56, "vc2_tilt", "vc2", -1, 1},
    {57, "vc3_roll", "vc3", 3, 3},
    {58, "vc3_torsion", "vc3", 2, 2},
    {59, "vc3_tilt", "vc3", -1, 1},
    {60, "vc4_roll", "vc4", 3, 3},
    {61, "vc4_torsion", "vc4", 2, 2},
    {62, "vc4_tilt", "vc4", -1, 1},
    {63, "vc5_roll", "vc5", 3, 3},
    {64, "vc5_torsion", "vc5", 2, 2},
    {65, "vc5_tilt", "vc5", -1, 1},
    {66, "vc6_roll", "vc6", 3, 3},
    {67, "vc6_torsion", "vc6", 2, 2},
    {68, "vc6_tilt", "vc6", -1, 1},
    {69, "vc7_roll", "vc7", 3, 3},
    {70, "vc7_torsion", "vc7", 2, 2},
    {71, "vc7_tilt", "vc7", -1, 1},
    {72, "vt1_roll", "vt1", 3, 3},
    {73, "vt1_torsion", "vt1", 2, 2},
    {74, "vt1_tilt", "vt1", -1, 1},
    {75, "vt2_roll", "vt2", 3, 3},
    {76, "vt2_torsion", "vt2", 2, 2},
    {77, "vt2_tilt", "vt2", -1, 1},
    {78, "vt3_roll", "vt3", 3, 3},
    {79, "vt3_torsion", "vt3", 2, 2},
    {80, "vt3_tilt", "vt3", -1, 1},
    {81, "vt4_roll", "vt4", 3, 3},
    {82, "vt4_torsion", "vt4", 2, 2},
    {83, "vt4_tilt", "vt4", -1, 1},
    {84, "vt5_roll", "vt5", 3, 3},
    {85, "vt5_torsion", "vt5", 2, 2},
    {86, "vt5_tilt", "vt5", -1, 1},
    {87, "vt6_roll", "vt6", 3, 3},
    {88, "vt6_torsion", "vt6", 2, 2},
    {89, "vt6_tilt", "vt6", -1, 1},
    {90, "vt7_roll", "vt7", 3, 3},
    {91, "vt7_torsion", "vt7", 2, 2},
    {92, "vt7_tilt", "vt7", -1, 1},
    {93, "vt8_roll", "vt8", 3, 3},
    {94, "vt8_torsion", "vt8", 2, 2},
    {95, "vt8_tilt", "vt8", -1, 1},
    {96, "vt9_roll", "vt9", 3, 3},
    {97, "vt9_torsion", "vt9", 2, 2},
    {98, "vt9_tilt", "vt9", -1, 1},
    {99, "vt_10_roll", "vt10", 3, 3},
    {100, "vt10_torsion", "vt10", 2, 2},
    {101, "vt10_tilt", "vt10", -1, 1},
    {102, "vt11_roll", "vt11", 3, 3},
    {103, "vt11_torsion", "vt11", 2, 2},
    {104, "vt11_tilt", "vt11", -1, 1},
    {105, "vt12_roll", "vt12", 3, 3},
    {106, "vt12_torsion", "vt12", 2, 2},
    {107, "vt12_tilt", "vt12", -1, 1},
    {108, "vl1_roll", "vl1", 3, 3},
    {109, "vl1_torsion", "vl1", 2, 2},
    {110, "vl1_tilt", "vl1", -1, 1},
    {111, "vl2_roll", "vl2", 3, 3},
    {112, "vl2_torsion", "vl2", 2, 2},
    {113, "vl2_tilt", "vl2", -1, 1},
    {114, "vl3_roll", "vl3", 3, 3},
    {115, "vl3_torsion", "vl3", 2, 2},
    {116, "vl3_tilt", "vl3", -1, 1},
    {117, "vl4_roll", "vl4", 3, 3},
    {118, "vl4_torsion", "vl4", 2, 2},
    {119, "vl4_tilt", "vl4", -1, 1},
    {120, "vl5_roll", "vl5", 3, 3},
    {121, "vl5_torsion", "vl5", 2, 2},
    {122, "vl5_tilt", "vl5", -1, 1},
    {123, "l_pinky0_flexion", "l_pinky0", -1, 3},
    {124, "r_pinky0_flexion", "r_pinky0", -1, 3},
    {125, "l_pinky1_flexion", "l_pinky1", -1, 3},
    {126, "r_pinky1_flexion", "r_pinky1", -1, 3},
    {127, "l_pinky1_pivot", "l_pinky1", 3, 1},
    {128, "r_pinky1_pivot", "r_pinky1", 3, 1},
    {129, "l_pinky1_twisting", "l_pinky1", -2, 2},
    {130, "r_pinky1_twisting", "r_pinky1", -2, 2},
    {131, "l_pinky2_flexion", "l_pinky2", -1, 3},
    {132, "r_pinky2_flexion", "r_pinky2", -1, 3},
    {133, "l_pinky3_flexion", "l_pinky3", -1, 3},
    {134, "r_pinky3_flexion", "r_pinky3", -1, 3},
    {135, "l_ring0_flexion", "l_ring0", -1, 3},
    {136, "r_ring0_flexion", "r_ring0", -1, 3},
    {137, "l_ring1_flexion", "l_ring1", -1, 3},
    {138, "r_ring1_flexion", "r_ring1", -1, 3},
    {139, "l_ring1_pivot", "l_ring1", 3, 1},
    {140, "r_ring1_pivot", "r_ring1", 3, 1},
    {141, "l_ring1_twisting", "l_ring1", -2, 2},
    {142, "r_ring1_twisting", "r_ring1", -2, 2},
    {143, "l_ring2_flexion", "l_ring2", -1, 3},
    {144, "r_ring2_flexion", "r_ring2", -1, 3},
    {145, "l_ring3_flexion", "l_ring3", -1, 3},
    {146, "r_ring3_flexion", "r_ring3", -1, 3},
    {147, "l_middle0_flexion", "l_middle0", -1, 3},
    {148, "r_middle0_flexion", "r_middle0", -1, 3},
    {149, "l_middle1_flexion", "l_middle1", -1, 3},
    {150, "r_middle1_flexion", "r_middle1", -1, 3},
    {151, "l_middle1_pivot", "l_middle1", 3, 1},
    {152, "r_middle1_pivot", "r_middle1", 3, 1},
    {153, "l_middle1_twisting", "l_middle1", -2, 2},
    {154, "r_middle1_twisting", "r_middle1", -2, 2},
    {155, "l_middle2_flexion", "l_middle2", -1, 3},
    {156, "r_middle2_flexion", "r_middle2", -1, 3},
    {157, "l_middle3_flexion", "l_middle3", -1, 3},
    {158, "r_middle3_flexion", "r_middle3", -1, 3},
    {159, "l_index0_flexion", "l_index0", -1, 3},
    {160, "r_index0_flexion", "r_index0", -1, 3},
    {161, "l_index1_flexion", "l_index1", -1, 3},
    {162, "r_index1_flexion", "r_index1", -1, 3},
    {163, "l_index1_pivot", "l_index1", 3, 1},
    {164, "r_index1_pivot", "r_index1", 3, 1},
    {165, "l_index1_twisting", "l_index1", -2, 2},
    {166, "r_index1_twisting", "r_index1", -2, 2},
    {167, "l_index2_flexion", "l_index2", -1, 3},
    {168, "r_index2_flexion", "r_index2", -1, 3},
    {169, "l_index3_flexion", "l_index3", -1, 3},
    {170, "r_index3_flexion", "r_index3", -1, 3},
    {171, "l_thumb1_flexion", "l_thumb1", -1, 1},
    {172, "r_thumb1_flexion", "r_thumb1", -1, 1},
    {173, "l_thumb1_pivot", "l_thumb1", 3, 2},
    {174, "r_thumb1_pivot", "r_thumb1", 3, 2},
    {175, "l_thumb1_twisting", "l_thumb1", -2, 3},
    {176, "r_thumb1_twisting", "r_thumb1", -2, 3},
    {177, "l_thumb2_flexion", "l_thumb2", -1, 1},
    {178, "r_thumb2_flexion", "r_thumb2", -1, 1},
    {179, "l_thumb3_flexion", "l_thumb3", -1, 1},
    {180, "r_thumb3_flexion", "r_thumb3", -1, 1},
    {181, "HumanoidRoot_tr_vertical", "HumanoidRoot", 5, 5},
    {182, "HumanoidRoot_tr_lateral", "HumanoidRoot", 4, 4},
    {183, "HumanoidRoot_tr_frontal", "HumanoidRoot", 6, 6},
    {184, "HumanoidRoot_rt_body_turn", "HumanoidRoot", 2, 2},
    {185, "HumanoidRoot_rt_body_roll", "HumanoidRoot", 3, 3},
    {186, "HumanoidRoot_rt_body_tilt", "HumanoidRoot", 1, 1},
};

// vreng's renderer (spec §3.3): joint by joint, in its glRotate order (the
// matrix product order), the BAPs it draws with their axis code.
struct VrengEntry {
  int n;
  int code;
};
const VrengEntry kVreng[] = {
    // sacroiliac (vreng's pelvis block), vt5 (chest), vc4 (lower neck), vc1 (head)
    {1, 1}, {3, -3}, {2, 2},
    {86, 1}, {84, -3}, {85, 2},
    {62, 1}, {60, -3}, {61, 2},
    {53, 1}, {51, -3}, {52, 2},
    // left arm: shoulder, elbow, wrist
    {34, 3}, {32, -1}, {36, -2},
    {38, -1}, {40, 2},
    {42, -3}, {44, 1}, {46, 2},
    // right arm
    {35, 3}, {33, -1}, {37, -2},
    {39, -1}, {41, -2},
    {43, 3}, {45, -1}, {47, 2},
    // first-knuckle finger flexions (vreng turns whole fingers at the wrist; here at their own joint)
    {171, 3}, {161, 3}, {149, 3}, {137, 3}, {125, 3},
    {172, -3}, {162, -3}, {150, -3}, {138, -3}, {126, -3},
    // hips, knees, ankles (same signs both sides)
    {4, 1}, {6, -3}, {8, 2}, {5, 1}, {7, -3}, {9, 2},
    {10, 1}, {12, 2}, {11, 1}, {13, 2},
    {14, 1}, {16, 2}, {15, 1}, {17, 2},
    // root: turn about the vertical, "roll" about world X, "tilt" about vreng's Y = H-Anim -Z;
    // translations: 181 vertical, 182 along vreng's Y (= -Z), 183 along vreng's X (= +X)
    {184, 2}, {185, 1}, {186, -3},
    {181, 5}, {182, -6}, {183, 4},
};

glm::vec3 axis_of(int code) {
  const int a = code < 0 ? -code : code;
  const float s = code < 0 ? -1.0f : 1.0f;
  const int i = (a - 1) % 3;  // 1,4 -> X; 2,5 -> Y; 3,6 -> Z
  glm::vec3 v(0.0f);
  v[i] = s;
  return v;
}

BapDof dof_of(const char* joint, int code) {
  BapDof d;
  if (code == 0) return d;
  const int a = code < 0 ? -code : code;
  d.kind = a >= 4 ? BapDofKind::kTranslation : BapDofKind::kRotation;
  d.joint = find_hanim_joint(joint);
  d.axis = axis_of(code);
  return d;
}

int vreng_index(int n) {
  for (std::size_t i = 0; i < sizeof kVreng / sizeof kVreng[0]; ++i)
    if (kVreng[i].n == n) return static_cast<int>(i);
  return -1;
}

}  // namespace

const char* to_string(BapConvention c) {
  switch (c) {
    case BapConvention::kVisage: return "visage";
    case BapConvention::kGreta: return "greta";
    case BapConvention::kVreng: return "vreng";
  }
  return "?";
}

std::optional<BapConvention> parse_bap_convention(std::string_view text) {
  if (text == "visage") return BapConvention::kVisage;
  if (text == "greta") return BapConvention::kGreta;
  if (text == "vreng") return BapConvention::kVreng;
  return std::nullopt;
}

const char* to_string(BapDialect d) { return d == BapDialect::kVreng ? "vreng" : "mpeg4"; }

std::optional<BapDialect> parse_bap_dialect(std::string_view text) {
  if (text == "mpeg4") return BapDialect::kMpeg4;
  if (text == "vreng") return BapDialect::kVreng;
  return std::nullopt;
}

BapDialect bap_dialect_of_layout(std::string_view version, int mask_flags) {
  // Spec §4.1: every vreng 3.2 file has 186 flags; §1.1: the 3.2 decodes and
  // visage write 296. A 3.1 file says nothing about its producer.
  return version == "3.2" && mask_flags == kNumBapsV31 ? BapDialect::kVreng : BapDialect::kMpeg4;
}

BapUnits bap_units(BapDialect d, std::string_view version) {
  BapUnits u;
  if (d == BapDialect::kVreng) {
    u.radians_per_unit = version == "3.1" ? kVrengV31RadiansPerUnit : kVrengV32RadiansPerUnit;
    u.metres_per_unit = kVrengMetresPerUnit;
  }
  return u;
}

std::string describe_bap_units(BapDialect d, std::string_view version) {
  if (d == BapDialect::kMpeg4) return "mpeg4 (rotations 1e-5 rad, translations 1 mm)";
  return std::string("vreng ") + (version == "3.1" ? "3.1 (rotations value/1745 deg" : "3.2 (rotations value/555 deg") +
         ", translations value/300 m)";
}

Status to_mpeg4_units(const BapFrame& in, const BapUnits& from, BapFrame* out) {
  *out = in;
  const BapUnits to;
  for (int n = 1; n <= kNumBaps; ++n) {
    const auto i = static_cast<std::size_t>(n - 1);
    if (!in.mask[i]) continue;
    const bool translation = bap_dof(n, BapConvention::kVisage).kind == BapDofKind::kTranslation;
    const double ratio = translation ? from.metres_per_unit / to.metres_per_unit : from.radians_per_unit / to.radians_per_unit;
    const double v = std::round(in.value[i] * ratio);  // std::round: half away from zero
    if (!(std::abs(v) <= 2147483647.0))
      return Status::error(Errc::kOutOfRange, "BAP " + std::to_string(n) + " value " + std::to_string(in.value[i]) +
                                                  " does not fit 32 bits in 1e-5 rad / 1 mm");
    out->value[i] = static_cast<std::int32_t>(v);
  }
  return Status::success();
}

BapDof bap_dof(int n, BapConvention c) {
  if (n < 1 || n > kNumBapsV31) return {};
  const BapRow& r = kRows[n - 1];
  switch (c) {
    case BapConvention::kVisage: return dof_of(r.joint, r.visage);
    case BapConvention::kGreta: return dof_of(r.joint, r.greta);
    case BapConvention::kVreng: {
      const int i = vreng_index(n);
      return i < 0 ? BapDof{} : dof_of(r.joint, kVreng[i].code);
    }
  }
  return {};
}

std::string bap_name(int n) {
  if (n >= 1 && n <= kNumBapsV31) return kRows[n - 1].name;
  return "extensionBap" + std::to_string(n);
}

JointBaps joint_rotation_baps(int joint, BapConvention c) {
  JointBaps out;
  auto add = [&](int n) {
    const BapDof d = bap_dof(n, c);
    if (d.kind == BapDofKind::kRotation && d.joint == joint && out.count < kMaxBapsPerJoint)
      out.baps[static_cast<std::size_t>(out.count++)] = n;
  };
  if (c == BapConvention::kVreng) {
    for (const auto& e : kVreng) add(e.n);
    return out;
  }
  for (int n = 1; n <= kNumBapsV31; ++n) add(n);  // increasing number (visage)
  if (c == BapConvention::kGreta) {
    // Rz * Ry * Rx: the Z-axis BAP leftmost, the X-axis one rightmost (acts first).
    auto key = [&](int n) {
      const glm::vec3 a = bap_dof(n, c).axis;
      return a.z != 0.0f ? 0 : a.y != 0.0f ? 1 : 2;
    };
    std::stable_sort(out.baps.begin(), out.baps.begin() + out.count,
                     [&](int a, int b) { return key(a) < key(b); });
  }
  return out;
}

void apply_bap_frame(const BapFrame& frame, BapValues* values) {
  for (int i = 0; i < kNumBaps; ++i)
    if (frame.mask[static_cast<std::size_t>(i)]) (*values)[static_cast<std::size_t>(i)] = frame.value[static_cast<std::size_t>(i)];
}

glm::quat joint_rotation(int joint, const BapValues& values, BapConvention c, const BapUnits& units) {
  const JointBaps jb = joint_rotation_baps(joint, c);
  glm::quat q(1.0f, 0.0f, 0.0f, 0.0f);
  for (int i = 0; i < jb.count; ++i) {
    const int n = jb.baps[static_cast<std::size_t>(i)];
    const double angle = values[static_cast<std::size_t>(n - 1)] * units.radians_per_unit;
    q = q * glm::angleAxis(static_cast<float>(angle), bap_dof(n, c).axis);
  }
  return q;
}

}  // namespace fba
