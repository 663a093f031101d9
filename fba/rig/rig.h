// The Rig: one representation of an animatable face for the CPU player and the
// glTF exporter. Built once per face (fba/mapping/build_rig.h), evaluated per frame without
// allocation.
//
// Evaluation (per mesh m, per vertex):
//     p = Σ_j w_j · M_j · (p0 + Σ_i k_i · D_i)
// morph first (sparse displacement fields D_i scaled by pose weights k_i), then
// linear-blend skinning with up to 4 joint weights w_j (Σ w_j = 1). This is
// exactly glTF 2.0 morph targets + skin:
//  - each DisplacementField is one morph target per mesh it touches (deltas in
//    model units; vertices it does not list have delta 0);
//  - joints form a node hierarchy, parent index < own index: `head` (root,
//    pivot FP 7.1), `jaw` (child of head, pivot on the line through 10.8
//    parallel to X), `eye_l`, `eye_r` (children of head, pivots at the eyeball
//    centres). The tongue and lower teeth are skinned to `jaw`.
//  - joint j's world matrix is M_j = M_parent · T(pivot_j + t_j) · R(q_j) · T(−pivot_j)
//    where (q_j, t_j) is the pose's local rotation and translation (neutral:
//    identity, 0). In glTF: node translation = pivot_j − pivot_parent + t_j
//    (root: pivot + t), rotation = q_j, inverse bind matrix = T(−pivot_j).
//
// Units: model units (the face's), radians. Frame: MPEG-4 neutral face (+X the
// face's left, +Y up, +Z front).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "fba/face/face.h"
#include "fba/standard/fap_table.h"
#include "fba/standard/fapu.h"
#include "fba/muscles/influence_zone.h"
#include "fba/rig/skin_binding.h"
#include "fba/rig/jaw.h"
#include "fba/muscles/linear_muscle.h"
#include "fba/face/mesh_topology.h"
#include "fba/muscles/muscle_table.h"
#include "fba/muscles/sphincter_muscle.h"
#include "fba/standard/status.h"

