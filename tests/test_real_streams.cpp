// Real streams (issue 6): every .fap under shared/data/fap and the reference
// decodes in shared/conformance/fba/expected animate every sample face without
// a flipped skin triangle (beyond its skinning), an exploded vertex
// (fba/eval/frame_check.h) or an inner-mouth vertex showing through the skin
// (tests/support/interior_check.h); the decoded yes_0 stream nods (head pitch dominates
// head yaw).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <glm/geometric.hpp>

#include "codec/fap_text.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/fold_limiter.h"
#include "fba/mapping/animate.h"
#include "tests/support/face_variants.h"
#include "fba/standard/fap_state.h"
#include "fba/eval/frame_check.h"
#include "fba/standard/high_level_faps.h"
#include "tests/support/interior_check.h"
#include "tests/support/eval_faces.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> real_streams() {
  std::vector<fs::path> out;
  for (const fs::path& dir : {fba::test::shared_dir() / "data" / "fap", fba::test::shared_dir() / "conformance" / "fba" / "expected"}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".fap") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A fold check independent of the library's (count_flipped_skinned and the
// limiter's exclusions): plain geometry on every triangle of every mesh, a
// triangle is folded when its normal after animate() points against its
// neutral normal. Rigid motions below 90 degrees (head, jaw) never fold a
// triangle by this test. Excluded, and counted so that nothing is hidden:
// triangles of zero neutral area (no normal to compare), the triangles that
// close an opening of the skin (closes_opening: they must stretch across the
// mouth or eyes as they open), and the eyeballs (rigid spheres turning up to
// 88 degrees per axis: yaw and pitch together in interpolation_emot.fap turn
// some of Song's eyeball triangles beyond 90 degrees, which this test cannot
// tell from a fold).
struct PlainFoldCheck {
  std::vector<std::vector<glm::dvec3>> normals;    // per mesh, per triangle (neutral)
  std::vector<std::vector<std::uint8_t>> skipped;  // 1: excluded
  int degenerate = 0, closing = 0, eyeball = 0, checked = 0;
};

PlainFoldCheck make_plain_fold_check(const Face& face, const Rig& rig) {
  PlainFoldCheck c;
  const double tiny = 1e-10 * rig.fapu.mns0 * rig.fapu.mns0;
  for (size_t m = 0; m < rig.neutral.size(); ++m) {
    const auto& p = rig.neutral[m];
    c.normals.emplace_back();
    c.skipped.emplace_back();
    for (const glm::uvec3& t : rig.triangles[m]) {
      const glm::dvec3 n = glm::cross(glm::dvec3(p[t.y]) - glm::dvec3(p[t.x]), glm::dvec3(p[t.z]) - glm::dvec3(p[t.x]));
      std::uint8_t skip = 0;
      const MeshRole role = face.meshes[m].role;
      if (role == MeshRole::kEyeLeft || role == MeshRole::kEyeRight) {
        skip = 1;
        ++c.eyeball;
      } else if (glm::length(n) <= tiny) {
        skip = 1;
        ++c.degenerate;
      } else if (static_cast<int>(m) == rig.skin_mesh && closes_opening(rig, t)) {
        skip = 1;
        ++c.closing;
      } else {
        ++c.checked;
      }
      c.normals.back().push_back(n);
      c.skipped.back().push_back(skip);
    }
  }
  return c;
}

// Folded triangles; per mesh in *by_mesh when given.
int plain_folds(const PlainFoldCheck& c, const Rig& rig, const MeshPositions& positions,
                std::vector<int>* by_mesh = nullptr) {
  int folded = 0;
  if (by_mesh) by_mesh->assign(rig.triangles.size(), 0);
  for (size_t m = 0; m < rig.triangles.size(); ++m) {
    const auto& p = positions[m];
    for (size_t i = 0; i < rig.triangles[m].size(); ++i) {
      if (c.skipped[m][i]) continue;
      const glm::uvec3 t = rig.triangles[m][i];
      const glm::dvec3 n = glm::cross(glm::dvec3(p[t.y]) - glm::dvec3(p[t.x]), glm::dvec3(p[t.z]) - glm::dvec3(p[t.x]));
      if (glm::dot(n, c.normals[m][i]) < 0.0) {
        ++folded;
        if (by_mesh) ++(*by_mesh)[m];
      }
    }
  }
  return folded;
}

