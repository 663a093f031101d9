// The syntax-coverage streams in samples/conformance/: the shipped files are
// exactly what tests/fba_coverage_streams.cpp generates, every stream decodes
// to its expected decode, and each covers what the README table says.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "codec/bap_text.h"
#include "codec/fap_text.h"
#include "codec/fba_decoder.h"
#include "tests/fba_coverage_streams.h"
#include "tests/support/shared_data.h"

namespace fba::test {
namespace {

namespace fs = std::filesystem;
using namespace fba::codec;

fs::path shipped() { return source_dir() / "samples" / "conformance"; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(FbaCoverage, ShippedFilesAreWhatTheGeneratorMakes) {
  const fs::path tmp = fs::temp_directory_path() / ("fba_coverage_" + std::to_string(::getpid()));
  ASSERT_TRUE(write_coverage_streams(tmp.string()).ok());
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(tmp)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), tmp);
    ASSERT_TRUE(fs::exists(shipped() / rel)) << rel << " missing: run make_fba_coverage samples/conformance";
    EXPECT_TRUE(slurp(e.path()) == slurp(shipped() / rel)) << rel << " differs: regenerate samples/conformance";
    ++files;
  }
  EXPECT_GE(files, 2 * static_cast<int>(coverage_streams().size()));
  fs::remove_all(tmp);
}

struct Seen {
  std::set<int> mask_types[kNumFapGroups];
  std::set<int> bap_mask_types;
  std::set<int> flag_combos;
  std::set<int> fap_quants, bap_quants;
  std::set<std::uint32_t> start_codes;
  std::int64_t max_skip = 0;
  int time_codes = 0, intra = 0, planes = 0;
  std::set<int> object_masks;
};

TEST(FbaCoverage, EveryStreamDecodesToItsExpectedDecode) {
  for (const CoverageStream& c : coverage_streams()) {
    const fs::path stream = shipped() / (std::string(c.name) + ".fba");
    const fs::path fap = shipped() / "expected" / (std::string(c.name) + ".fap");
    const fs::path bap = shipped() / "expected" / (std::string(c.name) + ".bap");
    FbaDecoder d;
    ASSERT_TRUE(d.open_file(stream.string()).ok()) << c.name;
    FapTextReader fr;
    BapTextReader br;
    const bool has_fap = fs::exists(fap), has_bap = fs::exists(bap);
    ASSERT_TRUE(has_fap || has_bap) << c.name;
    if (has_fap) {
      ASSERT_TRUE(fr.open(fap.string()).ok()) << c.name;
    }
    if (has_bap) {
      ASSERT_TRUE(br.open(bap.string()).ok()) << c.name;
    }
    Seen seen;
    seen.start_codes.insert(d.object_start_code());
    StreamFrame f;
    while (d.next_frame(&f)) {
      const FbaPlaneSyntax& p = d.plane();
      ++seen.planes;
      seen.object_masks.insert(p.header.fba_object_mask);
      seen.max_skip = std::max(seen.max_skip, p.header.number_of_frames_to_skip);
      if (p.header.plane_start_code) seen.start_codes.insert(p.header.plane_start_code);
      if (p.header.is_intra) {
        ++seen.intra;
        seen.time_codes += p.header.is_time_code;
        if (f.has_fap) {
          for (int g = 0; g < kNumFapGroups; ++g) seen.mask_types[g].insert(p.fap.fap_mask_type[g]);
          const auto& m = p.fap.minmax;
          seen.flag_combos.insert(m.is_i_new_max * 8 + m.is_i_new_min * 4 + m.is_p_new_max * 2 + m.is_p_new_min);
          seen.fap_quants.insert(p.fap.fap_quant);
        }
        if (f.has_bap) {
          for (int g = 0; g < kNumBapGroups; ++g) seen.bap_mask_types.insert(p.bap.bap_mask_type[g]);
          seen.bap_quants.insert(p.bap.bap_quant);
        }
      }
      if (f.has_fap) {
        FapFrame want;
        ASSERT_TRUE(fr.next_frame(&want)) << c.name << " frame " << f.frame_number;
        ASSERT_EQ(f.fap, want) << c.name << " frame " << f.frame_number;
      }
      if (f.has_bap) {
        BapFrame want;
        ASSERT_TRUE(br.next_frame(&want)) << c.name << " frame " << f.frame_number;
        ASSERT_EQ(f.bap, want) << c.name << " frame " << f.frame_number;
      }
    }
    ASSERT_TRUE(d.status().ok()) << c.name << ": " << d.status().message;
    if (has_fap) {
      FapFrame extra;
      EXPECT_FALSE(fr.next_frame(&extra)) << c.name;
      EXPECT_NEAR(fr.header().frame_rate, d.frame_rate(), 1e-9) << c.name;
    }
    if (has_bap) {
      BapFrame extra;
      EXPECT_FALSE(br.next_frame(&extra)) << c.name;
    }
    // What each stream claims to cover.
    const std::string n = c.name;
    if (n == "mask_types") {
      for (int g = 0; g < kNumFapGroups; ++g) EXPECT_EQ(seen.mask_types[g].size(), 4u) << "group " << g + 1;
    }
    if (n == "skip_frames") {
      EXPECT_GE(seen.max_skip, 31);
    }
    if (n == "time_codes") {
      EXPECT_EQ(seen.time_codes, seen.intra);
    }
    if (n == "rate_29_97") {
      EXPECT_NEAR(d.frame_rate(), 30000.0 / 1001.0, 1e-9);
    }
    if (n == "rate_12_5") {
      EXPECT_DOUBLE_EQ(d.frame_rate(), 12.5);
    }
    if (n == "no_rate") {
      EXPECT_FALSE(d.rate_signalled());
    }
    if (n == "legacy_start_codes") {
      EXPECT_EQ(seen.start_codes, (std::set<std::uint32_t>{kFbaObjectStartCodeOld, kFbaObjectPlaneStartCode,
                                                            kFbaObjectPlaneStartCodeOld}));
    }
    if (n == "minmax_flags") {
      EXPECT_EQ(seen.flag_combos.size(), 16u);
    }
    if (n == "quant_0") {
      EXPECT_EQ(seen.fap_quants, std::set<int>{0});
    }
    if (n == "quant_7") {
      EXPECT_EQ(seen.fap_quants, std::set<int>{7});
    }
    if (n == "quant_31") {
      EXPECT_EQ(seen.fap_quants, std::set<int>{31});
    }
    if (n == "model_rescale") {
      EXPECT_GT(seen.planes, 16383);
    }
    if (n == "intra_refresh") {
      EXPECT_EQ(seen.intra, 5);
    }
    if (n == "body_only") {
      {
      EXPECT_EQ(seen.object_masks, std::set<int>{2});
      EXPECT_EQ(seen.bap_mask_types, (std::set<int>{0, 1, 3}));
    }
    }
    if (n == "body_quant_9") {
      EXPECT_EQ(seen.bap_quants, std::set<int>{9});
    }
    if (n == "face_body") {
      EXPECT_EQ(seen.object_masks, (std::set<int>{1, 2, 3}));
    }
  }
}

}  // namespace
}  // namespace fba::test
