// Left/right symmetry: each sample face mirrored (x -> -x, windings reversed,
// every FP moved to its twin, the eyeballs' roles swapped) is a face in its
// own right; the rig built on it must be the mirror image of the original's.
// Twin FAPs (12 raise_l_cornerlip / 13 raise_r_cornerlip, ...) on the mirrored
// face move their FPs as the mirror image of the twin on the original, and the
// mirrored face drives them with the mirrored fields (names with _l/_r and FP
// ids swapped, same gains); midline FAPs (open_jaw, ...) mirror themselves.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fba/mapping/animate.h"
#include "fba/mapping/build_rig.h"
#include "fba/standard/fap_table.h"
#include "fba/standard/feature_points.h"
#include "fba/rig/rig.h"
#include "tests/support/eval_faces.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

glm::vec3 mirror(glm::vec3 p) { return {-p.x, p.y, p.z}; }
glm::dvec3 mirror(glm::dvec3 p) { return {-p.x, p.y, p.z}; }

Face mirrored_face(const Face& f) {
  Face m = f;
  m.name = f.name + "-mirrored";
  for (Mesh& mesh : m.meshes) {
    for (glm::vec3& p : mesh.positions) p = mirror(p);
    for (glm::vec3& n : mesh.normals) n = mirror(n);
    for (glm::uvec3& t : mesh.triangles) std::swap(t.y, t.z);
    if (mesh.role == MeshRole::kEyeLeft) mesh.role = MeshRole::kEyeRight;
    else if (mesh.role == MeshRole::kEyeRight) mesh.role = MeshRole::kEyeLeft;
  }
  for (auto& slot : m.fps) slot.reset();
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    if (!f.fps[d]) continue;
    FeaturePoint fp = *f.fps[d];
    fp.position = mirror(fp.position);
    m.set_fp(fp_info(fp_from_dense_index(d)).twin, fp);
  }
  return m;
}

// The mirror image of a field name: "_l" <-> "_r" as words, FP ids to their twins.
std::string mirror_name(const std::string& name) {
  std::string out;
  for (size_t i = 0; i < name.size();) {
    // an FP id "g.i"
    if (std::isdigit(static_cast<unsigned char>(name[i])) && (i == 0 || !std::isdigit(static_cast<unsigned char>(name[i - 1])))) {
      size_t j = i;
      while (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j]))) ++j;
      if (j + 1 < name.size() && name[j] == '.' && std::isdigit(static_cast<unsigned char>(name[j + 1]))) {
        size_t k = j + 1;
        while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k]))) ++k;
        const FpId id{static_cast<std::uint8_t>(std::stoi(name.substr(i, j - i))),
                      static_cast<std::uint8_t>(std::stoi(name.substr(j + 1, k - j - 1)))};
        if (is_valid_fp(id)) {
          out += to_string(fp_info(id).twin);
          i = k;
          continue;
        }
      }
    }
    if (name[i] == '_' && i + 1 < name.size() && (name[i + 1] == 'l' || name[i + 1] == 'r') &&
        (i + 2 == name.size() || !std::isalnum(static_cast<unsigned char>(name[i + 2])))) {
      out += name[i + 1] == 'l' ? "_r" : "_l";
      i += 2;
      continue;
    }
    out += name[i++];
  }
  return out;
}

// field name -> gain of a drive's terms.
std::map<std::string, float> terms(const Rig& rig, const std::vector<FapTerm>& t, bool mirrored) {
  std::map<std::string, float> out;
  for (const FapTerm& term : t) {
    const std::string& n = rig.fields[term.field].name;
    out[mirrored ? mirror_name(n) : n] += term.gain;
  }
  return out;
}

// The value of FAP `twin` on the mirrored face that mirrors FAP n at v on the
// original: the mirror negates X translations and rotations about Y and Z
// (yaw, roll); the two FAPs' sign conventions (fba/fap_table.h) do the rest
// (stretch_l_cornerlip is +X, stretch_r_cornerlip -X: the same value).
double mirrored_value(int n, int twin, double v) {
  const FapInfo& a = fap_info(n);
  const FapInfo& b = fap_info(twin);
  double flip = 1.0;  // Y/Z translations, pitch, and axis-free motions (tongue roll's U, pupil dilation)
  if (a.motion == Motion::kTranslation && a.axis == Axis::kX) flip = -1.0;
  if (a.motion == Motion::kRotation && (a.axis == Axis::kY || a.axis == Axis::kZ)) flip = -1.0;
  const double signs = (a.sign != 0 && b.sign != 0) ? static_cast<double>(a.sign) / b.sign : 1.0;
  return v * flip * signs;
}

struct Built {
  Face face;
  Rig rig;
};

class Symmetry : public ::testing::TestWithParam<std::string> {};

