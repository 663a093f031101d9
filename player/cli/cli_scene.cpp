// Based on: what `render` did inline since the body arrived (cli_render.cpp), now shared with `play`.
#include "player/cli/cli_scene.h"

#include <algorithm>
#include <filesystem>

#include "fba/mapping/build_rig.h"
#include "player/cli/cli_common.h"
#include "player/io/face_io.h"

namespace fba::player {

namespace fs = std::filesystem;

Status probe_stream(const std::string& in, const std::string& bap, StreamProbe* probe) {
  probe->path = in;
  if (Status s = probe->source.open(in, bap); !s) return s;
  codec::StreamFrame f;
  while (probe->source.next(&f)) {
    probe->max_frame = std::max(probe->max_frame, f.frame_number);
    probe->bap_frames |= f.has_bap;
    if (f.has_bap) note_extension_baps(f.bap.value, f.frame_number, &probe->extension_baps);
  }
  return probe->source.status();
}

Status check_scene_options(const ParsedArgs& a) {
  if (a.has("body") && a.has("face")) return Status::error(Errc::kInvalidArgument, "give --face or --body, not both");
  if (!parse_body_view(a.get_or("view", "body")))
    return Status::error(Errc::kInvalidArgument, "--view must be body, upper or face");
  return Status::success();
}

Status plays_on_body(const ParsedArgs& a, const StreamProbe* probe, bool* body_mode) {
  if (!probe) {  // live: the stream is not known yet
    *body_mode = a.has("body");
    return Status::success();
  }
  const codec::FapSource& s = probe->source;
  *body_mode = a.has("body") || (!a.has("face") && (probe->bap_frames || (s.has_bap() && !s.has_fap())));
  if (!*body_mode && !s.has_fap()) return Status::error(Errc::kInvalidArgument, probe->path + ": the stream carries no FAPs");
  if (*body_mode && !s.has_bap() && !s.has_fap())
    return Status::error(Errc::kInvalidArgument, probe->path + ": --body given but the stream carries neither FAPs nor BAPs");
  return Status::success();
}

namespace {

Status open_body_scene(const ParsedArgs& a, const BodyOptions& options, const StreamProbe* probe, Scene* scene,
                       CameraOptions* camera, SceneSetup* setup) {
  const auto view = parse_body_view(a.get_or("view", "body"));
  if (!view) return Status::error(Errc::kInvalidArgument, "--view must be body, upper or face");
  setup->shown = a.get_or("body", default_body_path());
  BapStreamUnits units;
  const codec::BapTextLayout* layout = probe ? probe->source.bap_text_layout() : nullptr;
  if (Status s = load_body_rig(options, layout, &scene->body, &scene->body_rig, &units); !s) return s;
  setup->warnings.insert(setup->warnings.end(), units.warnings.begin(), units.warnings.end());
  if (probe)
    if (std::string w = unmapped_extension_warning(probe->extension_baps, scene->body_rig, probe->path);
        !w.empty())
      setup->warnings.push_back(w);
  if (Status s = frame_body_view(scene->body, *view, camera); !s) return s;
  scene->meshes = scene->body.meshes;
  scene->kind = Scene::Kind::kBody;
  if (probe && !probe->source.has_fap()) return Status::success();
  const Status s = scene->body_face.init(scene->body, options.convention, units.units);
  if (s.ok()) {
    scene->kind = Scene::Kind::kFaceOnBody;
  } else if (s.code == Errc::kMissingFeaturePoint) {
    setup->warnings.push_back(setup->shown + ": " + s.message + "; the face part (FAPs) is not played, only the BAPs");
  } else {
    return s;
  }
  return Status::success();
}

}  // namespace

Status open_scene(const ParsedArgs& a, const BodyOptions& options, const StreamProbe* probe, bool body_mode,
                  Scene* scene, CameraOptions* camera, SceneSetup* setup) {
  if (body_mode) return open_body_scene(a, options, probe, scene, camera, setup);
  setup->shown = a.get_or("face", "");
  if (setup->shown.empty()) {
    setup->shown = default_face_path();
    std::error_code ec;
    if (!fs::is_regular_file(setup->shown, ec))
      return Status::error(Errc::kIoError,
                           "no --face given and the bundled face was not found (looked for "
                           "share/fba/faces/song.glb and samples/faces/song.glb above the executable, then " +
                               setup->shown + "): pass --face FACE");
  }
  FaceLoadOptions lo;
  lo.fdp_path = a.get_or("fdp", "");
  if (Status s = load_face(setup->shown, lo, &scene->meshes, &setup->warnings); !s) return s;
  scene->kind = Scene::Kind::kFace;
  return build_rig(scene->meshes, RigOptions{}, &scene->rig);
}

}  // namespace fba::player
