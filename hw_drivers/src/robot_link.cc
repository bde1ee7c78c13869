#include "robot_link.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "crc32.h"

namespace ladder::link {
namespace {

constexpr uint8_t kMagic0 = 0x4C, kMagic1 = 0x52;

// Little-endian writing and bounded reading of a payload.
class Writer {
 public:
  void U8(uint8_t v) { out.push_back(v); }
  void U16(uint16_t v) {
    for (int i = 0; i < 2; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void F64(double v) {
    if (!std::isfinite(v)) throw std::invalid_argument("a robot-link number must be finite");
    uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  }
  // A vector on the wire: x, then y.
  void Vec(const Vec2& v) {
    F64(v.x());
    F64(v.y());
  }
  std::vector<uint8_t> out;
};

class Reader {
 public:
  Reader(const uint8_t* data, size_t n) : data_(data), n_(n) {}
  bool U8(uint8_t* v) {
    if (at_ + 1 > n_) return false;
    *v = data_[at_++];
    return true;
  }
  bool U16(uint16_t* v) {
    if (at_ + 2 > n_) return false;
    *v = static_cast<uint16_t>(data_[at_] | (data_[at_ + 1] << 8));
    at_ += 2;
    return true;
  }
  bool F64(double* v) {
    if (at_ + 8 > n_) return false;
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= uint64_t{data_[at_ + i]} << (8 * i);
    at_ += 8;
    std::memcpy(v, &bits, 8);
    return std::isfinite(*v);
  }
  // Both numbers are read even when the first is not finite, so the reading goes on in step.
  bool Vec(Vec2* v) {
    const bool x = F64(&v->x());
    const bool y = F64(&v->y());
    return x && y;
  }
  size_t left() const { return n_ - at_; }
  const uint8_t* here() const { return data_ + at_; }
  void Skip(size_t k) { at_ += k; }

 private:
  const uint8_t* data_;
  size_t n_;
  size_t at_ = 0;
};

uint32_t ReadU32(const uint8_t* p) {
  return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}

void Put(Writer& w, const Message& m) {
  std::visit(
      [&](const auto& msg) {
        using T = std::decay_t<decltype(msg)>;
        if constexpr (std::is_same_v<T, Hello>) {
          w.U8(msg.major);
          w.U8(msg.minor);
          w.U8(msg.robot);
        } else if constexpr (std::is_same_v<T, Configure>) {
          w.Vec(msg.a_start);
          w.Vec(msg.b_start);
          for (double v : {msg.ladder_length, msg.robot_radius, msg.max_speed, msg.dt}) w.F64(v);
          w.U8(msg.lockstep ? 1 : 0);
        } else if constexpr (std::is_same_v<T, Velocity>) {
          w.Vec(msg.velocity);
        } else if constexpr (std::is_same_v<T, State>) {
          w.F64(msg.t);
          for (const Vec2* v : {&msg.position, &msg.velocity, &msg.ladder_end, &msg.force}) {
            w.Vec(*v);
          }
          w.U8(static_cast<uint8_t>(msg.status));
        } else if constexpr (std::is_same_v<T, Error>) {
          if (msg.text.size() > kMaxErrorText) {
            throw std::invalid_argument("a robot-link error text is at most 512 bytes");
          }
          w.U16(msg.code);
          for (char c : msg.text) w.U8(static_cast<uint8_t>(c));
        }
      },
      m);
}

// The message of a frame's type and payload, or nullopt with the reason.
std::optional<Message> Parse(uint8_t type, const uint8_t* p, size_t n, std::string* why) {
  Reader r(p, n);
  auto exact = [&](size_t size, const char* name) {
    if (n == size) return true;
    *why = std::string(name) + " payload of " + std::to_string(n) + " bytes, expected " +
           std::to_string(size);
    return false;
  };
  auto finite = [&](bool ok, const char* name) {
    if (!ok) *why = std::string(name) + " holds a number that is not finite";
    return ok;
  };
  switch (static_cast<MessageType>(type)) {
    case MessageType::kHello: {
      if (!exact(3, "a hello")) return std::nullopt;
      Hello h;
      r.U8(&h.major);
      r.U8(&h.minor);
      r.U8(&h.robot);
      if (h.robot > 1) {
        *why = "a hello names robot " + std::to_string(h.robot) + " (0: A, 1: B)";
        return std::nullopt;
      }
      return h;
    }
    case MessageType::kConfigure: {
      if (!exact(8 * 8 + 1, "a configure")) return std::nullopt;
      Configure c;
      bool ok = r.Vec(&c.a_start);
      ok = r.Vec(&c.b_start) && ok;
      for (double* v : {&c.ladder_length, &c.robot_radius, &c.max_speed, &c.dt}) {
        ok = r.F64(v) && ok;
      }
      uint8_t lockstep = 0;
      r.U8(&lockstep);
      if (!finite(ok, "a configure")) return std::nullopt;
      if (lockstep > 1 ||
          !(c.ladder_length > 0 && c.max_speed > 0 && c.dt > 0 && c.robot_radius >= 0)) {
        *why = "a configure with a bad value (lengths, speed and dt must be positive)";
        return std::nullopt;
      }
      c.lockstep = lockstep == 1;
      return c;
    }
    case MessageType::kActivate:
      if (!exact(0, "an activate")) return std::nullopt;
      return Activate{};
    case MessageType::kDeactivate:
      if (!exact(0, "a deactivate")) return std::nullopt;
      return Deactivate{};
    case MessageType::kVelocity: {
      if (!exact(16, "a velocity")) return std::nullopt;
      Velocity v;
      const bool ok = r.Vec(&v.velocity);
      if (!finite(ok, "a velocity")) return std::nullopt;
      return v;
    }
    case MessageType::kState: {
      if (!exact(9 * 8 + 1, "a state")) return std::nullopt;
      State s;
      bool ok = r.F64(&s.t);
      for (Vec2* v : {&s.position, &s.velocity, &s.ladder_end, &s.force}) ok = r.Vec(v) && ok;
      uint8_t status = 0;
      r.U8(&status);
      if (!finite(ok, "a state")) return std::nullopt;
      if (status > 3) {
        *why = "a state with status " + std::to_string(status) + " (0 to 3)";
        return std::nullopt;
      }
      s.status = static_cast<RobotStatus>(status);
      return s;
    }
    case MessageType::kHeartbeat:
      if (!exact(0, "a heartbeat")) return std::nullopt;
      return Heartbeat{};
    case MessageType::kStop:
      if (!exact(0, "a stop")) return std::nullopt;
      return Stop{};
    case MessageType::kError: {
      if (n < 2 || n > 2 + kMaxErrorText) {
        *why = "an error payload of " + std::to_string(n) + " bytes (2 to 514)";
        return std::nullopt;
      }
      Error e;
      r.U16(&e.code);
      e.text.assign(reinterpret_cast<const char*>(r.here()), r.left());
      return e;
    }
  }
  *why = "unknown message type " + std::to_string(type);
  return std::nullopt;
}

}  // namespace

const char* MessageTypeName(MessageType t) {
  switch (t) {
    case MessageType::kHello:
      return "hello";
    case MessageType::kConfigure:
      return "configure";
    case MessageType::kActivate:
      return "activate";
    case MessageType::kDeactivate:
      return "deactivate";
    case MessageType::kVelocity:
      return "velocity";
    case MessageType::kState:
      return "state";
    case MessageType::kHeartbeat:
      return "heartbeat";
    case MessageType::kStop:
      return "stop";
    case MessageType::kError:
      return "error";
  }
  return "unknown";
}

MessageType TypeOf(const Message& m) {
  static constexpr MessageType kTypes[] = {
      MessageType::kHello,      MessageType::kConfigure, MessageType::kActivate,
      MessageType::kDeactivate, MessageType::kVelocity,  MessageType::kState,
      MessageType::kHeartbeat,  MessageType::kStop,      MessageType::kError};
  return kTypes[m.index()];
}

std::vector<uint8_t> Encode(const Message& m, uint32_t sequence) {
  Writer payload;
  Put(payload, m);
  Writer w;
  w.U8(kMagic0);
  w.U8(kMagic1);
  w.U8(kLinkVersionMajor);
  w.U8(static_cast<uint8_t>(TypeOf(m)));
  w.U32(sequence);
  w.U16(static_cast<uint16_t>(payload.out.size()));
  w.U16(static_cast<uint16_t>(Crc32(w.out.data() + 2, 8)));
  w.out.insert(w.out.end(), payload.out.begin(), payload.out.end());
  w.U32(Crc32(w.out.data() + 2, w.out.size() - 2));
  return w.out;
}

void Decoder::Feed(const uint8_t* data, size_t n) {
  // Drop what was consumed before growing, so the buffer stays the size of one frame or so.
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + n);
}

Decoder::Result Decoder::Next(Frame* frame, std::string* error, Dropped* dropped) {
  const uint8_t* b = buffer_.data() + start_;
  const size_t n = buffer_.size() - start_;
  // Find the magic; bytes before it are garbage. Without one, only a last byte that could begin
  // it is kept.
  size_t at = 0;
  while (at + 1 < n && !(b[at] == kMagic0 && b[at + 1] == kMagic1)) ++at;
  if (at + 1 >= n && n > 0 && b[n - 1] != kMagic0) at = n;
  if (at > 0) {
    start_ += at;
    *error = std::to_string(at) + " bytes that are not a frame (no magic \"LR\")";
    if (dropped != nullptr) *dropped = Dropped{true, at};
    return Result::kError;
  }
  if (n < kHeaderSize) return Result::kNeedMore;
  auto drop = [&](size_t k, const std::string& why) {
    start_ += k;
    *error = why;
    if (dropped != nullptr) *dropped = Dropped{false, k};
    return Result::kError;
  };
  if (b[2] != kLinkVersionMajor) {
    return drop(2, "a frame of protocol version " + std::to_string(b[2]) + "; this side speaks " +
                       std::to_string(kLinkVersionMajor));
  }
  const uint16_t header_check = static_cast<uint16_t>(b[10] | (b[11] << 8));
  if (header_check != static_cast<uint16_t>(Crc32(b + 2, 8))) {
    return drop(2, "a frame with a bad header check (damaged or not a frame)");
  }
  const size_t length = static_cast<size_t>(b[8] | (b[9] << 8));
  if (length > kMaxPayload) {
    return drop(2, "a frame announcing " + std::to_string(length) + " payload bytes (at most " +
                       std::to_string(kMaxPayload) + ")");
  }
  if (n < kHeaderSize + length + kCrcSize) return Result::kNeedMore;
  const uint32_t expected = ReadU32(b + kHeaderSize + length);
  const uint32_t actual = Crc32(b + 2, kHeaderSize - 2 + length);
  if (expected != actual) return drop(2, "a frame with a bad CRC (damaged or not a frame)");
  std::string why;
  std::optional<Message> m = Parse(b[3], b + kHeaderSize, length, &why);
  const size_t whole = kHeaderSize + length + kCrcSize;
  if (!m) return drop(whole, "a malformed frame: " + why);
  frame->sequence = ReadU32(b + 4);
  frame->message = std::move(*m);
  start_ += whole;
  return Result::kFrame;
}

}  // namespace ladder::link
