// Playback: stream frames -> complete FAP values per output frame; skipped
// frames are held, unmasked FAPs keep their value, left/right interpolation on.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "codec/stream_compare.h"
#include "player/playback/playback.h"
#include "tests/support/shared_data.h"

namespace fs = std::filesystem;

namespace fba::player {
namespace {

std::string mask_line(std::initializer_list<int> set_faps) {
  std::string s;
  for (int i = 1; i <= kNumFaps; ++i) {
    bool on = false;
    for (int n : set_faps) on |= n == i;
    s += std::string(i > 1 ? " " : "") + (on ? "1" : "0");
  }
  return s;
}

fs::path write_temp(const std::string& name, const std::string& text) {
  fs::path dir = fs::temp_directory_path() / ("fba_test_playback_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

TEST(Playback, HoldsSkippedFramesAndUnmaskedFaps) {
  // Frames 0, 3 and 4: frame 0 sets FAP 3 and 12 (12's twin 13 gets a copy);
  // frame 3 sets FAP 4 only; frame 4 sets FAP 13 only.
  const std::string text = "2.1 hold 10 3\n" + mask_line({3, 12}) + "\n0 100 50\n" + mask_line({4}) + "\n3 -20\n" +
                           mask_line({13}) + "\n4 7\n";
  const fs::path p = write_temp("hold.fap", text);
  Playback pb;
  ASSERT_TRUE(pb.open(p.string()).ok()) << pb.status().message;
  EXPECT_EQ(pb.frame_rate(), 10);
  std::vector<FapValues> out;
  FapValues v;
  std::int64_t n = -1;
  while (pb.next(&v, &n)) {
    EXPECT_EQ(n, static_cast<std::int64_t>(out.size()));
    out.push_back(v);
  }
  ASSERT_TRUE(pb.status().ok()) << pb.status().message;
  ASSERT_EQ(out.size(), 5u);  // output frames 0..4
  EXPECT_EQ(pb.stream_frames(), 3);
  for (int f : {0, 1, 2}) {
    EXPECT_EQ(out[f].get(3), 100) << f;
    EXPECT_EQ(out[f].get(12), 50) << f;
    EXPECT_EQ(out[f].get(13), 50) << f;  // left/right interpolation
    EXPECT_EQ(out[f].get(4), 0) << f;
  }
  EXPECT_EQ(out[3].get(4), -20);
  EXPECT_EQ(out[3].get(3), 100);  // held
  EXPECT_EQ(out[4].get(13), 7);
  EXPECT_EQ(out[4].get(12), 7);  // 13 alone in the frame: copied to 12
}

TEST(Playback, ExpandsVisemesThroughTheTable) {
  const std::string text = "2.1 vis 25 1\n" + mask_line({1}) + "\n0 10 0 63 0\n";  // viseme AA at full blend
  const fs::path p = write_temp("vis.fap", text);
  Playback pb;
  ASSERT_TRUE(pb.open(p.string()).ok());
  FapValues v;
  std::int64_t n;
  ASSERT_TRUE(pb.next(&v, &n));
  const FapProfile& aa = default_high_level_table().visemes[10];
  for (int f = 3; f <= kNumFaps; ++f) EXPECT_DOUBLE_EQ(v.get(f), aa.value[f - 1]) << f;
  EXPECT_FALSE(pb.next(&v, &n));
}

TEST(Playback, ReportsStreamErrors) {
  const fs::path p = write_temp("bad.fap", "2.1 bad 25 2\n" + mask_line({3}) + "\n0 1\n" + mask_line({3}) + "\n1 x\n");
  Playback pb;
  ASSERT_TRUE(pb.open(p.string()).ok());
  FapValues v;
  std::int64_t n;
  int frames = 0;
  while (pb.next(&v, &n)) ++frames;
  EXPECT_FALSE(pb.status().ok());
  EXPECT_NE(pb.status().message.find("bad.fap:5:"), std::string::npos) << pb.status().message;
}

TEST(StreamCompare, MatchesTheReferenceDecodesAndFindsADifference) {
  FBA_REQUIRE_SHARED();
  const fs::path dir = test::shared_dir() / "conformance/fba";
  codec::StreamComparison c = codec::compare_with_reference(
      (dir / "streams/yes_0.fba").string(), (dir / "expected/yes_0.fap").string(), (dir / "expected/yes_0.bap").string());
  ASSERT_TRUE(c.status.ok()) << c.status.message;
  EXPECT_TRUE(c.match) << c.first_difference;
  EXPECT_EQ(c.frames, 58);

  // A reference with one value changed: the comparison names frame, FAP, both values.
  std::ifstream in(dir / "expected/yes_0.fap");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string needle = "\n3 ";  // value line of frame 3: "3 <first value> ..."
  const size_t at = text.find(needle);
  ASSERT_NE(at, std::string::npos);
  const size_t begin = at + needle.size();
  const size_t end = text.find(' ', begin);
  const long first_value = std::stol(text.substr(begin, end - begin));
  text.replace(begin, end - begin, std::to_string(first_value + 1));
  const fs::path altered = write_temp("yes_0_altered.fap", text);
  c = codec::compare_with_reference((dir / "streams/yes_0.fba").string(), altered.string(), "");
  ASSERT_TRUE(c.status.ok()) << c.status.message;
  EXPECT_FALSE(c.match);
  EXPECT_EQ(c.first_difference.rfind("frame 3: FAP ", 0), 0u) << c.first_difference;
  EXPECT_NE(c.first_difference.find("expected " + std::to_string(first_value + 1) + ", got " +
                                    std::to_string(first_value)),
            std::string::npos)
      << c.first_difference;
}

}  // namespace
}  // namespace fba::player
