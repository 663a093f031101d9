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

struct StreamResult {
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
  FapFrame f;
  while (reader.next_frame(&f)) {
    state.apply(f);
    state.fill(&values);
    add_high_level_faps(default_high_level_table(), &values);
    animate(rig, values, &frame);
    ++r->frames;
    const FrameCheck c = checker.check(values, frame);
    if (c.flipped) ++r->flipped_frames;
    r->worst_flips = std::max(r->worst_flips, c.flipped);
    const bool exploded = !c.finite || c.max_move > c.bound;
    if (exploded) ++r->exploded_frames;
    r->worst_ratio = std::max(r->worst_ratio, c.bound > 0 ? c.max_move / c.bound : 0.0);
    const int pokes = interior.check(frame.pose, frame.positions).outside;
    if (pokes) ++r->poke_frames;
    r->worst_pokes = std::max(r->worst_pokes, pokes);
    if ((c.flipped || exploded || pokes) && r->first_bad_frame < 0) r->first_bad_frame = f.frame_number;
    const auto joints = joint_matrices(rig, frame.pose);
    const glm::vec3 fwd = glm::normalize(glm::vec3(joints[kJointHead] * glm::vec4(0, 0, 1, 0)));
    r->pitch.push_back(std::asin(std::clamp(-static_cast<double>(fwd.y), -1.0, 1.0)));
    r->yaw.push_back(std::atan2(static_cast<double>(fwd.x), static_cast<double>(fwd.z)));
  }
  return reader.status();
}

class RealStreams : public ::testing::TestWithParam<std::string> {};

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
  }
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