struct StreamResult {
  int plain_fold_frames = 0, worst_plain_folds = 0;  // PlainFoldCheck
  std::string worst_plain_meshes;                     // "mesh: n" of the worst frame
  int limited_frames = 0;    // frames where the fold limiter scaled a field or the jaw back
  float least_scale = 1.0f;  // smallest factor the limiter applied over the stream
  std::int64_t frames = 0;
  int flipped_frames = 0, exploded_frames = 0;
  int poke_frames = 0, worst_pokes = 0;  // frames with an inner-mouth vertex showing through the skin (tests/support/interior_check.h)
  int worst_flips = 0;
  double worst_ratio = 0;  // max move / bound
  std::int64_t first_bad_frame = -1;
  // Facing direction (head joint applied to +Z) per frame: pitch and yaw, radians.
  std::vector<double> pitch, yaw;
};

Status play(const Face& face, const Rig& rig, const fs::path& path, StreamResult* r) {
  codec::FapTextReader reader;
  if (Status s = reader.open(path.string()); !s) return s;
  FapState state;
  FapValues values;
  RigFrame frame = make_frame(rig);
  FrameChecker checker(face, rig);
  InteriorChecker interior(face, rig, 0.01 * rig.fapu.mns0);
  const PlainFoldCheck plain = make_plain_fold_check(face, rig);
  FapFrame f;
  while (reader.next_frame(&f)) {
    state.apply(f);
    state.fill(&values);
    add_high_level_faps(default_high_level_table(), &values);
    animate(rig, values, &frame);
    ++r->frames;
    const FrameCheck c = checker.check(values, frame);
    if (c.flipped) ++r->flipped_frames;
    std::vector<int> by_mesh;
    const int pf = plain_folds(plain, rig, frame.positions, &by_mesh);
    if (pf) ++r->plain_fold_frames;
    if (pf > r->worst_plain_folds) {
      r->worst_plain_folds = pf;
      r->worst_plain_meshes.clear();
      for (size_t m = 0; m < by_mesh.size(); ++m)
        if (by_mesh[m]) r->worst_plain_meshes += " " + face.meshes[m].name + ":" + std::to_string(by_mesh[m]);
      r->worst_plain_meshes += " (frame " + std::to_string(f.frame_number) + ")";
    }
    if (frame.fold.fields_limited > 0 || frame.fold.jaw_scale < 1.0f) ++r->limited_frames;
    r->least_scale = std::min({r->least_scale, frame.fold.min_scale, frame.fold.jaw_scale});
    r->worst_flips = std::max(r->worst_flips, c.flipped);
    const bool exploded = !c.finite || c.max_move > c.bound;
    if (exploded) ++r->exploded_frames;
    r->worst_ratio = std::max(r->worst_ratio, c.bound > 0 ? c.max_move / c.bound : 0.0);
    const int pokes = interior.check(frame.pose, frame.positions).outside;
    if (pokes) ++r->poke_frames;
    r->worst_pokes = std::max(r->worst_pokes, pokes);
    if ((c.flipped || pf || exploded || pokes) && r->first_bad_frame < 0) r->first_bad_frame = f.frame_number;
    const auto joints = joint_matrices(rig, frame.pose);
    const glm::vec3 fwd = glm::normalize(glm::vec3(joints[kJointHead] * glm::vec4(0, 0, 1, 0)));
    r->pitch.push_back(std::asin(std::clamp(-static_cast<double>(fwd.y), -1.0, 1.0)));
    r->yaw.push_back(std::atan2(static_cast<double>(fwd.x), static_cast<double>(fwd.z)));
  }
  return reader.status();
}

