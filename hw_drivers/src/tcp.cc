#include "tcp.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

namespace ladder::link {
namespace {

using Clock = std::chrono::steady_clock;

std::string Errno(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

int Remaining(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<int64_t>(0, left.count()));
}

}  // namespace

Endpoint Endpoint::Parse(const std::string& text) {
  const size_t colon = text.rfind(':');
  Endpoint e;
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw LinkError("endpoint '" + text + "' is not host:port (e.g. 127.0.0.1:7400)");
  }
  e.host = text.substr(0, colon);
  if (e.host == "localhost") e.host = "127.0.0.1";
  in_addr address{};
  if (inet_pton(AF_INET, e.host.c_str(), &address) != 1) {
    throw LinkError("endpoint '" + text + "': '" + e.host + "' is not an IPv4 address");
  }
  const std::string port = text.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(port) == 0 || std::stoul(port) > 65535) {
    throw LinkError("endpoint '" + text + "': the port must be a number from 1 to 65535");
  }
  e.port = static_cast<uint16_t>(std::stoul(port));
  return e;
}

Connection::Connection(Connection&& other) noexcept
    : fd_(other.fd_),
      sequence_(other.sequence_),
      decoder_(std::move(other.decoder_)),
      malformed_(other.malformed_),
      stray_bytes_(other.stray_bytes_),
      first_malformed_(std::move(other.first_malformed_)),
      out_(std::move(other.out_)),
      out_sent_(other.out_sent_) {
  other.fd_ = -1;
  other.out_.clear();
  other.out_sent_ = 0;
}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = other.fd_;
    sequence_ = other.sequence_;
    decoder_ = std::move(other.decoder_);
    malformed_ = other.malformed_;
    stray_bytes_ = other.stray_bytes_;
    first_malformed_ = std::move(other.first_malformed_);
    out_ = std::move(other.out_);
    out_sent_ = other.out_sent_;
    other.fd_ = -1;
    other.out_.clear();
    other.out_sent_ = 0;
  }
  return *this;
}

Connection::~Connection() {
  Close();
}

void Connection::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Connection Connection::Connect(const Endpoint& to, std::chrono::milliseconds timeout) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) throw LinkError(Errno("socket"));
  Connection c(fd);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(to.port);
  inet_pton(AF_INET, to.host.c_str(), &address.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    if (errno != EINPROGRESS)
      throw LinkError("cannot connect to " + to.ToString() + ": " + std::strerror(errno));
    pollfd p{fd, POLLOUT, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (ready == 0) throw LinkError("cannot connect to " + to.ToString() + ": timed out");
    int error = 0;
    socklen_t length = sizeof error;
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length);
    if (ready < 0 || error != 0) {
      throw LinkError("cannot connect to " + to.ToString() + ": " +
                      std::strerror(ready < 0 ? errno : error));
    }
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // small frames, no batching
  return c;
}

void Connection::Send(const Message& m) {
  Enqueue(m);
  while (queued() > 0) {
    if (Flush() == 0) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 100);
    }
  }
}

void Connection::Enqueue(const Message& m) {
  if (fd_ < 0) throw LinkError("the connection is closed");
  const std::vector<uint8_t> frame = Encode(m, sequence_++);
  out_.insert(out_.end(), frame.begin(), frame.end());
}

size_t Connection::Flush() {
  if (fd_ < 0) throw LinkError("the connection is closed");
  size_t sent = 0;
  while (out_sent_ < out_.size()) {
    const ssize_t n =
        ::send(fd_, out_.data() + out_sent_, out_.size() - out_sent_, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      out_sent_ += static_cast<size_t>(n);
      sent += static_cast<size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) {
      break;
    } else {
      throw LinkError(std::string("the peer is gone (") + std::strerror(errno) + ")");
    }
  }
  // Drop what was sent once it is all sent, or once it is a large share, so that the queue holds
  // no more than its unsent bytes for long.
  if (out_sent_ == out_.size()) {
    out_.clear();
    out_sent_ = 0;
  } else if (out_sent_ >= 65536) {
    out_.erase(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(out_sent_));
    out_sent_ = 0;
  }
  return sent;
}

std::string Connection::DescribeRefused() const {
  std::string out;
  if (malformed_ > 0) {
    out = std::to_string(malformed_) + (malformed_ == 1 ? " malformed frame" : " malformed frames");
  }
  if (stray_bytes_ > 0) {
    out += (out.empty() ? "" : " and ") + std::to_string(stray_bytes_) +
           (stray_bytes_ == 1 ? " stray byte" : " stray bytes");
  }
  return out;
}

std::optional<Frame> Connection::Receive(std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw LinkError("the connection is closed");
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    Frame frame;
    std::string why;
    Decoder::Result r;
    Decoder::Dropped dropped;
    while ((r = decoder_.Next(&frame, &why, &dropped)) != Decoder::Result::kNeedMore) {
      if (r == Decoder::Result::kFrame) return frame;
      if (malformed_ == 0 && stray_bytes_ == 0) first_malformed_ = why;
      if (dropped.stray) {
        stray_bytes_ += dropped.bytes;
      } else {
        ++malformed_;
      }
    }
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, Remaining(deadline));
    if (ready < 0 && errno != EINTR) throw LinkError(Errno("poll"));
    if (ready <= 0) {
      if (Clock::now() >= deadline) return std::nullopt;
      continue;
    }
    uint8_t buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n == 0) throw LinkError("the peer closed the connection");
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw LinkError(std::string("the connection failed (") + std::strerror(errno) + ")");
    }
    decoder_.Feed(buffer, static_cast<size_t>(n));
  }
}

Listener::Listener(uint16_t port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw LinkError(Errno("socket"));
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(fd_, 4) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw LinkError("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t length = sizeof address;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length);
  port_ = ntohs(address.sin_port);
}

Listener::~Listener() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<Connection> Listener::Accept(std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) return std::nullopt;
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) return std::nullopt;
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return Connection(fd);
}

}  // namespace ladder::link
