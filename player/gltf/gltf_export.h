// glTF 2.0 animation export: a face, its rig and a FAP animation as a standard
// glTF file that other tools play (Blender, three.js, any glTF viewer).
//
// What is written (skinned export, the default):
//   - one node + mesh + primitive per fba::Mesh (no node transform): POSITION
//     (neutral, model units), NORMAL, TEXCOORD_0 (when the mesh has UVs),
//     indices, a material (base colour factor, base colour texture embedded as
//     PNG, metallic 0, roughness 0.8; double-sided only for kOther meshes);
//   - morph targets: every rig DisplacementField with a part on the mesh, in
//     Rig::fields order, as one or two targets whose weights stay in [0, 1] at
//     every key: "<field>" = the field's deltas × s+ when the field takes
//     positive weights in the animation, "<field>_neg" = its deltas × −s− when
//     it takes negative ones (a rig without animation: the signs it takes with
//     any single FAP at ±its default range, fba/eval/fap_fidelity.h
//     fap_default_range; a field the animation never moves: one target). s+
//     (s−) is the largest weight of that sign in the animation and over the
//     default ranges (fold limiting only lowers them), 1 if none. So target
//     weight 1 means "this field as far as the FAPs' default ranges (or the
//     stream, if further) take it". POSITION deltas in model units per unit
//     weight; a sparse accessor
//     (no bufferView, so unlisted vertices are 0) when that is smaller than a
//     dense one. Names in mesh.extras.targetNames, and per target in
//     mesh.extras.mpeg4.targets [{"field": name, "scale": s}] (field weight =
//     s × target weight; s < 0 for "_neg"); mesh.weights all 0;
//   - one skin with the joints `head`, `jaw`, `eye_l`, `eye_r` (Rig::joints
//     order; head the root and skeleton, the others its children), each node's
//     extras.mpeg4 naming the feature point it pivots on; node translation =
//     pivot − parent pivot (root: pivot), inverse bind matrix T(−pivot), so
//     glTF's joint matrix equals fba::joint_matrices() (fba/rig/rig.h). Every
//     vertex has JOINTS_0/WEIGHTS_0 (rigid meshes: weight 1 on their joint);
//   - one animation named after the stream: key k at k / frame_rate seconds,
//     LINEAR samplers: each mesh node's morph weights = Pose::weights, each
//     joint's translation (pivot − parent pivot + t) and rotation (q) — joint
//     channels only for joints that move. Target weights: max(0, w / s) of
//     the pose's field weight w (exact: at a key only one of a field's two
//     targets is non-zero, and interpolating them interpolates w).
//   - the face's roles and feature points in extras.mpeg4 as player/io/gltf_face.h
//     writes them, so the exported file loads back as a face.
// Baked export (options.baked): no skin, no rig targets; every key k becomes
// one morph target per mesh holding evaluate()'s positions at key k minus the
// neutral ones (named "frame_00012"), and the animation sets target k's weight
// to 1 at key k (LINEAR, so in-between times blend two neighbouring frames).
// For tools without skinning; the file grows with keys × vertices.
//
// The player evaluates p = skin(p0 + Σ w_i D_i) (fba/rig/rig.h); a glTF viewer
// applying morph targets then the skin computes the same positions at every key
// time (tests/test_gltf_export.cpp checks this independently, max error
// < 1e-4 ES0). Between keys glTF interpolates weights and translations
// linearly and rotations by slerp.
//
// Based on: the glTF 2.0 specification (§3.6 accessors and sparse accessors,
// §3.7.2 morph targets, §3.7.3 skins, §3.11 animations, GLB container).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fba/mapping/animate.h"
#include "fba/face/face.h"
#include "fba/standard/fap_values.h"
#include "fba/rig/rig.h"
#include "fba/standard/status.h"

