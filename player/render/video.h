// VideoWriter: pipes RGBA frames into an ffmpeg child process that encodes an
// H.264 MP4 (libx264, yuv420p, CRF 18, +faststart), optionally muxing an audio
// file (re-encoded to AAC; the video is not cut to the audio's length, nor the
// audio to the video's).
//
// ffmpeg is found as $FBA_FFMPEG when set, else "ffmpeg" on $PATH. It writes to
// "<path>.tmp-<pid>.mp4" beside the target; close() waits for it and renames
// the file into place only when ffmpeg succeeded, so a failed run leaves no
// partial video. open() sets SIGPIPE to SIG_IGN for the process (a dead
// ffmpeg then shows as an error from write()). Odd frame sizes are padded by one pixel (yuv420p needs even
// sizes). ffmpeg's own messages go to a log file beside the target and are
// quoted in the error when it fails.
#pragma once

#include <cstdio>
#include <string>
#include <sys/types.h>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

struct VideoOptions {
  std::string path;        // output .mp4
  int width = 0;           // frame size, pixels
  int height = 0;
  double frame_rate = 25;  // frames per second, > 0
  std::string audio_path;  // optional audio input (any format ffmpeg reads, e.g. .wav)
};

// Locates ffmpeg. Errors: kIoError with an installation hint when it is missing.
Status find_ffmpeg(std::string* path);

class VideoWriter {
 public:
  VideoWriter() = default;
  ~VideoWriter();  // abandons an unfinished video (kills ffmpeg, removes temporaries)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Starts ffmpeg. Errors: kIoError (ffmpeg missing, with how to install it;
  // audio file missing; cannot start), kInvalidArgument (size, rate).
  Status open(const VideoOptions& options);
  // Sends one frame (width x height RGBA). Errors: kInvalidArgument for a
  // frame of another size, kIoError when ffmpeg stopped reading.
  Status write(const fba::Image& frame);
  // Ends the stream, waits for ffmpeg, moves the file into place. Errors:
  // kIoError quoting ffmpeg's last message.
  Status close();
  // Stops without producing a file.
  void abandon();

  bool is_open() const { return pid_ > 0; }
  std::int64_t frames_written() const { return frames_; }

 private:
  Status finish(bool keep);
  std::string log_tail() const;

  VideoOptions options_;
  std::string temp_path_, log_path_;
  pid_t pid_ = -1;
  int fd_ = -1;  // write end of ffmpeg's stdin
  std::int64_t frames_ = 0;
  bool failed_ = false;
};

}  // namespace fba::player
