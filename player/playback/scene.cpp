// The three ways a frame's values become positions, in one place (render's
// workers and play's render queue both pose through here).
#include "player/playback/scene.h"

namespace fba::player {

ScenePose::ScenePose(const Scene& scene) : scene_(scene) {
  if (scene.kind == Scene::Kind::kFace) face_frame_ = make_frame(scene.rig);
  if (scene.kind == Scene::Kind::kFaceOnBody) body_face_frame_ = scene.body_face.make_frame();
}

const MeshPositions& ScenePose::pose(const FapValues& faps, const BapValues& baps) {
  switch (scene_.kind) {
    case Scene::Kind::kFace:
      animate(scene_.rig, faps, &face_frame_);
      return face_frame_.positions;
    case Scene::Kind::kBody:
      scene_.body_rig.pose(baps, &body_pose_);
      scene_.body_rig.skin(body_pose_, &body_positions_);
      return body_positions_;
    case Scene::Kind::kFaceOnBody:
      scene_.body_face.animate(faps, baps, &body_face_frame_);
      return body_face_frame_.positions;
  }
  return face_frame_.positions;
}

}  // namespace fba::player
