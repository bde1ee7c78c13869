// Just enough TCP for the robot link, on POSIX sockets: a listening socket, connect with a
// deadline, framed send/receive with deadlines, and a send queue that never blocks (for a server
// that must not wait on one slow peer). Everything fails with LinkError and a sentence.
#ifndef LADDER_HW_DRIVERS_TCP_H_
#define LADDER_HW_DRIVERS_TCP_H_

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot_link.h"

namespace ladder::link {

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "host:port" (IPv4 dotted quad or "localhost"). @throws LinkError naming what is wrong.
struct Endpoint {
  std::string host;
  uint16_t port = 0;
  static Endpoint Parse(const std::string& text);
  std::string ToString() const { return host + ":" + std::to_string(port); }
};

/// A connected stream socket carrying frames. Move-only; closes on destruction.
class Connection {
 public:
  explicit Connection(int fd) : fd_(fd) {}
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  /// Connects within `timeout`. @throws LinkError ("connection refused", "timed out", ...)
  static Connection Connect(const Endpoint& to, std::chrono::milliseconds timeout);

  /// Sends one message with the next sequence number, waiting as long as the socket is full
  /// (after whatever Enqueue queued). @throws LinkError if the peer is gone.
  void Send(const Message& m);
  /// Queues one message with the next sequence number; nothing is sent until Flush.
  void Enqueue(const Message& m);
  /// Sends as much of the queue as the socket takes now, without waiting; returns the bytes sent.
  /// @throws LinkError if the peer is gone.
  size_t Flush();
  /// Bytes queued and not yet taken by the socket.
  size_t queued() const { return out_.size() - out_sent_; }
  /// The next valid frame within `timeout`, nullopt when the time is up. A malformed frame is
  /// skipped and counted (malformed()); the peer closing the connection throws LinkError.
  std::optional<Frame> Receive(std::chrono::milliseconds timeout);

  int fd() const { return fd_; }
  /// Frames refused (bad check, version, length, type or payload).
  uint64_t malformed() const { return malformed_; }
  /// Bytes skipped that were not part of any frame (noise, or the rest of a refused one).
  uint64_t stray_bytes() const { return stray_bytes_; }
  /// "2 malformed frames and 30 stray bytes" (empty when there was neither).
  std::string DescribeRefused() const;
  /// Why the first malformed frame was refused (the later ones are often its debris).
  const std::string& first_malformed() const { return first_malformed_; }
  /// Bytes received of a frame that has not arrived whole yet.
  size_t unfinished_bytes() const { return decoder_.buffered(); }
  bool open() const { return fd_ >= 0; }
  void Close();

 private:
  int fd_ = -1;
  uint32_t sequence_ = 0;
  Decoder decoder_;
  uint64_t malformed_ = 0;
  uint64_t stray_bytes_ = 0;
  std::string first_malformed_;
  std::vector<uint8_t> out_;  // the send queue; its first out_sent_ bytes are sent
  size_t out_sent_ = 0;
};

/// A socket listening on 127.0.0.1:port (port 0: any free port).
class Listener {
 public:
  explicit Listener(uint16_t port);
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  ~Listener();
  uint16_t port() const { return port_; }
  int fd() const { return fd_; }
  /// The next connection within `timeout`, nullopt when the time is up.
  std::optional<Connection> Accept(std::chrono::milliseconds timeout);

 private:
  int fd_ = -1;
  uint16_t port_ = 0;
};

}  // namespace ladder::link

#endif  // LADDER_HW_DRIVERS_TCP_H_
