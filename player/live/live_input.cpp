// Based on: POSIX poll(2)/read(2)/pipe(2) and getaddrinfo(3) (the usual
// relay-thread-with-a-stop-pipe pattern: the thread waits on the input and on
// a pipe that stop() writes to, so no blocking call can outlive stop()).
#include "player/live/live_input.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace fba::player {
namespace {

constexpr std::size_t kSniffBytes = 4096;  // as codec::sniff_stream_kind

Status io_error(const std::string& name, const std::string& what) {
  return Status::error(Errc::kIoError, name + ": " + what + ": " + std::strerror(errno));
}

void close_fd(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

// Enough bytes to tell the kind: 4 for a start code, else the first character
// outside comments and blanks.
bool can_sniff(const std::vector<unsigned char>& head) {
  if (head.size() >= kSniffBytes) return true;
  if (head.size() >= 4 && head[0] == 0) return true;
  bool comment = false;
  for (unsigned char c : head) {
    if (comment) {
      comment = c != '\n';
    } else if (c == '#') {
      comment = true;
    } else if (c != ' ' && c != '\t' && c != '\r' && c != '\n' && c != '\f' && c != '\v') {
      return c != 0 || head.size() >= 4;
    }
  }
  return false;
}

}  // namespace

bool is_live_input(const std::string& in) { return in == "-" || in.rfind("tcp://", 0) == 0; }

Status parse_live_address(const std::string& in, LiveAddress* out) {
  *out = LiveAddress{};
  if (in == "-") {
    out->kind = LiveAddress::Kind::kStdin;
    out->name = "stdin";
    return Status::success();
  }
  const auto bad = [&] {
    return Status::error(Errc::kInvalidArgument, "'" + in + "': a live input is '-' or tcp://HOST:PORT");
  };
  if (in.rfind("tcp://", 0) != 0) return bad();
  std::string rest = in.substr(6);
  std::string host, port;
  if (!rest.empty() && rest[0] == '[') {
    const auto close = rest.find(']');
    if (close == std::string::npos || close + 1 >= rest.size() || rest[close + 1] != ':') return bad();
    host = rest.substr(1, close - 1);
    port = rest.substr(close + 2);
  } else {
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) return bad();
    host = rest.substr(0, colon);
    port = rest.substr(colon + 1);
  }
  if (host.empty() || port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos)
    return bad();
  const int p = std::stoi(port);
  if (p < 1 || p > 65535) return bad();
  out->kind = LiveAddress::Kind::kConnect;
  out->host = host;
  out->port = p;
  out->name = in;
  return Status::success();
}

LiveInput::~LiveInput() { stop(); }

Status LiveInput::start(const LiveAddress& address) {
  address_ = address;
  switch (address.kind) {
    case LiveAddress::Kind::kStdin:
      source_fd_ = STDIN_FILENO;
      break;
    case LiveAddress::Kind::kConnect: {
      addrinfo hints{};
      hints.ai_family = AF_UNSPEC;
      hints.ai_socktype = SOCK_STREAM;
      addrinfo* list = nullptr;
      const int rc = ::getaddrinfo(address.host.c_str(), std::to_string(address.port).c_str(), &hints, &list);
      if (rc != 0)
        return Status::error(Errc::kIoError, address.name + ": cannot resolve " + address.host + ": " +
                                                 ::gai_strerror(rc));
      int last_errno = 0;
      for (addrinfo* a = list; a && source_fd_ < 0; a = a->ai_next) {
        const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
        if (fd < 0) continue;
        if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
          source_fd_ = fd;
        } else {
          last_errno = errno;
          ::close(fd);
        }
      }
      ::freeaddrinfo(list);
      if (source_fd_ < 0) {
        errno = last_errno;
        return io_error(address.name, "cannot connect");
      }
      break;
    }
    case LiveAddress::Kind::kListen: {
      address_.name = "tcp://*:" + std::to_string(address.port);
      listen_fd_ = ::socket(AF_INET6, SOCK_STREAM | SOCK_CLOEXEC, 0);
      bool v6 = listen_fd_ >= 0;
      if (!v6) listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
      if (listen_fd_ < 0) return io_error(address_.name, "cannot create a socket");
      const int one = 1, zero = 0;
      ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      int rc;
      if (v6) {
        ::setsockopt(listen_fd_, IPPROTO_IPV6, IPV6_V6ONLY, &zero, sizeof zero);  // also IPv4 clients
        sockaddr_in6 sa{};
        sa.sin6_family = AF_INET6;
        sa.sin6_addr = in6addr_any;
        sa.sin6_port = htons(static_cast<std::uint16_t>(address.port));
        rc = ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
      } else {
        sockaddr_in sa{};
        sa.sin_family = AF_INET;
        sa.sin_addr.s_addr = htonl(INADDR_ANY);
        sa.sin_port = htons(static_cast<std::uint16_t>(address.port));
        rc = ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
      }
      if (rc != 0 || ::listen(listen_fd_, 1) != 0) {
        const Status s = io_error(address_.name, "cannot listen");
        close_fd(&listen_fd_);
        return s;
      }
      sockaddr_storage bound{};
      socklen_t len = sizeof bound;
      ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &len);
      port_ = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                                : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
      address_.name = "tcp://*:" + std::to_string(port_);
      break;
    }
  }
  int p[2], q[2];
  if (::pipe2(p, O_CLOEXEC) != 0) return io_error(address_.name, "cannot create a pipe");
  if (::pipe2(q, O_CLOEXEC) != 0) {
    ::close(p[0]);
    ::close(p[1]);
    return io_error(address_.name, "cannot create a pipe");
  }
  pipe_read_ = p[0];
  pipe_write_ = p[1];
  stop_read_ = q[0];
  stop_write_ = q[1];
  // The relay never blocks in write(): it polls the pipe together with the stop pipe.
  ::fcntl(pipe_write_, F_SETFL, ::fcntl(pipe_write_, F_GETFL) | O_NONBLOCK);
  thread_ = std::thread([this] { relay(); });
  return Status::success();
}

