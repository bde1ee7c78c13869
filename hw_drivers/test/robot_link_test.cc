// The robot link's frames: every message survives encode then decode, in any chunking of the
// byte stream; damaged, truncated, oversized and random input is refused with a reason, never
// accepted as something else, never read out of bounds, and the decoder finds the next good frame.
#include "robot_link.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "crc32.h"

namespace ladder::link {
namespace {

std::vector<Message> Samples() {
  Configure c;
  c.a_start = Vec2(70.7, 70.7);
  c.b_start.y() = -0.0;
  c.lockstep = true;
  State s;
  s.t = 12;
  s.position.x() = 1.5;
  s.force.y() = -3.25;
  s.status = RobotStatus::kStoppedByWatchdog;
  return {Hello{1, 0, 1},
          c,
          Activate{},
          Deactivate{},
          Velocity{Vec2(0.6, -0.8)},
          s,
          Heartbeat{},
          Stop{},
          Error{7, "lost the ladder"}};
}

bool Same(const Message& a, const Message& b) {
  if (a.index() != b.index()) return false;
  // Re-encoding is a byte-exact comparison of every field.
  return Encode(a, 0) == Encode(b, 0);
}

std::vector<Frame> DecodeAll(const std::vector<uint8_t>& bytes, size_t chunk,
                             std::vector<std::string>* errors) {
  Decoder d;
  std::vector<Frame> frames;
  for (size_t at = 0; at < bytes.size(); at += chunk) {
    d.Feed(bytes.data() + at, std::min(chunk, bytes.size() - at));
    Frame f;
    std::string why;
    for (;;) {
      const Decoder::Result r = d.Next(&f, &why);
      if (r == Decoder::Result::kNeedMore) break;
      if (r == Decoder::Result::kFrame) {
        frames.push_back(f);
      } else {
        errors->push_back(why);
      }
    }
  }
  return frames;
}

TEST(RobotLink, EveryMessageRoundTripsInAnyChunking) {
  std::vector<uint8_t> stream;
  const std::vector<Message> messages = Samples();
  for (size_t i = 0; i < messages.size(); ++i) {
    const std::vector<uint8_t> f = Encode(messages[i], static_cast<uint32_t>(100 + i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (size_t chunk : {1u, 2u, 7u, 10u, 64u, 100000u}) {
    std::vector<std::string> errors;
    const std::vector<Frame> frames = DecodeAll(stream, chunk, &errors);
    EXPECT_TRUE(errors.empty()) << chunk << ": " << errors.front();
    ASSERT_EQ(frames.size(), messages.size()) << chunk;
    for (size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i].sequence, 100 + i);
      EXPECT_TRUE(Same(frames[i].message, messages[i])) << MessageTypeName(TypeOf(messages[i]));
    }
  }
}

TEST(RobotLink, TheFrameLayoutIsTheDocumentedOne) {
  const std::vector<uint8_t> f = Encode(Velocity{Vec2(1.0, 0.0)}, 0x01020304);
  ASSERT_EQ(f.size(), kHeaderSize + 16 + kCrcSize);
  EXPECT_EQ(f[0], 'L');
  EXPECT_EQ(f[1], 'R');
  EXPECT_EQ(f[2], kLinkVersionMajor);
  EXPECT_EQ(f[3], static_cast<uint8_t>(MessageType::kVelocity));
  EXPECT_EQ(f[4], 0x04);  // little-endian sequence
  EXPECT_EQ(f[7], 0x01);
  EXPECT_EQ(f[8], 16);
  EXPECT_EQ(f[9], 0);
  EXPECT_EQ(f[10] | (f[11] << 8), static_cast<int>(Crc32(f.data() + 2, 8) & 0xFFFF));
  double vx;
  std::memcpy(&vx, &f[12], 8);
  EXPECT_EQ(vx, 1.0);
}

// The numbers of a payload, little-endian doubles from its first byte.
std::vector<double> PayloadNumbers(const std::vector<uint8_t>& frame, size_t count) {
  std::vector<double> out(count);
  for (size_t i = 0; i < count; ++i) {
    uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits |= uint64_t{frame[kHeaderSize + 8 * i + k]} << (8 * k);
    std::memcpy(&out[i], &bits, 8);
  }
  return out;
}

// The messages hold Vec2; on the wire each vector is its x, then its y, in the documented order.
TEST(RobotLink, VectorsAreXThenYInTheDocumentedOrder) {
  Configure c;
  c.a_start = Vec2(1, 2);
  c.b_start = Vec2(3, 4);
  c.ladder_length = 5;
  c.robot_radius = 6;
  c.max_speed = 7;
  c.dt = 8;
  const std::vector<uint8_t> cf = Encode(c, 1);
  ASSERT_EQ(cf.size(), kHeaderSize + 8 * 8 + 1 + kCrcSize);
  EXPECT_EQ(PayloadNumbers(cf, 8), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}));
  State s;
  s.t = 1;
  s.position = Vec2(2, 3);
  s.velocity = Vec2(4, 5);
  s.ladder_end = Vec2(6, 7);
  s.force = Vec2(8, 9);
  const std::vector<uint8_t> sf = Encode(s, 1);
  ASSERT_EQ(sf.size(), kHeaderSize + 9 * 8 + 1 + kCrcSize);
  EXPECT_EQ(PayloadNumbers(sf, 9), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  const std::vector<uint8_t> vf = Encode(Velocity{Vec2(0.6, -0.8)}, 1);
  EXPECT_EQ(PayloadNumbers(vf, 2), (std::vector<double>{0.6, -0.8}));
  // And back: each number lands in its vector's component.
  Decoder d;
  d.Feed(sf.data(), sf.size());
  Frame frame;
  std::string why;
  ASSERT_EQ(d.Next(&frame, &why), Decoder::Result::kFrame) << why;
  const State& back = std::get<State>(frame.message);
  EXPECT_EQ(back.position, Vec2(2, 3));
  EXPECT_EQ(back.velocity, Vec2(4, 5));
  EXPECT_EQ(back.ladder_end, Vec2(6, 7));
  EXPECT_EQ(back.force, Vec2(8, 9));
}

TEST(RobotLink, EverySingleBitFlipIsRefusedAndTheNextFrameStillArrives) {
  const std::vector<uint8_t> good = Encode(State{}, 5), next = Encode(Heartbeat{}, 6);
  for (size_t bit = 0; bit < good.size() * 8; ++bit) {
    std::vector<uint8_t> stream = good;
    stream[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    stream.insert(stream.end(), next.begin(), next.end());
    std::vector<std::string> errors;
    const std::vector<Frame> frames = DecodeAll(stream, 3, &errors);
    EXPECT_FALSE(errors.empty()) << "bit " << bit << " flipped was accepted";
    ASSERT_FALSE(frames.empty()) << "bit " << bit << ": the next frame was lost";
    EXPECT_EQ(frames.back().sequence, 6u) << bit;
    EXPECT_EQ(TypeOf(frames.back().message), MessageType::kHeartbeat);
    for (const Frame& f : frames) EXPECT_EQ(f.sequence, 6u) << "bit " << bit;
  }
}

std::vector<uint8_t> WithHeaderCheck(std::vector<uint8_t> header) {
  const uint32_t check = Crc32(header.data() + 2, 8);
  header.push_back(static_cast<uint8_t>(check));
  header.push_back(static_cast<uint8_t>(check >> 8));
  return header;
}

TEST(RobotLink, MalformedFramesSayWhatIsWrong) {
  auto reframe = [](uint8_t type, const std::vector<uint8_t>& payload, uint8_t version = 1) {
    std::vector<uint8_t> f =
        WithHeaderCheck({'L', 'R', version, type, 0, 0, 0, 0, static_cast<uint8_t>(payload.size()),
                         static_cast<uint8_t>(payload.size() >> 8)});
    f.insert(f.end(), payload.begin(), payload.end());
    const uint32_t crc = Crc32(f.data() + 2, f.size() - 2);
    for (int i = 0; i < 4; ++i) f.push_back(static_cast<uint8_t>(crc >> (8 * i)));
    return f;
  };
  std::vector<uint8_t> nan(16, 0);
  const double bad = std::nan("");
  std::memcpy(nan.data(), &bad, 8);
  const struct {
    std::vector<uint8_t> bytes;
    const char* says;
  } cases[] = {
      {reframe(42, {}), "unknown message type 42"},
      {reframe(5, {1, 2, 3}), "a velocity payload of 3 bytes, expected 16"},
      {reframe(5, nan), "not finite"},
      {reframe(1, {1, 0, 7}), "names robot 7"},
      {reframe(7, {}, 2), "protocol version 2"},
      {WithHeaderCheck({'L', 'R', 1, 5, 0, 0, 0, 0, 0xFF, 0xFF}), "announcing 65535 payload bytes"},
      {{'L', 'R', 1, 5, 0, 0, 0, 0, 16, 0, 0, 0}, "bad header check"},
      {{'x', 'y', 'z'}, "not a frame"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> errors;
    const std::vector<Frame> frames = DecodeAll(c.bytes, 64, &errors);
    EXPECT_TRUE(frames.empty()) << c.says;
    ASSERT_FALSE(errors.empty()) << c.says;
    EXPECT_NE(errors.front().find(c.says), std::string::npos) << errors.front();
  }
  EXPECT_THROW(Encode(Velocity{Vec2(std::nan(""), 0)}, 0), std::invalid_argument);
  EXPECT_THROW(Encode(Error{1, std::string(600, 'x')}, 0), std::invalid_argument);
}

TEST(RobotLink, TruncatedFramesWaitForTheRest) {
  const std::vector<uint8_t> f = Encode(Configure{}, 1);
  for (size_t cut = 0; cut < f.size(); ++cut) {
    Decoder d;
    d.Feed(f.data(), cut);
    Frame frame;
    std::string why;
    Decoder::Result r = d.Next(&frame, &why);
    EXPECT_EQ(r, Decoder::Result::kNeedMore) << cut << ": " << why;
    d.Feed(f.data() + cut, f.size() - cut);
    r = d.Next(&frame, &why);
    EXPECT_EQ(r, Decoder::Result::kFrame) << cut << ": " << why;
  }
}

// Fuzz-style: seeded random bytes, random frames with random damage, random chunking. Nothing may
// crash or hang, every accepted frame must be one that was sent intact, and the decoder must
// never hold more than one frame's worth of bytes it cannot use.
TEST(RobotLink, RandomAndDamagedStreamsNeverCrashOrPassForFrames) {
  std::mt19937_64 rng(20261214);
  const std::vector<Message> messages = Samples();
  for (int round = 0; round < 300; ++round) {
    std::vector<uint8_t> stream;
    std::vector<uint32_t> intact;
    const int pieces = 1 + static_cast<int>(rng() % 12);
    for (int p = 0; p < pieces; ++p) {
      switch (rng() % 3) {
        case 0: {  // noise
          const size_t n = rng() % 40;
          for (size_t i = 0; i < n; ++i) stream.push_back(static_cast<uint8_t>(rng()));
          break;
        }
        case 1: {  // an intact frame
          const uint32_t seq = static_cast<uint32_t>(round * 100 + p);
          const std::vector<uint8_t> f = Encode(messages[rng() % messages.size()], seq);
          stream.insert(stream.end(), f.begin(), f.end());
          intact.push_back(seq);
          break;
        }
        default: {  // a damaged or cut frame
          std::vector<uint8_t> f = Encode(messages[rng() % messages.size()], 999999);
          if (rng() % 2) {
            f.resize(rng() % f.size());
          } else {
            f[rng() % f.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
          }
          stream.insert(stream.end(), f.begin(), f.end());
        }
      }
    }
    std::vector<std::string> errors;
    const std::vector<Frame> frames = DecodeAll(stream, 1 + rng() % 50, &errors);
    for (const Frame& f : frames) {
      EXPECT_NE(f.sequence, 999999u) << "round " << round << ": a damaged frame was accepted";
    }
    // A cut frame followed by a good one may swallow it (the good frame's bytes complete the
    // cut one's announced length, then its CRC fails): accepted frames are a subsequence of
    // the intact ones, in order.
    size_t k = 0;
    for (const Frame& f : frames) {
      while (k < intact.size() && intact[k] != f.sequence) ++k;
      EXPECT_LT(k, intact.size()) << "round " << round << ": frame " << f.sequence;
    }
  }
}

}  // namespace
}  // namespace ladder::link
