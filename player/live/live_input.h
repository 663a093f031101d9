// LiveInput: a live byte stream (standard input, a TCP connection to a sender,
// or one client accepted on a listening TCP port) relayed by a thread of its
// own into a pipe that the stream decoders read as a file.
//
// Why a relay: the decoders (codec/fba_decoder.h, codec/fap_text.h) read a
// path; the stream's kind must be known before one is chosen, and sniffing
// consumes bytes a pipe or socket cannot give back. The relay reads what has
// arrived (poll + read, never waiting for a full buffer), keeps the first bytes
// until the kind is known (codec::sniff_stream_bytes), then passes everything
// on unchanged. The end of the input closes the pipe (the decoder sees the end
// of its file); stop() ends the relay at any time, even while it waits for a
// client or for data.
//
// Addresses: "-" (standard input), "tcp://HOST:PORT" (connect, IPv4 or IPv6,
// HOST a name or an address), or a port to listen on (all interfaces, one
// client; 0 picks a free port, see port()). Errors (Status, kIoError): the
// address does not parse (kInvalidArgument), cannot connect, cannot listen,
// a read error of the input.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "codec/fap_source.h"
#include "fba/standard/status.h"

namespace fba::player {

struct LiveAddress {
  enum class Kind { kStdin, kConnect, kListen };
  Kind kind = Kind::kStdin;
  std::string host;  // kConnect
  int port = 0;      // kConnect, kListen (0: any free port)
  std::string name;  // for messages: "-" -> "stdin", "tcp://HOST:PORT", "tcp://*:PORT"
};

// True when IN names a live input ("-" or "tcp://...").
bool is_live_input(const std::string& in);
// Parses "-" or "tcp://HOST:PORT" ([v6]:PORT accepted). Errors: kInvalidArgument.
Status parse_live_address(const std::string& in, LiveAddress* out);

class LiveInput {
 public:
  LiveInput() = default;
  ~LiveInput();
  LiveInput(const LiveInput&) = delete;
  LiveInput& operator=(const LiveInput&) = delete;

  // Connects, or binds and listens (the accept happens on the relay thread),
  // and starts the relay. Errors: kIoError (cannot connect / bind / listen).
  Status start(const LiveAddress& address);
  // The listening port (kListen, after start()).
  int port() const { return port_; }
  const std::string& name() const { return address_.name; }

  // Blocks until the stream's kind is known from its first bytes. Errors:
  // kSyntax (neither text nor binary, or empty input), kIoError, or
  // kTruncated when stop() came first.
  Status wait_kind(codec::StreamKind* kind);
  // The file the decoder opens: the read end of the relay pipe ("/dev/fd/N").
  std::string pipe_path() const;
  // Bytes relayed so far.
  std::uint64_t bytes() const;
  // The input's own error (a read error), ok at a clean end.
  Status status() const;

  // Ends the relay (the decoder then sees the end of its input) and joins it.
  void stop();

 private:
  void relay();

  LiveAddress address_;
  int source_fd_ = -1;   // stdin, the connected socket, or the accepted client
  int listen_fd_ = -1;
  int pipe_read_ = -1, pipe_write_ = -1;
  int stop_read_ = -1, stop_write_ = -1;
  int port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable kind_known_;
  bool have_kind_ = false;
  codec::StreamKind kind_ = codec::StreamKind::kFapText;
  Status kind_status_;
  Status status_;
  std::uint64_t bytes_ = 0;
};

}  // namespace fba::player