class RealStreams : public ::testing::TestWithParam<std::string> {};

// How much the fold limiter scales the streams back: a limiter that zeroed
// every expression would pass the fold checks, so its attenuation is a ratchet
// per face and stream, today's figures as the bounds: at most `limited` of the
// frames limited, and no factor below `least`. Printed as table lines by the
// test (copy them here when the rig improves).
struct Attenuation {
  const char* face;
  const char* stream;  // file name
  double limited;      // fraction of frames limited, upper bound
  double least;        // smallest factor, lower bound
  int plain_folds;     // frames (expressions: triangles) the plain-geometry check finds folded, upper bound
};
constexpr Attenuation kAttenuation[] = {
#include "tests/data/limiter_attenuation.inc"
};

const Attenuation* attenuation_bound(const std::string& face, const std::string& stream) {
  for (const Attenuation& a : kAttenuation)
    if (face == a.face && stream == a.stream) return &a;
  return nullptr;
}

// Frames that would fold the skin are limited by animate() (fba/rig/fold_limiter.h);
// the check here is independent of the limiter (count_flipped_skinned).
TEST_P(RealStreams, AnimateWithoutFlipsOrExplosions) {
  FBA_REQUIRE_SHARED();
  FBA_REQUIRE_SAMPLE_FACES();
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  const auto streams = real_streams();
  ASSERT_GE(streams.size(), 15u);
  for (const fs::path& p : streams) {
    StreamResult r;
    Status s = play(face, rig, p, &r);
    ASSERT_TRUE(s) << s.message;
    std::printf("%s %-40s %5lld frames, %d with flips (worst %d), %d exploded, max move/bound %.2f, %d with inner-mouth "
                "pokes (worst %d)\n",
                GetParam().c_str(), p.filename().string().c_str(), static_cast<long long>(r.frames), r.flipped_frames,
                r.worst_flips, r.exploded_frames, r.worst_ratio, r.poke_frames, r.worst_pokes);
    EXPECT_GT(r.frames, 0) << p;
    EXPECT_EQ(r.flipped_frames, 0) << GetParam() << " " << p.filename() << ": first bad frame " << r.first_bad_frame;
    EXPECT_EQ(r.exploded_frames, 0) << GetParam() << " " << p.filename() << ": first bad frame " << r.first_bad_frame;
    EXPECT_EQ(r.poke_frames, 0) << GetParam() << " " << p.filename() << ": first bad frame " << r.first_bad_frame;
    const double limited = r.frames ? static_cast<double>(r.limited_frames) / static_cast<double>(r.frames) : 0.0;
    std::printf("    {\"%s\", \"%s\", %.4f, %.4f, %d},  // limited %d of %lld frames; plain folds: worst %d%s\n",
                GetParam().c_str(), p.filename().string().c_str(), limited, r.least_scale, r.plain_fold_frames,
                r.limited_frames, static_cast<long long>(r.frames), r.worst_plain_folds, r.worst_plain_meshes.c_str());
    const Attenuation* bound = attenuation_bound(GetParam(), p.filename().string());
    if (bound == nullptr) {
      ADD_FAILURE() << "no limiter ratchet for " << GetParam() << " " << p.filename()
                    << " in tests/data/limiter_attenuation.inc (add the line printed above)";
      continue;
    }
    EXPECT_LE(r.plain_fold_frames, bound->plain_folds)
        << GetParam() << " " << p.filename() << ": more frames folded by plain geometry than the ratchet (worst "
        << r.worst_plain_folds << " triangles, first bad frame " << r.first_bad_frame << ")";
    EXPECT_LE(limited, bound->limited + 1e-4) << GetParam() << " " << p.filename() << ": more frames limited than the ratchet";
    EXPECT_GE(r.least_scale, bound->least - 1e-4) << GetParam() << " " << p.filename() << ": scaled back further than the ratchet";
  }
  const PlainFoldCheck plain = make_plain_fold_check(face, rig);
  std::printf("%s plain fold check: %d triangles checked; excluded: %d of zero area, %d closing an opening, %d of "
              "eyeballs\n",
              GetParam().c_str(), plain.checked, plain.degenerate, plain.closing, plain.eyeball);
  // The exclusions stay a small part of the face (eyeballs aside).
  EXPECT_LE(plain.degenerate + plain.closing, plain.checked / 20) << GetParam();
}

