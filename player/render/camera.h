// Camera: a perspective camera framed automatically on a face.
//
// The camera orbits the centre of the face's feature points (their bounding
// box) at a distance chosen so that the box, enlarged by `margin`, just fits
// the image. Front view by default: the camera sits on the +Z side looking
// along -Z (the MPEG-4 face looks along +Z), +Y up, so the face's left (+X)
// appears on the image's right.
//   yaw   (degrees): orbit about the vertical axis; positive moves the camera
//         towards the face's left (+X), showing more of the face's left cheek.
//   pitch (degrees): positive raises the camera (looking down on the face);
//         clamped to [-85, 85].
// Faces with fewer than 3 feature points are framed on the vertices of all
// their meshes instead.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

struct CameraOptions {
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double fov_y_deg = 20.0;  // vertical field of view, degrees (0 < fov < 120)
  double margin = 1.35;     // framed box size / FP box size (>= 1 leaves room around)
  // When frame_box is set, this box (model units) is framed instead of the
  // feature points or vertices (bodies: player/render/body_view.h).
  bool frame_box = false;
  glm::vec3 box_lo{0.0f}, box_hi{0.0f};
};

struct Camera {
  glm::mat4 view{1.0f};        // model units -> camera space (camera looks along -Z)
  glm::mat4 projection{1.0f};  // OpenGL-style clip space, depth -1..1 between near and far
  glm::mat4 view_projection{1.0f};
  glm::vec3 eye{0.0f};         // camera position, model units
  glm::vec3 target{0.0f};      // point looked at (FP box centre), model units
  float near_plane = 0.1f;     // model units, > 0
  float far_plane = 100.0f;
};

// Frames `face` for an image of width x height pixels. Errors: kInvalidArgument
// for a non-positive size or an out-of-range fov/margin, kInvalidMesh when the
// face has no finite vertex at all.
Status frame_face(const fba::Face& face, const CameraOptions& options, int width, int height,
                  Camera* out);

}  // namespace fba::player