namespace fba {

// The sparse part of one displacement field on one mesh.
struct FieldPart {
  int mesh = 0;                          // index into Face::meshes / Rig::neutral
  std::vector<std::uint32_t> vertices;   // ascending, unique
  std::vector<glm::vec3> deltas;         // per listed vertex, model units per unit weight
};

enum class FieldKind : std::uint8_t {
  kMuscle,    // a Waters muscle (or half of an orbicularis oculi), delta = field at contraction k = 1
  kDeformer,  // a region deformer: raised-cosine falloff around an FP along one axis
};

struct DisplacementField {
  std::string name;  // "zygomaticus_major_l", "orbicularis_oculi_upper_l", "deform_2.2_z", ...
  FieldKind kind = FieldKind::kMuscle;
  int muscle = -1;   // index into muscle_table() for kMuscle, else -1
  std::vector<FieldPart> parts;  // one per mesh touched (skin first)
};

enum JointIndex : int { kJointHead = 0, kJointJaw = 1, kJointEyeL = 2, kJointEyeR = 3, kNumJoints = 4 };

struct Joint {
  const char* name;   // "head", "jaw", "eye_l", "eye_r"
  int parent = -1;    // joint index, -1 for the root (head)
  glm::vec3 pivot{0.0f};  // neutral (bind) pivot, model units
};

// Up to 4 joint influences of one vertex; weights sum to 1, unused slots have weight 0.
struct SkinInfluence {
  std::array<std::uint8_t, 4> joint{};  // JointIndex
  glm::vec4 weight{1.0f, 0.0f, 0.0f, 0.0f};
};

struct MeshSkin {
  // When `single_joint` >= 0 every vertex is bound with weight 1 to that joint
  // (eyes, teeth, hair) and `influences` is empty.
  int single_joint = kJointHead;
  std::vector<SkinInfluence> influences;  // per vertex when single_joint < 0
};

// One term of a calibrated FAP drive: field weight += gain · |v| (v in FAPU counts,
// the side of the drive's sign).
struct FapTerm {
  std::uint16_t field = 0;
  float gain = 0.0f;  // weight per FAPU count
};

enum class FapAction : std::uint8_t {
  kNone,          // the face cannot show this FAP (see FapDrive::note)
  kFields,        // weights of displacement fields (muscles, deformers)
  kJawOpen,       // FAP 3: jaw rotation about X, closed form so 2.1 drops v·MNS
  kJawTranslate,  // FAPs 14, 15: jaw translation along the FAP's axis
  kJointRotate,   // FAPs 23-26, 48-50: joint rotation, v·AU about the FAP's axis
  kJointTranslate,  // FAPs 27, 28: eyeball translation along Z
};

// How one FAP moves the rig on this face (filled by calibrate_fap_mapping).
struct FapDrive {
  FapAction action = FapAction::kNone;
  std::vector<FapTerm> positive;  // kFields: terms for v > 0
  std::vector<FapTerm> negative;  // kFields: terms for v < 0 (empty for unidirectional FAPs)
  int joint = -1;                 // joint actions
  glm::vec3 axis{0.0f};           // joint actions: unit axis (rotation axis or translation direction)
  float unit = 0.0f;              // joint actions: radians or model units per FAPU count
  std::string note;               // what drives it ("zygomaticus_major_l + deform_2.4_x"), or why not
};

// Translation FAPs whose fields overlap (one's drive moves another's FP),
// calibrated jointly (fba/mapping/fap_mapping.h): per frame, when two or more of a
// group's FAPs are non-zero, fap_to_pose solves for effective FAP values and
// corrector deformer weights that move each of their FPs by its own target.
constexpr int kMaxFapGroup = 32;   // FAPs per group
constexpr int kMaxGroupFps = 24;   // FPs per group (3 rows each: x, y, z)
constexpr int kMaxGroupRows = 3 * kMaxGroupFps;
struct FapGroup {
  int size = 0;                                    // FAPs (2..kMaxFapGroup)
  int num_fps = 0;                                 // distinct FPs of those FAPs
  float scale = 1.0f;                              // model units per row unit (a FAPU of the group)
  std::array<int, kMaxGroupFps> fp_mesh{}, fp_vertex{};  // where each FP slot is
  std::array<std::uint8_t, kMaxFapGroup> fap{};    // FAP numbers
  std::array<std::uint8_t, kMaxFapGroup> row{};    // row of each FAP's target: 3·fp slot + axis
  std::array<float, kMaxFapGroup> target{};        // row units per FAPU count (sign·FAPU/scale)
  std::array<float, kMaxFapGroup> forward{};       // row units along +Z of the FAP's FP per count of -v, for v < 0 only
                                                   // (lip corners drawn in move forward, fap_mapping.cpp kCornerForward)
  // fap_response[s][j][r]: displacement of row r (FP slot r/3, axis r%3; model
  // units / scale) per signed FAPU count of FAP fap[j] driven by side s (0: v > 0, 1: v < 0).
  std::array<std::array<std::array<float, kMaxGroupRows>, kMaxFapGroup>, 2> fap_response{};
  // The region deformer of FP slot c/3 along axis c%3 (-1: none), and its
  // response: displacement of row r (model units) per unit weight.
  std::array<int, kMaxGroupRows> corrector{};
  std::array<std::array<float, kMaxGroupRows>, kMaxGroupRows> corrector_response{};
};

// A muscle as built on this face (for drawing and for the evaluation harness).
struct MuscleInstance {
  int def = -1;           // index into muscle_table(variant)
  int field = -1;         // index into Rig::fields
  MuscleKind kind = MuscleKind::kLinear;
  SphincterHalf half = SphincterHalf::kWhole;  // orbicularis oculi: kUpper / kLower
  LinearMuscle linear;        // kLinear: AP, IP, RP, Rs, Rf, alpha
  SphincterMuscle sphincter;  // kSphincter: EP, axes, semi-axes
  std::vector<std::uint32_t> paper_zone;  // skin vertices passing the paper's conditions only
};

struct Rig {
  MeshPositions neutral;  // per mesh, copy of Face::meshes[m].positions
  int skin_mesh = -1;                           // index of the skin mesh
  std::vector<DisplacementField> fields;
  std::array<Joint, kNumJoints> joints{};
  std::vector<MeshSkin> skins;                  // per mesh
  std::array<FapDrive, kNumFaps> drives{};      // drives[n-1] for FAP n (1, 2 unused: kNone)
  std::vector<FapGroup> fap_groups;             // jointly calibrated FAPs (fap_mapping.cpp)
  Fapu fapu;
  MuscleVariant variant = MuscleVariant::kCorrected;
  // Jaw opening: 2.1 relative to the jaw pivot in the YZ plane (model units), and
  // 2.1's jaw skin weight (the rigid drop is divided by it so 2.1 drops v·MNS).
  glm::vec2 jaw_chin_yz{0.0f};
  float jaw_chin_weight = 1.0f;
  // What the build found (read-only, for drawing and checks):
  std::vector<MuscleInstance> muscles;  // one per muscle field (oculi: two halves each)
  MeshTopology skin_topology;
  std::vector<std::vector<glm::uvec3>> triangles;  // per mesh, copy of Face::meshes[m].triangles (fold limiter, checks)
  FaceRegions regions;                  // labels of the skin vertices, opening loops
  JawDetection jaw;
  std::vector<int> fp_vertex;           // per fp_dense_index: vertex of the FP on its mesh, -1
  std::vector<int> fp_mesh;             // per fp_dense_index: mesh of that vertex, -1
  // Per mesh, how it takes the skin's motion (fba/rig/skin_binding.h): a mesh that
  // follows the skin (kOther + Attachment::kSkin) its nearest skin vertex per
  // vertex; a mesh that moves with the head (kOther + kHead) and comes within
  // 0.5 MNS0 of the lips (a mouth bag) a weighted share of the lips' motion near
  // them; empty for other meshes.
  std::vector<SkinBinding> skin_bindings;
  std::vector<std::string> notes;  // what the build decided (closed mouth, estimated 7.1, ...)