TEST_P(Symmetry, MirroredFaceGetsTheMirroredRig) {
  Built a, b;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &a.face));
  b.face = mirrored_face(a.face);
  ASSERT_TRUE(build_rig(a.face, RigOptions{}, &a.rig));
  const Status s = build_rig(b.face, RigOptions{}, &b.rig);
  ASSERT_TRUE(s) << s.message;
  RigFrame fa = make_frame(a.rig), fb = make_frame(b.rig);
  const int skin = a.rig.skin_mesh;
  ASSERT_EQ(b.rig.skin_mesh, skin);
  const double mns = a.rig.fapu.mns0;
  EXPECT_NEAR(b.rig.fapu.mns0, mns, 1e-6 * mns);
  int pairs = 0, drive_mismatch = 0;
  double worst_fp = 0, worst_face = 0;
  std::string worst_fp_at, worst_face_at;
  for (int n = 3; n <= kNumFaps; ++n) {
    const FapInfo& info = fap_info(n);
    const int twin = info.twin ? info.twin : n;  // midline FAPs mirror themselves
    const FapDrive& da = a.rig.drives[n - 1];
    const FapDrive& db = b.rig.drives[twin - 1];
    EXPECT_EQ(da.action, db.action) << GetParam() << ": FAP " << n << " vs mirrored " << twin;
    if (da.action == FapAction::kNone || da.action != db.action) continue;
    if (da.action == FapAction::kFields) {
      for (bool positive : {true, false}) {
        // The twin's drive for the mirrored value; a field along X moves the
        // other way on the mirrored face, so its gain may change sign: compare |gain|.
        const bool twin_positive = (mirrored_value(n, twin, positive ? 1.0 : -1.0) > 0) == true;
        const auto ta = terms(a.rig, positive ? da.positive : da.negative, true);
        const auto tb = terms(b.rig, twin_positive ? db.positive : db.negative, false);
        bool same = ta.size() == tb.size();
        for (const auto& [name, gain] : ta) {
          const auto it = tb.find(name);
          same = same && it != tb.end() &&
                 std::abs(std::abs(it->second) - std::abs(gain)) <= 0.02f * std::abs(gain) + 1e-6f;
        }
        if (!same) {
          ++drive_mismatch;
          std::string la, lb;
          for (const auto& [k, g] : ta) la += " " + k + "=" + std::to_string(g);
          for (const auto& [k, g] : tb) lb += " " + k + "=" + std::to_string(g);
          ADD_FAILURE() << GetParam() << ": FAP " << n << (positive ? "+" : "-") << " mirrored:" << la
                        << "\n   mirrored face's FAP " << twin << ":" << lb;
        }
      }
    }
    const double v = info.unidirectional ? 200 : (n % 2 ? 200 : -200);
    const double value = info.unit == FapuKind::kAU ? v * 100 : v;
    FapValues va, vb;
    va.set(n, value);
    vb.set(twin, mirrored_value(n, twin, value));
    animate(a.rig, va, &fa);
    animate(b.rig, vb, &fb);
    // The whole face: every vertex of every mesh moves as the mirror image.
    double face_err = 0;
    for (size_t m = 0; m < a.rig.neutral.size(); ++m)
      for (size_t i = 0; i < a.rig.neutral[m].size(); ++i) {
        const glm::dvec3 d0 = glm::dvec3(fa.positions[m][i]) - glm::dvec3(a.rig.neutral[m][i]);
        const glm::dvec3 d1 = glm::dvec3(fb.positions[m][i]) - glm::dvec3(b.rig.neutral[m][i]);
        face_err = std::max(face_err, glm::length(mirror(d0) - d1));
      }
    if (face_err > worst_face) {
      worst_face = face_err;
      worst_face_at = "FAP " + std::to_string(n);
    }
    // The FP the FAP moves (the twin FP on the mirrored face is the same vertex).
    if (info.fp.group != 0 && a.face.has_fp(info.fp) && a.face.fps[fp_dense_index(info.fp)]->mesh >= 0) {
      const FeaturePoint& fp = *a.face.fps[fp_dense_index(info.fp)];
      const glm::dvec3 d0 = glm::dvec3(fa.positions[fp.mesh][fp.vertex]) - glm::dvec3(a.rig.neutral[fp.mesh][fp.vertex]);
      const glm::dvec3 d1 = glm::dvec3(fb.positions[fp.mesh][fp.vertex]) - glm::dvec3(b.rig.neutral[fp.mesh][fp.vertex]);
      const double err = glm::length(mirror(d0) - d1) / std::max(glm::length(d0), 1e-3 * mns);
      EXPECT_LE(err, 0.02) << GetParam() << ": FAP " << n << " moves FP " << to_string(info.fp) << " by ("
                           << d0.x << ", " << d0.y << ", " << d0.z << "), mirrored face's FAP " << twin << " by ("
                           << d1.x << ", " << d1.y << ", " << d1.z << ")";
      if (err > worst_fp) {
        worst_fp = err;
        worst_fp_at = "FAP " + std::to_string(n);
      }
    }
    ++pairs;
  }
  std::printf("%s: %d FAPs mirrored, %d drive mismatches, worst FP error %.4f (%s), worst vertex error %.4g MNS0 (%s)\n",
              GetParam().c_str(), pairs, drive_mismatch, worst_fp, worst_fp_at.c_str(), worst_face / mns,
              worst_face_at.c_str());
  EXPECT_GE(pairs, 49);  // every FAP each face drives: Song 65, MediaPipe and cgal-head 49
  EXPECT_LE(worst_face, 0.01 * mns) << GetParam() << ": a vertex moves unlike its mirror image (" << worst_face_at << ")";
}

INSTANTIATE_TEST_SUITE_P(SampleFaces, Symmetry, ::testing::ValuesIn(eval::sample_face_names()),
                         eval::face_param_name<::testing::TestParamInfo<std::string>>);

}  // namespace
}  // namespace fba
