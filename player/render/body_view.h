// Camera framing for a body: which box of the neutral body a view shows.
//   body:  every vertex of every mesh;
//   upper: from 20 cm below HumanoidRoot (the hands) to the top of the head, arms included;
//   face:  the head, from 4 cm below the skullbase joint (the lowest spine
//          joint above the neck) to the top, within 12 cm of the midline.
// Boxes come from the neutral pose, so the camera does not follow the motion.
#pragma once

#include <optional>
#include <string_view>

#include "fba/body/body.h"
#include "fba/standard/status.h"
#include "player/render/camera.h"

namespace fba::player {

enum class BodyView { kBody, kUpper, kFace };

std::optional<BodyView> parse_body_view(std::string_view text);  // "body", "upper", "face"

// Sets options->frame_box / box_lo / box_hi (and a margin suited to the view).
// Errors: kInvalidMesh when the view selects no vertex.
Status frame_body_view(const Body& body, BodyView view, CameraOptions* options);

}  // namespace fba::player
