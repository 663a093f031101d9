// What a batch engine needs from fbaplayer: outputs that appear complete or not
// at all (a render killed with SIGKILL leaves no frame folder, and an older one
// intact), --skip-existing, exit codes 0 done / 1 input rejected / 2 usage, and
// info --json for pre-checks.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_run.h"
#include "tests/support/shared_data.h"

namespace fs = std::filesystem;

namespace {

using fba::test::CliRun;
CliRun run(const std::string& args) { return fba::test::run_fbaplayer(args); }

const std::string kJoy = (fba::test::source_dir() / "samples/streams/joy.fap").string();  // 108 frames at 25 fps

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fba_test_cli_batch_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Frame files in a folder, by name; each must be a whole PNG (signature and IEND trailer).
std::map<std::string, std::string> frames_in(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) != 0) continue;
    const std::string png = slurp(e.path());
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << e.path();
    EXPECT_TRUE(png.size() >= 12 && png.compare(png.size() - 8, 4, "IEND") == 0) << e.path() << " is cut short";
    out[name] = png;
  }
  return out;
}

// Starts fbaplayer with `args` (no shell), output to /dev/null; returns its pid.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* devnull = std::fopen("/dev/null", "w");
    if (devnull) {
      ::dup2(::fileno(devnull), 1);
      ::dup2(::fileno(devnull), 2);
    }
    fba::test::exec_fbaplayer(args);
  }
  return pid;
}

