// Based on: ffmpeg's rawvideo demuxer (-f rawvideo -pix_fmt rgba -s WxH
// -framerate R -i pipe:0) and libx264 encoder options; POSIX posix_spawn with
// file actions to connect the pipe and the log, waitpid for the exit status.
#include "player/render/video.h"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace fba::player {
namespace {

bool is_executable(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string format_rate(double r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", r);
  return buf;
}

}  // namespace

Status find_ffmpeg(std::string* path) {
  if (const char* env = std::getenv("FBA_FFMPEG"); env && *env) {
    if (is_executable(env)) {
      *path = env;
      return Status::success();
    }
    return Status::error(Errc::kIoError,
                         std::string("FBA_FFMPEG is set to '") + env + "', which is not an executable file");
  }
  const char* env_path = std::getenv("PATH");
  std::stringstream dirs(env_path ? env_path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/ffmpeg";
    if (is_executable(candidate)) {
      *path = candidate;
      return Status::success();
    }
  }
  return Status::error(Errc::kIoError,
                       "ffmpeg not found on PATH (needed for --video): install it "
                       "(Debian/Ubuntu: sudo apt-get install ffmpeg; macOS: brew install ffmpeg), "
                       "or set FBA_FFMPEG to its path, or leave out --video");
}

VideoWriter::~VideoWriter() { abandon(); }

Status VideoWriter::open(const VideoOptions& options) {
  abandon();
  if (options.width < 1 || options.height < 1)
    return Status::error(Errc::kInvalidArgument, "video: frame size must be positive");
  if (!(options.frame_rate > 0.0) || options.frame_rate > 1000.0)
    return Status::error(Errc::kInvalidArgument, "video: frame rate must be in (0, 1000] frames/s");
  std::string ffmpeg;
  Status s = find_ffmpeg(&ffmpeg);
  if (!s) return s;
  if (!options.audio_path.empty()) {
    std::ifstream probe(options.audio_path, std::ios::binary);
    if (!probe) return Status::error(Errc::kIoError, options.audio_path + ": cannot open audio file");
  }
  options_ = options;
  temp_path_ = options.path + ".tmp-" + std::to_string(::getpid()) + ".mp4";
  log_path_ = options.path + ".tmp-" + std::to_string(::getpid()) + ".log";
  frames_ = 0;
  failed_ = false;

  const std::string size = std::to_string(options.width) + "x" + std::to_string(options.height);
  std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size,
                                   "-framerate", format_rate(options.frame_rate), "-i", "pipe:0"};
  if (!options.audio_path.empty()) {
    args.insert(args.end(), {"-i", options.audio_path, "-map", "0:v:0", "-map", "1:a:0"});
  }
  args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset",
                           "veryfast", "-crf", "18", "-pix_fmt", "yuv420p"});
  if (!options.audio_path.empty()) args.insert(args.end(), {"-c:a", "aac", "-b:a", "160k"});
  args.insert(args.end(), {"-movflags", "+faststart", "-f", "mp4", temp_path_});

  int fds[2];
  if (::pipe(fds) != 0)
    return Status::error(Errc::kIoError, std::string("video: cannot create a pipe: ") + std::strerror(errno));
  ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    std::remove(log_path_.c_str());
    return Status::error(Errc::kIoError, "video: cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  pid_ = pid;
  fd_ = fds[1];
  // A dying ffmpeg must surface as an EPIPE error from write(), not kill us.
  std::signal(SIGPIPE, SIG_IGN);
  return Status::success();
}

Status VideoWriter::write(const fba::Image& frame) {
  if (pid_ <= 0) return Status::error(Errc::kIoError, "video: not open");
  if (frame.width != options_.width || frame.height != options_.height ||
      frame.rgba.size() != static_cast<std::size_t>(frame.width) * frame.height * 4)
    return Status::error(Errc::kInvalidArgument, "video: frame size differs from the video's");
  if (failed_) return Status::error(Errc::kIoError, options_.path + ": ffmpeg stopped reading frames");
  const std::uint8_t* p = frame.rgba.data();
  std::size_t left = frame.rgba.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      return Status::error(Errc::kIoError,
                           options_.path + ": ffmpeg stopped reading frames: " + log_tail());
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
  return Status::success();
}

std::string VideoWriter::log_tail() const {
  std::ifstream in(log_path_);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last.empty() ? "(ffmpeg printed nothing)" : last;
}

Status VideoWriter::finish(bool keep) {
  if (pid_ <= 0) return Status::error(Errc::kIoError, "video: not open");
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!keep) ::kill(pid_, SIGTERM);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  Status result = Status::success();
  if (keep) {
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || failed_) {
      result = Status::error(Errc::kIoError, options_.path + ": ffmpeg failed: " + log_tail());
    } else if (std::rename(temp_path_.c_str(), options_.path.c_str()) != 0) {
      result = Status::error(Errc::kIoError, options_.path + ": cannot rename into place: " +
                                                 std::strerror(errno));
    }
  }
  std::remove(temp_path_.c_str());
  std::remove(log_path_.c_str());
  return result;
}

Status VideoWriter::close() { return finish(true); }

void VideoWriter::abandon() {
  if (pid_ > 0) (void)finish(false);  // abandoning: nothing to report to
}

}  // namespace fba::player
