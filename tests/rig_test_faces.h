// Faces for the rig tests: the sample faces (samples/faces/*.glb) when present,
// and MediaPipe's canonical face from ../shared with fp_reference.json.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fba/face.h"
#include "player/face_io.h"
#include "player/obj_face.h"
#include "tests/shared_data.h"

namespace fba::test {

// MediaPipe canonical face (closed mouth and eyes) with the hand-placed FPs;
// 3.5/3.6 at the centroid of the eye contour FPs. False when ../shared is absent.
inline bool load_mediapipe(Face* face) {
  const auto dir = shared_dir() / "data/faces/mediapipe-canonical";
  std::vector<std::string> warnings;
  if (!player::read_obj_face((dir / "canonical_face_model.obj").string(), face, &warnings).ok()) return false;
  if (face->meshes.empty()) return false;
  face->name = "mediapipe";
  face->meshes[0].role = MeshRole::kSkin;
  compute_normals(face->meshes[0]);
  std::ifstream in(dir / "fp_reference.json");
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& [name, index] : j.at("points").items()) {
    const auto id = parse_fp_id(name);
    if (!id) continue;
    FeaturePoint fp;
    fp.mesh = 0;
    fp.vertex = index.get<int>();
    fp.position = face->meshes[0].positions[fp.vertex];
    face->set_fp(*id, fp);
  }
  for (auto [pupil, a, b, c, d] : {std::tuple<FpId, FpId, FpId, FpId, FpId>{{3, 5}, {3, 1}, {3, 3}, {3, 7}, {3, 11}},
                                   {{3, 6}, {3, 2}, {3, 4}, {3, 12}, {3, 8}}}) {
    FeaturePoint fp;
    fp.position = 0.25f * (face->fp_position(a) + face->fp_position(b) + face->fp_position(c) + face->fp_position(d));
    face->set_fp(pupil, fp);
  }
  return true;
}

// A sample face samples/faces/<name>.glb; false when it does not exist (yet).
inline bool load_sample(const std::string& name, Face* face) {
  const auto path = source_dir() / "samples/faces" / (name + ".glb");
  if (!std::filesystem::exists(path)) return false;
  return player::load_face(path.string(), player::FaceLoadOptions{}, face).ok();
}

}  // namespace fba::test
