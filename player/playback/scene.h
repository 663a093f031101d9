// Scene: what a played frame shows and how the frame's values move it. One of
//   kFace        a face and its muscle rig (FAPs; BAPs are ignored),
//   kBody        a skinned body on its H-Anim skeleton (BAPs; FAPs are ignored),
//   kFaceOnBody  a body whose head carries the face rig (FAPs move the face, BAPs the skeleton).
// `render` and `play` pose and draw the same Scene, so their pixels agree.
//
// Contract: a Scene is set up in place (player/cli/cli_scene.h: the rigs keep
// pointers to the body, so it is neither copied nor moved) and is read-only
// once set up: any number of threads pose it at once, each with its own
// ScenePose. Values: FAPs in FAPU counts (fba/standard/fap_values.h), BAPs in
// BAPU counts (fba/body/bap_semantics.h). Positions: per mesh of `meshes`, in
// model units (the face's own, or the body's metres).
#pragma once

#include "fba/body/bap_semantics.h"
#include "fba/body/body.h"
#include "fba/body/body_face_rig.h"
#include "fba/body/body_rig.h"
#include "fba/face/face.h"
#include "fba/mapping/animate.h"
#include "fba/rig/rig.h"
#include "fba/standard/fap_values.h"

namespace fba::player {

struct Scene {
  enum class Kind { kFace, kBody, kFaceOnBody };

  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  Kind kind = Kind::kFace;
  Face meshes;           // what the renderer draws: the face, or the body's meshes
  Rig rig;               // kFace: the face's muscle rig
  Body body;             // kBody, kFaceOnBody
  BodyRig body_rig;      // kBody
  BodyFaceRig body_face; // kFaceOnBody
};

// One thread's buffers for posing a scene (allocated once; pose() does not allocate).
class ScenePose {
 public:
  explicit ScenePose(const Scene& scene);
  // The positions of every vertex of scene.meshes for one frame's complete values.
  const MeshPositions& pose(const FapValues& faps, const BapValues& baps);

 private:
  const Scene& scene_;
  RigFrame face_frame_;
  BodyPose body_pose_;
  BodyPositions body_positions_;
  BodyFaceFrame body_face_frame_;
};

}  // namespace fba::player