// Waits until `dir` holds at least `n` frame files (or 120 s pass); false on timeout or early exit.
bool wait_for_frames(pid_t pid, const fs::path& dir, int n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return false;  // finished before we could kill it
    std::error_code ec;
    int count = 0;
    for (const auto& e : fs::directory_iterator(dir, ec))
      count += e.path().extension() == ".png" && e.path().filename().string().rfind("frame_", 0) == 0;
    if (count >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int st = 0;
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << "the render ended before it was killed";
}

TEST(CliBatch, RenderKilledMidwayLeavesNoFrameFolderAndKeepsAnOldOne) {
  const fs::path d = fresh_dir("kill");
  const fs::path frames = d / "frames";
  const std::vector<std::string> render = {"render", kJoy, "-o", frames.string(), "--size", "48x48", "--threads", "1",
                                           "--quiet", "--sheet", (frames / "sheet.png").string()};
  // 1. No folder before: killed after a few frames, nothing appears under the output names.
  pid_t pid = spawn(render);
  const fs::path temp = d / ("frames.tmp-" + std::to_string(pid));
  ASSERT_TRUE(wait_for_frames(pid, temp, 5)) << "no frames appeared in " << temp;
  kill_and_reap(pid);
  EXPECT_FALSE(fs::exists(frames)) << "a killed render left a partial frame folder";
  EXPECT_TRUE(fs::is_directory(temp)) << "the frames were expected in the temporary folder";

  // 2. A complete run: 108 frames and the sheet inside the folder.
  CliRun r = run("render " + q(kJoy) + " -o " + q(frames) + " --size 48x48 --threads 1 --quiet --sheet " +
                 q(frames / "sheet.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto complete = frames_in(frames);
  EXPECT_EQ(complete.size(), 108u);
  EXPECT_TRUE(fs::is_regular_file(frames / "sheet.png"));
  { std::ofstream(frames / "notes.txt") << "mine\n"; }

  // 3. Killed while replacing it: the old folder stays exactly as it was.
  std::vector<std::string> bigger = render;
  bigger[5] = "64x64";
  pid = spawn(bigger);
  const fs::path temp2 = d / ("frames.tmp-" + std::to_string(pid));
  ASSERT_TRUE(wait_for_frames(pid, temp2, 5));
  kill_and_reap(pid);
  EXPECT_TRUE(frames_in(frames) == complete) << "the old frames changed although the new render was killed";
  EXPECT_EQ(slurp(frames / "notes.txt"), "mine\n");

  // 4. Replaced by a shorter render: stale frames go, the user's file stays, the new sheet is there.
  const std::string old_sheet = slurp(frames / "sheet.png");
  r = run("render " + q(kJoy) + " -o " + q(frames) + " --size 64x64 --threads 1 --quiet --frames 0:9 --sheet " +
          q(frames / "sheet.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(frames_in(frames).size(), 10u);
  EXPECT_EQ(slurp(frames / "notes.txt"), "mine\n");
  EXPECT_NE(slurp(frames / "sheet.png"), old_sheet);
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "frames" || name == temp.filename().string() || name == temp2.filename().string())
        << "left behind: " << name;
  }
  fs::remove_all(d);
}

TEST(CliBatch, ExportKilledAtAnyTimeLeavesNothingOrAWholeFile) {
  // A kill may land before the rename (no file may appear), or after it while the process is still exiting
  // (then the file must be whole): what must never be seen is a partial file under the output name.
  const fs::path d = fresh_dir("export");
  const fs::path out = d / "joy.glb";
  int killed_before_output = 0;
  for (int ms : {50, 200, 400, 700, 1000, 1500}) {
    fs::remove(out);
    const pid_t pid = spawn({"export", kJoy, "-o", out.string()});
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    ::kill(pid, SIGKILL);
    int st = 0;
    ASSERT_EQ(::waitpid(pid, &st, 0), pid);
    if (!WIFSIGNALED(st)) {
      ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "export exited with " << st;
    }
    if (!fs::exists(out)) {
      EXPECT_TRUE(WIFSIGNALED(st)) << "export exited 0 after " << ms << " ms without writing " << out;
      ++killed_before_output;
      continue;
    }
    const std::string glb = slurp(out);
    ASSERT_GE(glb.size(), 12u) << "killed after " << ms << " ms: " << out << " is truncated";
    EXPECT_EQ(glb.substr(0, 4), "glTF");
    const std::uint32_t length = static_cast<unsigned char>(glb[8]) | static_cast<unsigned char>(glb[9]) << 8 |
                                 static_cast<unsigned char>(glb[10]) << 16 |
                                 static_cast<std::uint32_t>(static_cast<unsigned char>(glb[11])) << 24;
    EXPECT_EQ(length, glb.size()) << "after " << ms << " ms the GLB header's length differs from the file's";
  }
  EXPECT_GT(killed_before_output, 0) << "every export wrote its file before the kill: nothing was tested";
  fs::remove_all(d);
}

TEST(CliBatch, SkipExistingSkipsOnlyWhenEveryOutputIsThere) {
  const fs::path d = fresh_dir("skip");
  const fs::path fba = d / "joy.fba", fap = d / "joy.fap", canon = d / "canon.fap", glb = d / "joy.glb";
  const fs::path frames = d / "frames", sheet = d / "sheet.png";
  const std::vector<std::pair<std::string, fs::path>> commands = {
      {"encode " + q(kJoy) + " -o " + q(fba), fba},
      {"decode " + q(fba) + " -o " + q(fap), fap},
      {"convert " + q(kJoy) + " " + q(canon), canon},
      {"export " + q(kJoy) + " -o " + q(glb) + " --frames 0:9", glb},
      {"render " + q(kJoy) + " -o " + q(frames) + " --sheet " + q(sheet) + " --size 32x32 --frames 0:3 --quiet", sheet},
  };
  for (const auto& [cmd, out] : commands) {
    CliRun r = run(cmd + " --skip-existing");
    ASSERT_EQ(r.code, 0) << cmd << ": " << r.out;
    EXPECT_EQ(r.out.find("skipped"), std::string::npos) << cmd << " skipped although its output was missing";
    ASSERT_TRUE(fs::exists(out)) << cmd;
    const auto stamp = fs::last_write_time(out);
    const std::string bytes = slurp(out);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    r = run(cmd + " --skip-existing");
    EXPECT_EQ(r.code, 0) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("skipped "), std::string::npos) << cmd << ": " << r.out;
    EXPECT_TRUE(fs::last_write_time(out) == stamp && slurp(out) == bytes) << cmd << " rewrote its output";
  }
  // render needs all of its outputs: without the sheet it renders again.
  fs::remove(sheet);
  CliRun r = run(std::get<0>(commands.back()) + " --skip-existing");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("skipped"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(sheet));
  EXPECT_EQ(frames_in(frames).size(), 4u);
  // Skipping does not read the input (a batch resumes fast).
  r = run("export " + q(d / "gone.fap") + " -o " + q(glb) + " --skip-existing");
  EXPECT_EQ(r.code, 0) << r.out;
  fs::remove_all(d);
}

TEST(CliBatch, ExitCodesSayWhatHappened) {
  const fs::path d = fresh_dir("codes");
  const fs::path bad = d / "bad.fap";
  { std::ofstream(bad) << "2.1 x 25 1\n0 0 1\n"; }
  const fs::path out = d / "out";
  for (const std::string cmd : {"render", "export", "decode", "encode", "convert", "info"}) {
    const std::string o = cmd == "convert" ? " " + q(out)
                          : cmd == "info"  ? ""
                          : cmd == "export" ? " -o " + q(d / "out.glb")
                                            : " -o " + q(out);
    EXPECT_EQ(run(cmd + " " + q(bad) + o).code, 1) << cmd << " on a malformed input";
    EXPECT_EQ(run(cmd + " " + q(d / "missing.fap") + o).code, 1) << cmd << " on a missing input";
    EXPECT_EQ(run(cmd + " " + q(kJoy) + o + " --no-such-option").code, 2) << cmd << " with an unknown option";
    EXPECT_EQ(run(cmd).code, 2) << cmd << " without arguments";
  }
  EXPECT_EQ(run("render " + q(kJoy) + " -o " + q(out) + " --size 7").code, 2);
  EXPECT_EQ(run("render " + q(kJoy) + " -o " + q(out) + " --frames 500:600").code, 1) << "past this stream's end";
  EXPECT_EQ(run("export " + q(kJoy) + " -o " + q(d / "x.png")).code, 2);
  EXPECT_EQ(run("encode " + q(kJoy) + " -o " + q(d / "x.fba") + " --quant 99").code, 2);
  EXPECT_EQ(run("decode " + q(kJoy) + " -o " + q(d / "x.fap")).code, 1) << "a text stream given to decode";
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().filename(), "bad.fap") << "left behind: " << e.path();
  fs::remove_all(d);
}

nlohmann::json info_json(const std::string& path, int expect_code) {
  CliRun r = run("info --json " + path + " 2>/dev/null");
  EXPECT_EQ(r.code, expect_code) << r.out;
  return nlohmann::json::parse(r.out);
}

TEST(CliBatch, InfoJsonForPreChecks) {
  nlohmann::json j = info_json(q(kJoy), 0);
  EXPECT_EQ(j["file"], kJoy);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["kind"], "fap");
  EXPECT_EQ(j["frames"], 108);
  EXPECT_EQ(j["last_frame"], 107);
  EXPECT_DOUBLE_EQ(j["frame_rate"].get<double>(), 25.0);
  EXPECT_NEAR(j["duration"].get<double>(), 108 / 25.0, 1e-9);
  EXPECT_EQ(j["fap"], true);
  EXPECT_EQ(j["bap"], false);
  EXPECT_TRUE(j["error"].is_null());
  // joy.fap uses the FAPs of its mask lines: read them ourselves.
  std::set<int> used;
  {
    std::ifstream in(kJoy);
    std::string line;
    std::getline(in, line);  // header
    for (int k = 0; std::getline(in, line); ++k) {
      if (line.empty() || line[0] == '#' || k % 2) continue;
      int n = 0;
      for (char c : line)
        if (c == '0' || c == '1') {
          ++n;
          if (c == '1') used.insert(n);
        }
    }
  }
  EXPECT_EQ(j["faps_used"].get<std::set<int>>(), used);

  const fs::path d = fresh_dir("info");
  const fs::path bad = d / "bad.fap";
  { std::ofstream(bad) << "2.1 x 25 1\n0 0 1\n"; }
  j = info_json(q(bad), 1);
  EXPECT_EQ(j["ok"], false);
  EXPECT_NE(j["error"].get<std::string>().find(bad.string() + ":2:"), std::string::npos) << j.dump();
  // Several files: one line each, exit 1 when any is rejected.
  CliRun r = run("info --json " + q(kJoy) + " " + q(bad) + " " + q(d / "missing.fap") + " 2>/dev/null");
  EXPECT_EQ(r.code, 1);
  std::vector<nlohmann::json> lines;
  size_t start = 0;
  for (size_t nl; (nl = r.out.find('\n', start)) != std::string::npos; start = nl + 1)
    lines.push_back(nlohmann::json::parse(r.out.substr(start, nl - start)));
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_EQ(lines[0]["ok"], true);
  EXPECT_EQ(lines[1]["ok"], false);
  EXPECT_EQ(lines[2]["ok"], false);
  EXPECT_NE(lines[2]["error"].get<std::string>().find("cannot open"), std::string::npos);
  fs::remove_all(d);
}