// The default expressions and visemes at full intensity (no ../shared needed):
// no fold by the plain-geometry check, and the limiter's attenuation within its
// ratchet (kAttenuation, "expression NAME" / "viseme NAME"; limited is 0 or 1).
TEST_P(RealStreams, DefaultExpressionsFoldFreeWithinTheLimiterRatchet) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  const PlainFoldCheck plain = make_plain_fold_check(face, rig);
  RigFrame frame = make_frame(rig);
  int limited_total = 0;
  for (int k = 1; k < kNumExpressions + kNumVisemes - 1; ++k) {
    FapValues values;
    std::string name;
    if (k < kNumExpressions) {
      values.expression = Expression{k, kMaxBlend, 0, 0, 0, 0};
      name = std::string("expression ") + expression_name(k);
    } else {
      const int v = k - kNumExpressions + 1;
      values.viseme = Viseme{v, 0, kMaxBlend, 0};
      name = std::string("viseme ") + viseme_name(v);
    }
    add_high_level_faps(default_high_level_table(), &values);
    animate(rig, values, &frame);
    const int folds = plain_folds(plain, rig, frame.positions);
    const bool limited = frame.fold.fields_limited > 0 || frame.fold.jaw_scale < 1.0f;
    const float least = std::min(frame.fold.min_scale, frame.fold.jaw_scale);
    limited_total += limited;
    std::printf("    {\"%s\", \"%s\", %.4f, %.4f, %d},\n", GetParam().c_str(), name.c_str(), limited ? 1.0 : 0.0,
                least, folds);
    const Attenuation* bound = attenuation_bound(GetParam(), name);
    if (bound == nullptr) {
      ADD_FAILURE() << "no limiter ratchet for " << GetParam() << " " << name
                    << " in tests/data/limiter_attenuation.inc (add the line printed above)";
      continue;
    }
    EXPECT_LE(folds, bound->plain_folds) << GetParam() << " " << name << ": triangles folded by plain geometry";
    EXPECT_LE(limited ? 1.0 : 0.0, bound->limited) << GetParam() << " " << name << ": newly limited";
    EXPECT_GE(least, bound->least - 1e-4) << GetParam() << " " << name << ": scaled back further than the ratchet";
  }
  std::printf("%s: %d of %d default expressions and visemes limited\n", GetParam().c_str(), limited_total,
              kNumExpressions + kNumVisemes - 2);
}

TEST_P(RealStreams, YesNods) {
  FBA_REQUIRE_SHARED();
  FBA_REQUIRE_SAMPLE_FACES();
  Face face;
  ASSERT_TRUE(eval::load_sample_face(fba::test::source_dir(), GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  StreamResult r;
  ASSERT_TRUE(play(face, rig, fba::test::shared_dir() / "conformance/fba/expected/yes_0.fap", &r));
  auto spread = [](const std::vector<double>& x) {
    double mean = 0, var = 0;
    for (double v : x) mean += v;
    mean /= x.size();
    for (double v : x) var += (v - mean) * (v - mean);
    return std::sqrt(var / x.size());
  };
  const double sp = spread(r.pitch), sy = spread(r.yaw);
  std::printf("%s yes_0: facing pitch spread %.4f rad, yaw spread %.4f rad\n", GetParam().c_str(), sp, sy);
  EXPECT_GT(sp, 0.01);
  EXPECT_GT(sp, 1.5 * sy);
}

INSTANTIATE_TEST_SUITE_P(SampleFaces, RealStreams, ::testing::ValuesIn(eval::sample_face_names()),
                         eval::face_param_name<::testing::TestParamInfo<std::string>>);

}  // namespace
}  // namespace fba
