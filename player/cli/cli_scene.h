// The scene a stream plays on, chosen and loaded from the command line (render
// and play share it): --face FACE or --body BODY, --fdp, the body options
// (player/cli/cli_body_options.h) and --view.
//
// The choice: --body, or a stream with a body part (a .bap, an .fba with BAPs,
// a .fap with --bap) unless --face is given, plays on a body (the bundled
// MakeHuman body by default): its BAPs move the skeleton and, when the stream
// has FAPs and the body feature points on its head, its FAPs the face. Anything
// else plays on the face (the bundled Song face by default).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/fap_source.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/playback/bap_stream.h"
#include "player/playback/scene.h"
#include "player/render/body_view.h"
#include "player/render/camera.h"

namespace fba::player {

// A stream read once to the end before anything is shown (its errors first).
struct StreamProbe {
  std::string path;              // the stream as given
  codec::FapSource source;       // at its end: has_fap/has_bap, frame_rate, the .bap layout, warnings
  std::int64_t max_frame = -1;   // the last frame number, -1: no frames
  bool bap_frames = false;       // a frame carries BAPs (not only a header that allows them)
  ExtensionBapUse extension_baps;
};
// Errors: those of FapSource (open and every frame).
Status probe_stream(const std::string& in, const std::string& bap, StreamProbe* probe);

// The scene options' usage errors (kInvalidArgument, exit code 2): --face with --body, --view not
// body/upper/face. Run before plays_on_body and open_scene.
Status check_scene_options(const ParsedArgs& a);

// Whether the stream plays on a body (see above; `probe` nullptr: a live stream, which plays on a body only
// with --body). Errors (kInvalidArgument): a stream with nothing to show on the choice.
Status plays_on_body(const ParsedArgs& a, const StreamProbe* probe, bool* body_mode);

struct SceneSetup {
  std::string shown;                  // the face or body file shown (for messages)
  std::vector<std::string> warnings;  // to print unless --quiet
};

// Loads the scene in place: the face and its rig, or the body, its rig and (the stream having FAPs, the
// body feature points) the face on its head; frames the body view on *camera (body mode). A body without
// feature points plays only the BAPs (with a warning). Errors: the loaders' and rigs' (the bundled face or
// body missing is kIoError naming where it was looked for), --view not body/upper/face (kInvalidArgument).
Status open_scene(const ParsedArgs& a, const BodyOptions& options, const StreamProbe* probe, bool body_mode,
                  Scene* scene, CameraOptions* camera, SceneSetup* setup);

}  // namespace fba::player