TEST(CliBatch, InfoJsonOnTheRealStreams) {
  FBA_REQUIRE_SHARED();
  // Frame counts and parts as ../shared/conformance/fba/README.md states them.
  const std::map<std::string, std::pair<int, std::string>> expected = {
      {"audio_en.lproj_enter-location.FBA", {98, "fap"}}, {"audio_es.lproj_vote-unlock.FBA", {45, "fap"}},
      {"angry_0.fba", {102, "fap+bap"}},  {"partial_0.fba", {123, "fap+bap"}},
      {"thinking_0.fba", {116, "fap+bap"}}, {"yes_0.fba", {58, "fap+bap"}},
      {"headmotion_long.fba", {2253, "fap"}}, {"perfumist_basicMotion.FBA", {321, "bap"}}};
  const fs::path streams = fba::test::shared_dir() / "conformance/fba/streams";
  for (const auto& [name, want] : expected) {
    const nlohmann::json j = info_json(q(streams / name), 0);
    EXPECT_EQ(j["kind"], "fba") << name;
    EXPECT_EQ(j["frames"], want.first) << name;
    const std::string parts = j["fap"].get<bool>() && j["bap"].get<bool>() ? "fap+bap" : j["fap"].get<bool>() ? "fap" : "bap";
    EXPECT_EQ(parts, want.second) << name;
    EXPECT_DOUBLE_EQ(j["frame_rate"].get<double>(), name.find("perfumist") != std::string::npos ? 30.0 : 25.0) << name;
  }
}

}  // namespace