std::string LiveInput::pipe_path() const { return "/dev/fd/" + std::to_string(pipe_read_); }

std::uint64_t LiveInput::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

Status LiveInput::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

Status LiveInput::wait_kind(codec::StreamKind* kind) {
  std::unique_lock<std::mutex> lock(mutex_);
  kind_known_.wait(lock, [&] { return have_kind_; });
  *kind = kind_;
  return kind_status_;
}

void LiveInput::relay() {
  std::vector<unsigned char> head;  // bytes kept until the kind is known
  std::vector<unsigned char> pending;
  std::vector<unsigned char> buffer(64 * 1024);
  bool sniffed = false, input_done = false, stopped = false;
  Status error;

  // One client on a listening socket.
  if (listen_fd_ >= 0) {
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {stop_read_, POLLIN, 0}};
    for (;;) {
      const int rc = ::poll(fds, 2, -1);
      if (rc < 0 && errno == EINTR) continue;
      if (rc < 0 || (fds[1].revents & (POLLIN | POLLHUP))) {
        stopped = true;
        break;
      }
      if (fds[0].revents & POLLIN) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
        if (fd >= 0) {
          source_fd_ = fd;
          break;
        }
      }
    }
    close_fd(&listen_fd_);
  }

  while (!stopped && !(input_done && pending.empty())) {
    pollfd fds[3];
    int n = 0;
    fds[n++] = {stop_read_, POLLIN, 0};
    const bool want_read = !input_done && pending.size() < buffer.size();
    const int read_at = want_read ? n : -1;
    if (want_read) fds[n++] = {source_fd_, POLLIN, 0};
    const int write_at = !pending.empty() ? n : -1;
    if (!pending.empty()) fds[n++] = {pipe_write_, POLLOUT, 0};
    const int rc = ::poll(fds, static_cast<nfds_t>(n), -1);
    if (rc < 0) {
      if (errno == EINTR) continue;
      error = io_error(address_.name, "poll");
      break;
    }
    if (fds[0].revents) {
      stopped = true;
      break;
    }
    if (read_at >= 0 && fds[read_at].revents) {
      const ssize_t got = ::read(source_fd_, buffer.data(), buffer.size());
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) {
        error = io_error(address_.name, "read error");
        input_done = true;
      } else if (got == 0) {
        input_done = true;
      } else {
        std::lock_guard<std::mutex> lock(mutex_);
        bytes_ += static_cast<std::uint64_t>(got);
      }
      if (got > 0) {
        if (sniffed) {
          pending.insert(pending.end(), buffer.begin(), buffer.begin() + got);
        } else {
          head.insert(head.end(), buffer.begin(), buffer.begin() + got);
        }
      }
      if (!sniffed && (input_done || can_sniff(head))) {
        codec::StreamKind kind = codec::StreamKind::kFapText;
        Status s = error.ok() ? codec::sniff_stream_bytes(head.data(), head.size(), address_.name, &kind) : error;
        if (s.ok() && head.empty()) s = Status::error(Errc::kSyntax, address_.name + ": empty input");
        {
          std::lock_guard<std::mutex> lock(mutex_);
          have_kind_ = true;
          kind_ = kind;
          kind_status_ = s;
          kind_known_.notify_all();
        }
        sniffed = true;
        if (!s.ok()) break;
        pending.swap(head);
      }
    }
    if (write_at >= 0 && (fds[write_at].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t put = ::write(pipe_write_, pending.data(), pending.size());
      if (put > 0) {
        pending.erase(pending.begin(), pending.begin() + put);
      } else if (put < 0 && errno != EAGAIN && errno != EINTR) {
        break;  // the reader is gone
      }
    }
  }
  if (source_fd_ >= 0 && source_fd_ != STDIN_FILENO) close_fd(&source_fd_);
  close_fd(&pipe_write_);  // the decoder sees the end of its input
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error.ok() && status_.ok()) status_ = error;
  if (!have_kind_) {  // ended before the kind was known
    have_kind_ = true;
    kind_status_ = stopped ? Status::error(Errc::kTruncated, address_.name + ": stopped before any data") : error;
    kind_known_.notify_all();
  }
}

void LiveInput::stop() {
  if (thread_.joinable()) {
    const char c = 1;
    [[maybe_unused]] const ssize_t w = ::write(stop_write_, &c, 1);
    thread_.join();
  }
  close_fd(&listen_fd_);
  close_fd(&pipe_write_);
  close_fd(&pipe_read_);
  close_fd(&stop_read_);
  close_fd(&stop_write_);
  if (source_fd_ >= 0 && source_fd_ != STDIN_FILENO) close_fd(&source_fd_);
}

}  // namespace fba::player
