// Contact sheet frame choice and layout, bitmap text, and the ffmpeg video writer
// (skipped where ffmpeg is not installed).
#include "player/render/contact_sheet.h"

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "player/render/text_overlay.h"
#include "player/render/video.h"
#include "tests/support/shared_data.h"

namespace fba::player {
namespace {

fba::Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  fba::Image im;
  im.width = w;
  im.height = h;
  im.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t i = 0; i < im.rgba.size(); i += 4) {
    im.rgba[i] = r;
    im.rgba[i + 1] = g;
    im.rgba[i + 2] = b;
    im.rgba[i + 3] = 255;
  }
  return im;
}

const std::uint8_t* px(const fba::Image& im, int x, int y) {
  return &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4];
}

TEST(ContactSheet, EvenlySpacedIndices) {
  EXPECT_EQ(sheet_frame_indices(100, 5), (std::vector<std::int64_t>{0, 25, 50, 74, 99}));
  EXPECT_EQ(sheet_frame_indices(3, 16), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(sheet_frame_indices(1, 16), (std::vector<std::int64_t>{0}));
  EXPECT_EQ(sheet_frame_indices(10, 1), (std::vector<std::int64_t>{0}));
  EXPECT_TRUE(sheet_frame_indices(0, 4).empty());
  // Always first and last, strictly ascending.
  for (std::int64_t count : {2, 7, 16, 17, 1000}) {
    const auto v = sheet_frame_indices(count, 16);
    EXPECT_EQ(v.front(), 0);
    EXPECT_EQ(v.back(), count - 1);
    for (std::size_t i = 1; i < v.size(); ++i) EXPECT_LT(v[i - 1], v[i]);
  }
}

TEST(ContactSheet, LayoutAndReduction) {
  ContactSheet sheet;
  ContactSheetOptions o;
  o.cells = 4;
  o.gap = 2;
  o.max_width = 1000;
  ASSERT_TRUE(sheet.init(10, 40, 20, o).ok());
  EXPECT_EQ(sheet.indices(), (std::vector<std::int64_t>{0, 3, 6, 9}));
  // 2x2 grid of 40x20 cells (no shrinking needed) with 2-pixel gaps.
  EXPECT_EQ(sheet.image().width, 2 * 40 + 3 * 2);
  EXPECT_EQ(sheet.image().height, 2 * 20 + 3 * 2);
  EXPECT_TRUE(sheet.wants(6));
  EXPECT_FALSE(sheet.wants(5));
  sheet.add(9, solid(40, 20, 200, 10, 20), "");
  sheet.add(5, solid(40, 20, 1, 2, 3), "5");  // not a cell: ignored
  // Cell 3 is bottom-right: starts at (2 + 42, 2 + 22).
  const std::uint8_t* c = px(sheet.image(), 44 + 20, 24 + 15);
  EXPECT_EQ(c[0], 200);
  EXPECT_EQ(c[1], 10);
  EXPECT_EQ(c[2], 20);
  // Untouched cells keep the background.
  EXPECT_EQ(px(sheet.image(), 10, 10)[0], o.background[0]);

  // Shrinking averages: a 2-pixel checker reduced by 2 is mid-grey.
  ContactSheet small;
  ContactSheetOptions so;
  so.cells = 1;
  so.gap = 0;
  so.max_width = 8;
  ASSERT_TRUE(small.init(1, 16, 16, so).ok());
  fba::Image checker = solid(16, 16, 0, 0, 0);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      if ((x + y) & 1) std::fill_n(&checker.rgba[(y * 16 + x) * 4], 3, std::uint8_t{255});
  small.add(0, checker, "");
  ASSERT_EQ(small.image().width, 8);
  EXPECT_NEAR(px(small.image(), 4, 6)[0], 128, 1);
}

TEST(TextOverlay, DrawsGlyphsAndClips) {
  fba::Image im = solid(40, 20, 0, 0, 0);
  TextStyle st;
  st.scale = 1;
  st.backdrop = false;
  draw_text(&im, 0, 0, "1", st);
  // '1' has its stem in column 2 of the glyph, rows 1..7 of the cell.
  for (int y = 2; y <= 6; ++y) EXPECT_EQ(px(im, 2, y)[0], 255) << y;
  EXPECT_EQ(px(im, 0, 4)[0], 0);
  EXPECT_EQ(text_width("123", 2), 36);
  EXPECT_EQ(text_height(2), 18);
  // Different digits differ; unknown characters still draw something.
  fba::Image a = solid(6, 9, 0, 0, 0), b = solid(6, 9, 0, 0, 0), q = solid(6, 9, 0, 0, 0);
  draw_text(&a, 0, 0, "3", st);
  draw_text(&b, 0, 0, "8", st);
  draw_text(&q, 0, 0, "~", st);
  EXPECT_NE(a.rgba, b.rgba);
  EXPECT_NE(q.rgba, solid(6, 9, 0, 0, 0).rgba);
  // Off-image text is clipped, not a crash.
  draw_text(&im, -100, -3, "0123456789", st);
  draw_text(&im, 35, 15, "WIDE TEXT", TextStyle{});
}

TEST(Video, WritesAnMp4) {
  std::string ffmpeg;
  ASSERT_TRUE(find_ffmpeg(&ffmpeg).ok()) << "ffmpeg not installed: run bash scripts/setup.sh";
  FBA_REQUIRE_TOOL("ffprobe");
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("fba_test_video_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "v.mp4").string();
  VideoWriter v;
  VideoOptions o;
  o.path = path;
  o.width = 33;  // odd: padded
  o.height = 20;
  o.frame_rate = 25;
  ASSERT_TRUE(v.open(o).ok());
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(v.write(solid(33, 20, static_cast<std::uint8_t>(i * 20), 100, 50)).ok());
  EXPECT_EQ(v.write(solid(8, 8, 0, 0, 0)).code, Errc::kInvalidArgument);
  ASSERT_TRUE(v.close().ok());
  ASSERT_TRUE(fs::exists(path));
  EXPECT_GT(fs::file_size(path), 100u);
  // Nothing left beside it but the video.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) (void)e, ++files;
  EXPECT_EQ(files, 1);
  // ffprobe (same package) reports 10 H.264 frames.
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=codec_name,nb_read_frames -of csv=p=0 '" + path + "'";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr) << cmd;
  char buf[128] = {};
  const std::size_t n = fread(buf, 1, sizeof buf - 1, p);
  pclose(p);
  EXPECT_EQ(std::string(buf, n).substr(0, 7), "h264,10") << cmd;

  // Abandoned: no file.
  {
    VideoWriter w;
    o.path = (dir / "gone.mp4").string();
    ASSERT_TRUE(w.open(o).ok());
    ASSERT_TRUE(w.write(solid(33, 20, 1, 2, 3)).ok());
  }
  EXPECT_FALSE(fs::exists(dir / "gone.mp4"));
  // Missing audio: a clear error before anything starts.
  VideoWriter bad;
  o.audio_path = (dir / "missing.wav").string();
  const Status s = bad.open(o);
  EXPECT_EQ(s.code, Errc::kIoError);
  EXPECT_NE(s.message.find("missing.wav"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Video, MissingFfmpegMessage) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  const char* old_ff = std::getenv("FBA_FFMPEG");
  const std::string saved_ff = old_ff ? old_ff : "";
  ::unsetenv("FBA_FFMPEG");
  ::setenv("PATH", "/nonexistent-dir", 1);
  std::string path;
  const Status s = find_ffmpeg(&path);
  ::setenv("PATH", saved.c_str(), 1);
  if (old_ff) ::setenv("FBA_FFMPEG", saved_ff.c_str(), 1);
  EXPECT_EQ(s.code, Errc::kIoError);
  EXPECT_NE(s.message.find("apt-get install ffmpeg"), std::string::npos);
}

}  // namespace
}  // namespace fba::player
