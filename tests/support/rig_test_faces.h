// Faces for the rig tests: the committed sample faces (samples/faces/*.glb),
// and MediaPipe's canonical face from ../shared with fp_reference.json.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fba/face/face.h"
#include "fba/muscles/influence_zone.h"
#include "fba/face/fp_placement.h"
#include "fba/face/mesh_topology.h"
#include "player/io/face_io.h"
#include "player/io/obj_face.h"
#include "tests/support/eval_faces.h"
#include "tests/support/shared_data.h"

namespace fba::test {

// Removes the triangles that close the mouth and the eyes (those with a vertex
// labelled upper and one labelled lower lip/lid), as fp_reference.json's notes
// suggest; returns how many.
inline int open_mouth_and_eyes(Face* face) {
  Mesh& m = face->meshes[0];
  Fapu fapu;
  MeshTopology topo;
  FaceRegions regions;
  if (!compute_fapu(face->fp_lookup(), &fapu).ok() || !build_topology(m, &topo).ok() ||
      !compute_face_regions(*face, 0, topo, fapu, &regions).ok())
    return 0;
  std::vector<glm::uvec3> kept;
  int removed = 0;
  for (const glm::uvec3& t : m.triangles) {
    bool up = false, low = false, up_l = false, low_l = false, up_r = false, low_r = false;
    for (int k = 0; k < 3; ++k) {
      const Region r = regions.label[t[k]];
      up |= r == Region::kUpperLip;
      low |= r == Region::kLowerLip;
      up_l |= r == Region::kUpperLidL;
      low_l |= r == Region::kLowerLidL;
      up_r |= r == Region::kUpperLidR;
      low_r |= r == Region::kLowerLidR;
    }
    if ((up && low) || (up_l && low_l) || (up_r && low_r)) {
      ++removed;
      continue;
    }
    kept.push_back(t);
  }
  m.triangles = std::move(kept);
  return removed;
}

// MediaPipe canonical face with the hand-placed FPs; 3.5/3.6 at the centroid of
// the eye contour FPs. `open`: cut the triangles that close mouth and eyes.
// False when ../shared is absent.
inline bool load_mediapipe(Face* face, bool open = true) {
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
  if (open) open_mouth_and_eyes(face);
  return true;
}

constexpr std::size_t kNumSampleFaces = 3;

// The three committed sample faces, by name (song, mediapipe, cgal-head); one
// that does not load is left out, so callers assert the count:
//   const auto faces = rig_test_faces();  ASSERT_EQ(faces.size(), kNumSampleFaces);
// They need no ../shared.
inline std::vector<std::pair<std::string, Face>> rig_test_faces() {
  std::vector<std::pair<std::string, Face>> faces;
  for (const char* name : {"song", "mediapipe", "cgal-head"}) {
    Face f;
    if (eval::load_sample_face(source_dir(), name, &f).ok()) faces.emplace_back(name, std::move(f));
  }
  return faces;
}

}  // namespace fba::test