namespace fba::player {

// The animation to export: rig poses at uniformly spaced key times.
struct ExportAnimation {
  std::string name = "animation";  // glTF animation name (the stream's name)
  double frame_rate = 25.0;        // keys per second, finite and > 0
  std::vector<fba::Pose> poses;    // key k at k / frame_rate seconds; weights sized like Rig::fields
};

struct ExportOptions {
  bool binary = true;  // .glb; false: .gltf JSON with the buffer as a data: URI
  bool baked = false;  // per-key morph targets, no skin (needs an animation)
  std::string generator = "fba";
  // The export fails (kInvalidArgument, nothing written) when the buffer would
  // exceed this many bytes (a long baked export); GLB itself caps at 4 GiB.
  std::size_t max_bytes = std::size_t{1} << 30;
};

// Builds the glTF file in memory. `animation` may be null (the rigged face
// only). `rig` must have been built from `face` (same meshes and vertex counts).
// Errors: kInvalidArgument (rig and face disagree, a pose with the wrong number
// of weights, no keys or a bad frame rate, baked without animation, output over
// max_bytes), kInvalidMesh (a triangle indexing past its mesh, non-finite
// positions), kIoError (PNG encoding failed, tinygltf could not serialise).
// `morph_targets` (optional) gets the number of morph targets written (all meshes).
Status export_gltf(const fba::Face& face, const fba::Rig& rig, const ExportAnimation* animation,
                   const ExportOptions& options, std::vector<std::uint8_t>* out, std::size_t* morph_targets = nullptr);

// export_gltf() written atomically to `path` (temp file + rename: nothing
// appears on error). The container follows the extension: ".glb" binary,
// ".gltf" JSON (options.binary is ignored). Errors: those of export_gltf,
// kInvalidArgument for another extension, kIoError naming the path.
Status write_gltf_export(const fba::Face& face, const fba::Rig& rig, const ExportAnimation* animation,
                         ExportOptions options, const std::string& path, std::size_t* morph_targets = nullptr);

// --- Morph targets (the skinned export's plan, also used for the face on a body) ---

// One morph target: rig field `field` times `scale` (negative for the field's
// negative direction), so the field's weight is scale x the target's weight.
struct MorphTarget {
  int field = 0;
  double scale = 1.0;
  std::string name;
};

// The targets of every mesh of the rig as the skinned export writes them
// (see the header comment: "<field>" / "<field>_neg", scaled by the largest
// weight of their sign in the animation and over the default FAP ranges).
std::vector<std::vector<MorphTarget>> plan_morph_targets(const fba::Rig& rig, const ExportAnimation* animation);
// The exported weight of target t at a pose, in [0, 1].
float target_weight(const MorphTarget& t, const fba::Pose& pose);

// --- Sampling a stream into keys -------------------------------------------
//
// Stream frame i (0, 1, ... of the exported range, skipped frames already held
// by the caller) is at time i / stream_rate. Output key k is at time k / fps,
// i.e. at stream position s_k = k · stream_rate / fps; its FAP values are the
// linear interpolation of frames floor(s_k) and floor(s_k) + 1 (exactly frame
// i when s_k is within 1e-9 of i). Keys cover the frames' time span: key count
// = floor((n − 1) · fps / stream_rate) + 1 for n frames. With fps equal to the
// stream rate every key is exactly one frame.

// Stream position of key k (in frames).
double key_stream_position(std::int64_t key, double stream_rate, double fps);

// out = a + t · (b − a) for FAPs 3..68 (FAPs 1, 2 and the viseme/expression
// fields are taken from a: they are already expanded into the values).
void lerp_fap_values(const fba::FapValues& a, const fba::FapValues& b, double t, fba::FapValues* out);

// Streams frames into keys: push() the FAP values of frames 0, 1, ... in order;
// every key whose time has been reached is appended to the animation as
// fap_to_pose() of its (interpolated) values. Memory: the animation's keys only.
class KeySampler {
 public:
  // stream_rate and fps finite and > 0 (callers validate; fps = stream_rate to
  // keep the stream's rate). `rig` and `out` must outlive the sampler; out's
  // poses are appended to, out->frame_rate is set to fps.
  KeySampler(const fba::Rig& rig, double stream_rate, double fps, ExportAnimation* out);

  // The next stream frame. No allocation beyond the new keys.
  void push(const fba::FapValues& values);
  std::int64_t frames_pushed() const { return frames_; }

 private:
  void emit(const fba::FapValues& values);

  const fba::Rig* rig_;
  double stream_rate_;
  double fps_;
  ExportAnimation* out_;
  std::int64_t frames_ = 0;
  std::int64_t next_key_ = 0;
  fba::FapValues previous_;
  fba::FapValues scratch_;
  fba::RigFrame frame_;  // animate() per key: the pose with folds limited, as the player shows it
};

}  // namespace fba::player