  // Index of a field by name, or -1.
  int find_field(const std::string& name) const;
  std::size_t num_vertices(int mesh) const { return neutral[mesh].size(); }
};

// The per-frame state of a rig: a weight per field and a local transform per joint.
struct JointPose {
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // local rotation about the pivot (w, x, y, z)
  glm::vec3 translation{0.0f};                 // local translation, model units
};

struct Pose {
  std::vector<float> weights;              // per Rig::fields; 0 = neutral
  std::array<JointPose, kNumJoints> joints{};
};

// A neutral pose sized for the rig.
Pose make_pose(const Rig& rig);
// Sets every weight to 0 and every joint to identity (no allocation).
void reset_pose(Pose* pose);

// Positions of every mesh (MeshPositions, fba/face/face.h), sized like
// Rig::neutral (make_positions allocates once).
MeshPositions make_positions(const Rig& rig);

struct RigOptions {
  MuscleVariant variant = MuscleVariant::kCorrected;
  bool deformers = true;  // region deformers where no muscle serves (off: muscles/joints only)
};

// Appends a field (its first part on the skin mesh) to the rig, copying the
// skin deltas, weighted, to the meshes bound to the skin (Rig::skin_bindings).
// Returns its index.
int add_field(Rig* rig, DisplacementField field);

// World skinning matrices M_j of a pose (see the header comment).
std::array<glm::mat4, kNumJoints> joint_matrices(const Rig& rig, const Pose& pose);

// Evaluates the rig: out must come from make_positions(rig) (sizes are checked
// by assert only). No allocation. Cost: O(total vertices + influenced vertices).
void evaluate(const Rig& rig, const Pose& pose, MeshPositions* out);

// The two halves of evaluate, for a caller that needs the morphed positions
// too (the face on a body, fba/body/body_face_rig.h): morph() writes
// p0 + Σ k_i D_i (the pose's weights; its joints are not read) into out (from
// make_positions); skin_morphed() then applies the pose's joints to such
// positions in place. morph + skin_morphed equals evaluate bit for bit.
// No allocation.
void morph(const Rig& rig, const Pose& pose, MeshPositions* out);
void skin_morphed(const Rig& rig, const Pose& pose, MeshPositions* positions);

}  // namespace fba
