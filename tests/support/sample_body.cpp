#include "tests/support/sample_body.h"

#include "player/io/body_gltf.h"

namespace fba::test {

std::filesystem::path sample_body_path() {
  return std::filesystem::path(FBA_SOURCE_DIR) / "samples" / "bodies" / "makehuman.glb";
}

Status load_sample_body(Body* out, std::vector<std::string>* warnings) {
  std::vector<std::string> local;
  return player::read_gltf_body(sample_body_path().string(), out, warnings ? warnings : &local);
}

template <typename RigT>
Status open_sample_body_play(const std::string& stream, BapConvention convention, const BapUnits& units,
                             SampleBodyPlay<RigT>* out) {
  if (Status s = load_sample_body(&out->body); !s.ok()) return s;
  if (Status s = out->rig.init(out->body, convention, units); !s.ok())
    return Status::error(s.code, "rig on " + sample_body_path().string() + ": " + s.message);
  if (Status s = out->playback.open(stream); !s.ok()) return Status::error(s.code, stream + ": " + s.message);
  return Status::success();
}

template Status open_sample_body_play(const std::string&, BapConvention, const BapUnits&, SampleBodyPlay<BodyRig>*);
template Status open_sample_body_play(const std::string&, BapConvention, const BapUnits&, SampleBodyPlay<BodyFaceRig>*);

}  // namespace fba::test
