// The robot link: the wire protocol between the engine and one robot (docs/hardware.md). Framed
// binary messages over a byte stream (TCP or a serial line), little-endian:
//
//   offset  size  field
//   0       2     magic "LR" (0x4C 0x52)
//   2       1     protocol major version (kLinkVersionMajor)
//   3       1     message type (MessageType)
//   4       4     sequence number, u32, per sender, +1 per frame
//   8       2     payload length n, u16, at most kMaxPayload
//   10      2     header check: the low 16 bits of the CRC-32 of bytes 2 .. 9
//   12      n     payload (per type, below)
//   12+n    4     CRC-32 of bytes 2 .. 12+n-1 (version through payload)
//
// The header check lets a receiver refuse a damaged length at once instead of waiting for bytes
// that will not come.
//
// A decoder takes bytes as they arrive and returns whole frames; a frame with a bad CRC, an unknown
// type, a payload too long or of the wrong size for its type is refused with the reason, and the
// decoder resynchronises on the next magic. Nothing in a frame can make it read out of bounds.
#ifndef LADDER_HW_DRIVERS_ROBOT_LINK_H_
#define LADDER_HW_DRIVERS_ROBOT_LINK_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "ladder/plugin.h"

namespace ladder::link {

inline constexpr uint8_t kLinkVersionMajor = 1;
inline constexpr uint8_t kLinkVersionMinor = 0;
inline constexpr size_t kHeaderSize = 12;
inline constexpr size_t kCrcSize = 4;
inline constexpr size_t kMaxPayload = 1024;
inline constexpr size_t kMaxErrorText = 512;

enum class MessageType : uint8_t {
  kHello = 1,       ///< both ways, first: versions and which robot
  kConfigure = 2,   ///< engine -> robot: the instance and the mode
  kActivate = 3,    ///< engine -> robot: start accepting velocity commands
  kDeactivate = 4,  ///< engine -> robot: stop and stop accepting commands
  kVelocity = 5,    ///< engine -> robot: the commanded velocity for the next control step
  kState = 6,       ///< robot -> engine: pose, velocity, ladder end and force sensor
  kHeartbeat = 7,   ///< both ways: alive, nothing else
  kStop = 8,        ///< engine -> robot: brake now (within the robot's acceleration limit)
  kError = 9,       ///< both ways: a code and a sentence
};
const char* MessageTypeName(MessageType t);

// Points and vectors are Vec2 here; on the wire each is its x then its y, and only the codec
// (robot_link.cc) reads and writes them as numbers.
struct Hello {
  uint8_t major = kLinkVersionMajor, minor = kLinkVersionMinor;
  uint8_t robot = 0;  ///< 0: A, 1: B
};
struct Configure {
  Vec2 a_start = Vec2::Zero(), b_start = Vec2::Zero();
  double ladder_length = 100, robot_radius = 10, max_speed = 1, dt = 1;
  bool lockstep = false;  ///< the robot advances one control step per velocity command
};
struct Activate {};
struct Deactivate {};
/// The commanded velocity, made from a Vec2 or from its x and y.
struct Velocity {
  Velocity() = default;
  explicit Velocity(const Vec2& v) : velocity(v) {}
  Vec2 velocity = Vec2::Zero();
};
enum class RobotStatus : uint8_t { kOk = 0, kStoppedByWatchdog = 1, kStopped = 2, kFault = 3 };
struct State {
  double t = 0;
  Vec2 position = Vec2::Zero(), velocity = Vec2::Zero();
  Vec2 ladder_end = Vec2::Zero(), force = Vec2::Zero();
  RobotStatus status = RobotStatus::kOk;
};
struct Heartbeat {};
struct Stop {};
struct Error {
  uint16_t code = 0;
  std::string text;
};

using Message =
    std::variant<Hello, Configure, Activate, Deactivate, Velocity, State, Heartbeat, Stop, Error>;
MessageType TypeOf(const Message& m);

/// The frame of one message. Numbers that are not finite are refused by the decoder, so the
/// encoder refuses them too. @throws std::invalid_argument
std::vector<uint8_t> Encode(const Message& m, uint32_t sequence);

struct Frame {
  uint32_t sequence = 0;
  Message message;
};

/// Turns a byte stream into frames.
class Decoder {
 public:
  enum class Result { kFrame, kNeedMore, kError };
  /// What a kError dropped: a refused frame (its magic; the rest is scanned again) or stray bytes
  /// before the next magic.
  struct Dropped {
    bool stray = false;
    size_t bytes = 0;
  };
  void Feed(const uint8_t* data, size_t n);
  /// The next frame, or kNeedMore, or kError with the reason (the bad bytes are dropped, and
  /// `dropped`, if given, says what they were).
  Result Next(Frame* frame, std::string* error, Dropped* dropped = nullptr);
  size_t buffered() const { return buffer_.size() - start_; }

 private:
  std::vector<uint8_t> buffer_;
  size_t start_ = 0;
};

}  // namespace ladder::link

#endif  // LADDER_HW_DRIVERS_ROBOT_LINK_H_
