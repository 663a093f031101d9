// Output commit for the file-writing sub-commands (see cli_outputs.h).
//
// Why a swap and not "delete the old folder, rename the new one": between the
// two steps a reader (or a batch's completeness check) would see no folder, and
// a kill there would lose the old frames without the new ones. RENAME_EXCHANGE
// swaps both names in one step. Based on: Linux rename(2), RENAME_EXCHANGE.
#include "player/cli/cli_outputs.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace fba::player {
namespace {

namespace fs = std::filesystem;

fs::path normal_absolute(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec).lexically_normal();
  if (ec) a = fs::path(p).lexically_normal();
  if (a.filename().empty() && a.has_parent_path() && a != a.root_path()) a = a.parent_path();  // "out/" -> "out"
  return a;
}

// `inner` is `outer` or lies below it (both normal absolute paths).
bool is_within(const fs::path& inner, const fs::path& outer) {
  const fs::path rel = inner.lexically_relative(outer);
  return !rel.empty() && *rel.begin() != "..";
}

// frame_NNNNN.png, as render writes them.
bool is_frame_file(const std::string& name) {
  if (name.size() < 11 || name.rfind("frame_", 0) != 0 || name.compare(name.size() - 4, 4, ".png") != 0) return false;
  for (size_t i = 6; i + 4 < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return false;
  return true;
}

}  // namespace

bool skip_existing(const ParsedArgs& args, const std::string& input, const std::vector<std::string>& outputs) {
  if (!args.has("skip-existing")) return false;
  std::error_code ec;
  for (const std::string& o : outputs)
    if (!o.empty() && !fs::exists(o, ec)) return false;
  std::printf("skipped %s: outputs exist\n", input.c_str());
  return true;
}

StagedDir::~StagedDir() { abandon(); }

Status StagedDir::open(const std::string& dir) {
  abandon();
  const fs::path target = normal_absolute(dir);
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    return Status::error(Errc::kIoError, dir + ": exists and is not a folder");
  final_ = target.string();
  const fs::path cwd = fs::current_path(ec);
  in_place_ = target == target.root_path() || (!ec && is_within(cwd, target));
  if (in_place_) {
    fs::create_directories(target, ec);
    if (!fs::is_directory(target, ec))
      return Status::error(Errc::kIoError, dir + ": cannot create folder: " + ec.message());
    temp_ = final_;
    return Status::success();
  }
  fs::create_directories(target.parent_path(), ec);
  const fs::path temp = target.parent_path() / (target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(temp, ec);  // a leftover of a killed run with our pid
  if (!fs::create_directory(temp, ec))
    return Status::error(Errc::kIoError, temp.string() + ": cannot create folder: " + ec.message());
  temp_ = temp.string();
  return Status::success();
}

Status StagedDir::stage(const std::string& file, std::string* staged) const {
  *staged = file;
  if (in_place_ || temp_.empty() || file.empty()) return Status::success();
  const fs::path f = normal_absolute(file);
  if (!is_within(f, final_)) return Status::success();
  const fs::path rel = f.lexically_relative(final_);
  if (rel == ".") return Status::error(Errc::kIoError, file + ": is the output folder itself");
  const fs::path inside = fs::path(temp_) / rel;
  std::error_code ec;
  fs::create_directories(inside.parent_path(), ec);
  if (ec) return Status::error(Errc::kIoError, inside.parent_path().string() + ": cannot create folder: " + ec.message());
  *staged = inside.string();
  return Status::success();
}

Status StagedDir::commit() {
  if (temp_.empty()) return Status::error(Errc::kIoError, final_ + ": folder not open");
  if (in_place_) {
    temp_.clear();
    return Status::success();
  }
  std::error_code ec;
  const fs::path target = final_;
  if (!fs::exists(target, ec)) {
    fs::rename(temp_, target, ec);
    if (ec) {
      const std::string why = ec.message();
      abandon();
      return Status::error(Errc::kIoError, final_ + ": cannot rename the finished folder into place: " + why);
    }
    temp_.clear();
    return Status::success();
  }
  // Swap: afterwards `old` holds what was in the folder before.
  fs::path old = temp_;
  if (::renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0) {
    old = final_ + ".old-" + std::to_string(::getpid());
    fs::remove_all(old, ec);
    fs::rename(target, old, ec);
    if (!ec) {
      fs::rename(temp_, target, ec);
      std::error_code back;
      if (ec) fs::rename(old, target, back);  // put the old folder back
    }
    if (ec) {
      const std::string why = ec.message();
      abandon();
      return Status::error(Errc::kIoError, final_ + ": cannot replace the folder: " + why);
    }
  }
  temp_.clear();
  // Keep what this run did not make and what is not a stale frame (e.g. a sound file).
  for (const fs::directory_entry& e : fs::directory_iterator(old, ec)) {
    const std::string name = e.path().filename().string();
    std::error_code ec2;
    if (is_frame_file(name) || fs::exists(target / name, ec2)) continue;
    fs::rename(e.path(), target / name, ec2);
  }
  fs::remove_all(old, ec);
  return Status::success();
}

void StagedDir::abandon() {
  if (!temp_.empty() && !in_place_) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
  temp_.clear();
}

}  // namespace fba::player
