#include "player/playback/conform.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "codec/atomic_file.h"
#include "codec/stream_compare.h"
#include "fba/mapping/animate.h"
#include "fba/eval/frame_check.h"
#include "player/playback/playback.h"

namespace fs = std::filesystem;

namespace fba::player {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The reference NAME.ext in the first of `dirs` that has it, or "".
std::string find_reference(const std::vector<fs::path>& dirs, const std::string& stem, const char* ext,
                           const fs::path& self) {
  std::error_code ec;
  for (const fs::path& d : dirs) {
    const fs::path p = d / (stem + ext);
    if (fs::is_regular_file(p, ec) && !fs::equivalent(p, self, ec)) return p.string();
  }
  return "";
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') out += ' ';
        else out += c;
    }
  }
  return out;
}

}  // namespace

Status find_conform_cases(const std::string& dir, std::vector<ConformCase>* cases) {
  cases->clear();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::error(Errc::kIoError, dir + ": not a folder");
  for (const fs::path& d : {fs::path(dir), fs::path(dir) / "streams"}) {
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      if (!e.is_regular_file()) continue;
      const fs::path& p = e.path();
      const std::string ext = lower(p.extension().string());
      if (ext != ".fba" && ext != ".fap") continue;
      ConformCase c;
      c.name = p.filename().string();
      c.stream = p.string();
      const std::string stem = p.stem().string();
      std::vector<fs::path> dirs = {d / "expected", d.parent_path() / "expected"};
      if (ext == ".fba") dirs.push_back(d);  // NAME.fap beside NAME.fba
      c.expected_fap = find_reference(dirs, stem, ".fap", p);
      c.expected_bap = find_reference(dirs, stem, ".bap", p);
      cases->push_back(std::move(c));
    }
  }
  std::sort(cases->begin(), cases->end(), [](const ConformCase& a, const ConformCase& b) { return a.name < b.name; });
  return Status::success();
}

ConformResult run_conform_case(const ConformCase& c, const Face* face, const Rig* rig) {
  const auto start = std::chrono::steady_clock::now();
  ConformResult r;
  r.c = c;
  r.message = "ok";
  if (!c.expected_fap.empty() || !c.expected_bap.empty()) {
    r.decode_checked = true;
    codec::StreamComparison cmp = codec::compare_with_reference(c.stream, c.expected_fap, c.expected_bap);
    r.frames = cmp.frames;
    r.decode_ok = cmp.status.ok() && cmp.match;
    if (!cmp.status.ok()) r.message = cmp.status.message;
    else if (!cmp.match) r.message = cmp.first_difference;
  }
  if (rig && face && r.message == "ok") {
    r.animate_checked = true;
    Playback playback;
    Status s = playback.open(c.stream);
    if (s.ok()) {
      FrameChecker checker(*face, *rig);
      RigFrame frame = make_frame(*rig);
      FapValues values;
      std::int64_t n = 0;
      while (playback.next(&values, &n)) {
        animate(*rig, values, &frame);
        const FrameCheck fc = checker.check(values, frame);
        if (!fc.ok()) {
          char buf[256];
          if (!fc.finite) std::snprintf(buf, sizeof buf, "frame %lld: a vertex is not finite", (long long)n);
          else if (fc.flipped)
            std::snprintf(buf, sizeof buf, "frame %lld: %d skin triangles flip", (long long)n, fc.flipped);
          else
            std::snprintf(buf, sizeof buf, "frame %lld: a vertex moves %.4g model units, beyond the bound %.4g",
                          (long long)n, fc.max_move, fc.bound);
          r.message = buf;
          break;
        }
      }
      if (r.message == "ok" && !playback.status().ok()) s = playback.status();
      if (!r.decode_checked) r.frames = playback.stream_frames();
    }
    if (!s.ok()) r.message = s.message;
    r.animate_ok = r.message == "ok";
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

Status write_junit(const std::string& path, const std::string& suite, const std::vector<ConformResult>& results) {
  codec::AtomicFile f;
  if (Status s = f.open(path); !s.ok()) return s;
  int failures = 0;
  double total = 0;
  for (const ConformResult& r : results) {
    failures += !r.passed();
    total += r.seconds;
  }
  char buf[512];
  f.write("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  std::snprintf(buf, sizeof buf, "<testsuite name=\"%s\" tests=\"%zu\" failures=\"%d\" errors=\"0\" time=\"%.3f\">\n",
                xml_escape(suite).c_str(), results.size(), failures, total);
  f.write(buf);
  for (const ConformResult& r : results) {
    std::snprintf(buf, sizeof buf, "  <testcase classname=\"%s\" name=\"%s\" time=\"%.3f\"", xml_escape(suite).c_str(),
                  xml_escape(r.c.name).c_str(), r.seconds);
    f.write(buf);
    if (r.passed()) {
      f.write("/>\n");
    } else {
      f.write(">\n    <failure message=\"" + xml_escape(r.message) + "\"/>\n  </testcase>\n");
    }
  }
  f.write("</testsuite>\n");
  return f.commit();
}

}  // namespace fba::player
