// libFuzzer target for the robot link's frame decoder (hw_drivers/src/robot_link.h): the input is
// a byte stream as it could arrive from a robot. It is decoded twice, as given and with every
// header check and CRC in it made right (so that mutated payloads reach the per-type checks
// instead of stopping at the CRC), each time in three chunkings: one Feed; one byte per Feed (the
// input; the filler below in one); chunk sizes drawn from a generator seeded with a hash of the
// input. After the input comes a filler of zeros one longest frame long, then an intact sentinel.
// Every call of Decoder::Next is checked against a model of the documented protocol
// (docs/hardware.md), written here independently of the decoder and with its own CRC-32, and:
//   - Feed adds exactly the bytes given; Next never drops more than it holds, kNeedMore drops
//     nothing and holds less than one longest frame, kError drops at least one byte and says why;
//   - a frame is exactly the bytes it was decoded from, byte for byte re-encoded by Encode, and
//     that encoding decodes again to an equal message with an equal sequence number;
//   - every chunking yields the same frames at the same offsets and leaves the same bytes held;
//   - the sentinel is always the last frame and nothing is left held after it (no input can
//     make the decoder lose a good frame or wait for ever).
// A failed property prints what failed and aborts, which libFuzzer records as a crash. The same
// function runs the checked-in corpus as a plain test (replay_main.cc).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "reference_crc32.h"
#include "robot_link.h"

namespace ladder::link {
namespace {

[[noreturn]] void Fail(const char* what, int line) {
  std::fprintf(stderr, "frame_decoder_fuzz.cc:%d: property failed: %s\n", line, what);
  std::fflush(stderr);
  std::abort();
}

#define FUZZ_CHECK(cond)                \
  do {                                  \
    if (!(cond)) Fail(#cond, __LINE__); \
  } while (false)

constexpr size_t kLongestFrame = kHeaderSize + kMaxPayload + kCrcSize;
constexpr uint32_t kSentinelSequence = 0xC0FFEE42;

uint16_t Le16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
uint32_t Le32(const uint8_t* p) {
  return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}
double LeF64(const uint8_t* p) {
  uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= uint64_t{p[i]} << (8 * i);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// --- The model: what the protocol says the decoder must do with the bytes it holds. -----------

// Whether a payload is one the protocol accepts for its type: the sizes of docs/hardware.md, every
// number finite, and the value ranges the link enforces (robot 0 or 1, lockstep 0 or 1, positive
// lengths, speed and dt, status 0 to 3, an error text of at most kMaxErrorText bytes).
bool AcceptablePayload(uint8_t type, const uint8_t* p, size_t n) {
  auto all_finite = [&](size_t count) {
    for (size_t i = 0; i < count; ++i) {
      if (!std::isfinite(LeF64(p + 8 * i))) return false;
    }
    return true;
  };
  switch (type) {
    case 1:  // hello: major, minor, robot
      return n == 3 && p[2] <= 1;
    case 2: {  // configure: 8 numbers, then lockstep
      if (n != 8 * 8 + 1 || !all_finite(8) || p[64] > 1) return false;
      const double ladder_length = LeF64(p + 32), robot_radius = LeF64(p + 40),
                   max_speed = LeF64(p + 48), dt = LeF64(p + 56);
      return ladder_length > 0 && robot_radius >= 0 && max_speed > 0 && dt > 0;
    }
    case 3:  // activate
    case 4:  // deactivate
    case 7:  // heartbeat
    case 8:  // stop
      return n == 0;
    case 5:  // velocity
      return n == 16 && all_finite(2);
    case 6:  // state: 9 numbers, then status
      return n == 9 * 8 + 1 && all_finite(9) && p[72] <= 3;
    case 9:  // error: code, then text
      return n >= 2 && n <= 2 + kMaxErrorText;
    default:
      return false;
  }
}

struct Expected {
  Decoder::Result result;
  size_t drop;  ///< bytes the call must consume
};

// What Next must do when it holds the n bytes at b: drop bytes before a magic (a last 'L' may begin
// one and is kept), wait for a whole header, refuse a bad version, header check or announced
// length by dropping the magic, wait for the whole frame, refuse a bad CRC by dropping the magic,
// then take the frame or refuse its payload whole.
Expected Model(const uint8_t* b, size_t n) {
  if (n == 0) return {Decoder::Result::kNeedMore, 0};
  if (b[0] != 'L' || (n >= 2 && b[1] != 'R')) {
    size_t at = 1;
    while (at < n && !(b[at] == 'L' && (at + 1 == n || b[at + 1] == 'R'))) ++at;
    return {Decoder::Result::kError, at};
  }
  if (n < kHeaderSize) return {Decoder::Result::kNeedMore, 0};
  const size_t length = Le16(b + 8);
  if (b[2] != kLinkVersionMajor ||
      Le16(b + 10) != static_cast<uint16_t>(fuzz::ReferenceCrc32(b + 2, 8)) ||
      length > kMaxPayload) {
    return {Decoder::Result::kError, 2};
  }
  const size_t whole = kHeaderSize + length + kCrcSize;
  if (n < whole) return {Decoder::Result::kNeedMore, 0};
  if (Le32(b + kHeaderSize + length) != fuzz::ReferenceCrc32(b + 2, kHeaderSize - 2 + length)) {
    return {Decoder::Result::kError, 2};
  }
  if (!AcceptablePayload(b[3], b + kHeaderSize, length)) return {Decoder::Result::kError, whole};
  return {Decoder::Result::kFrame, whole};
}

// --- Messages compared field by field (numbers bit for bit, so -0.0 is not 0.0). ---------------

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool SameBits(const Vec2& a, const Vec2& b) {
  return SameBits(a.x(), b.x()) && SameBits(a.y(), b.y());
}

bool Equal(const Message& x, const Message& y) {
  if (x.index() != y.index()) return false;
  return std::visit(
      [&](const auto& a) {
        using T = std::decay_t<decltype(a)>;
        const T& b = std::get<T>(y);
        if constexpr (std::is_same_v<T, Hello>) {
          return a.major == b.major && a.minor == b.minor && a.robot == b.robot;
        } else if constexpr (std::is_same_v<T, Configure>) {
          return SameBits(a.a_start, b.a_start) && SameBits(a.b_start, b.b_start) &&
                 SameBits(a.ladder_length, b.ladder_length) &&
                 SameBits(a.robot_radius, b.robot_radius) && SameBits(a.max_speed, b.max_speed) &&
                 SameBits(a.dt, b.dt) && a.lockstep == b.lockstep;
        } else if constexpr (std::is_same_v<T, Velocity>) {
          return SameBits(a.velocity, b.velocity);
        } else if constexpr (std::is_same_v<T, State>) {
          return SameBits(a.t, b.t) && SameBits(a.position, b.position) &&
                 SameBits(a.velocity, b.velocity) && SameBits(a.ladder_end, b.ladder_end) &&
                 SameBits(a.force, b.force) && a.status == b.status;
        } else if constexpr (std::is_same_v<T, Error>) {
          return a.code == b.code && a.text == b.text;
        } else {
          return true;  // no fields
        }
      },
      x);
}

// --- Decoding a stream in chunks, checking every call. --------------------------------------

struct Decoded {
  size_t offset;  ///< where in the stream the frame began
  size_t size;
  Frame frame;
};

struct Outcome {
  std::vector<Decoded> frames;
  size_t held_at_end = 0;
};

// A frame the decoder returned from the bytes at p: they must be exactly Encode's frame of it, and
// that frame must decode alone to an equal message.
void CheckFrame(const Frame& f, const uint8_t* p, size_t size) {
  FUZZ_CHECK(static_cast<uint8_t>(TypeOf(f.message)) == p[3]);
  FUZZ_CHECK(f.sequence == Le32(p + 4));
  std::vector<uint8_t> again;
  try {
    again = Encode(f.message, f.sequence);
  } catch (const std::exception&) {
    Fail("Encode refuses a message the decoder accepted", __LINE__);
  }
  FUZZ_CHECK(again.size() == size);
  FUZZ_CHECK(std::memcmp(again.data(), p, size) == 0);

  Decoder d;
  d.Feed(again.data(), again.size());
  Frame back;
  std::string why;
  FUZZ_CHECK(d.Next(&back, &why) == Decoder::Result::kFrame);
  FUZZ_CHECK(back.sequence == f.sequence);
  FUZZ_CHECK(Equal(back.message, f.message));
  FUZZ_CHECK(d.buffered() == 0);
  FUZZ_CHECK(d.Next(&back, &why) == Decoder::Result::kNeedMore);
}

template <class NextChunk>
Outcome Decode(const std::vector<uint8_t>& stream, NextChunk next_chunk) {
  Decoder d;
  Outcome out;
  size_t fed = 0, consumed = 0;
  while (fed < stream.size()) {
    const size_t k = std::min<size_t>(next_chunk(fed), stream.size() - fed);
    FUZZ_CHECK(k > 0);
    const size_t before = d.buffered();
    d.Feed(stream.data() + fed, k);
    fed += k;
    FUZZ_CHECK(d.buffered() == before + k);
    // Each call but the last drops at least one byte, so there are at most this many calls.
    const size_t most_calls = d.buffered() + 1;
    for (size_t calls = 1;; ++calls) {
      FUZZ_CHECK(calls <= most_calls);
      const size_t held = d.buffered();
      FUZZ_CHECK(held == fed - consumed);
      const uint8_t* b = stream.data() + consumed;
      const Expected want = Model(b, held);
      Frame f;
      std::string why;
      const Decoder::Result r = d.Next(&f, &why);
      FUZZ_CHECK(d.buffered() <= held);
      const size_t drop = held - d.buffered();
      FUZZ_CHECK(r == want.result);
      FUZZ_CHECK(drop == want.drop);
      if (r == Decoder::Result::kNeedMore) {
        FUZZ_CHECK(drop == 0);
        FUZZ_CHECK(held < kLongestFrame);
        FUZZ_CHECK(d.Next(&f, &why) == Decoder::Result::kNeedMore);  // asking again changes nothing
        FUZZ_CHECK(d.buffered() == held);
        break;
      }
      if (r == Decoder::Result::kError) {
        FUZZ_CHECK(drop >= 1);
        FUZZ_CHECK(!why.empty());
      } else {
        FUZZ_CHECK(drop >= kHeaderSize + kCrcSize);
        CheckFrame(f, b, drop);
        out.frames.push_back({consumed, drop, f});
      }
      consumed += drop;
    }
  }
  out.held_at_end = d.buffered();
  return out;
}

// Chunk sizes from a xorshift generator: runs of tiny, small, header-sized and frame-sized chunks.
class Chunker {
 public:
  explicit Chunker(uint64_t seed) : state_(seed | 1) {}
  size_t operator()(size_t /*fed*/) {
    const uint64_t r = Step();
    switch (r & 3) {
      case 0:
        return 1 + (r >> 8) % 3;
      case 1:
        return 1 + (r >> 8) % kHeaderSize;
      case 2:
        return 1 + (r >> 8) % 64;
      default:
        return 1 + (r >> 8) % (kLongestFrame + 8);
    }
  }

 private:
  uint64_t Step() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return state_;
  }
  uint64_t state_;
};

uint64_t Fnv1a(const uint8_t* data, size_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 0x100000001b3ull;
  return h;
}

void CheckStream(const uint8_t* data, size_t n) {
  std::vector<uint8_t> stream(data, data + n);
  stream.resize(n + kLongestFrame, 0);  // completes any frame the input leaves waiting
  const std::vector<uint8_t> sentinel = Encode(Heartbeat{}, kSentinelSequence);
  stream.insert(stream.end(), sentinel.begin(), sentinel.end());

  const Outcome whole = Decode(stream, [&](size_t) { return stream.size(); });
  // The filler, one byte at a time, would be most of the time spent; the input is what matters.
  const Outcome bytes = Decode(stream, [&](size_t fed) { return fed < n ? 1 : stream.size(); });
  const Outcome chunks = Decode(stream, Chunker(Fnv1a(data, n)));

  FUZZ_CHECK(!whole.frames.empty());
  const Decoded& last = whole.frames.back();
  FUZZ_CHECK(last.offset == n + kLongestFrame);
  FUZZ_CHECK(last.frame.sequence == kSentinelSequence);
  FUZZ_CHECK(whole.held_at_end == 0);
  for (const Outcome* other : {&bytes, &chunks}) {
    FUZZ_CHECK(other->held_at_end == whole.held_at_end);
    FUZZ_CHECK(other->frames.size() == whole.frames.size());
    for (size_t i = 0; i < whole.frames.size(); ++i) {
      const Decoded &a = whole.frames[i], &b = other->frames[i];
      FUZZ_CHECK(a.offset == b.offset && a.size == b.size);
      FUZZ_CHECK(a.frame.sequence == b.frame.sequence);
      FUZZ_CHECK(Equal(a.frame.message, b.frame.message));
    }
  }
}

// The input with the header check and the CRC of every frame it seems to hold made right: at each
// magic with a whole header, the header check is rewritten; if the announced payload fits in the
// input, the CRC after it is rewritten too and the scan goes on after that frame.
std::vector<uint8_t> WithChecksRepaired(const uint8_t* data, size_t n) {
  std::vector<uint8_t> b(data, data + n);
  size_t i = 0;
  while (i + kHeaderSize <= b.size()) {
    if (b[i] != 'L' || b[i + 1] != 'R') {
      ++i;
      continue;
    }
    const uint32_t check = fuzz::ReferenceCrc32(&b[i + 2], 8);
    b[i + 10] = static_cast<uint8_t>(check);
    b[i + 11] = static_cast<uint8_t>(check >> 8);
    const size_t length = Le16(&b[i + 8]);
    if (length > kMaxPayload || i + kHeaderSize + length + kCrcSize > b.size()) {
      i += 2;
      continue;
    }
    const uint32_t crc = fuzz::ReferenceCrc32(&b[i + 2], kHeaderSize - 2 + length);
    for (size_t k = 0; k < 4; ++k)
      b[i + kHeaderSize + length + k] = static_cast<uint8_t>(crc >> (8 * k));
    i += kHeaderSize + length + kCrcSize;
  }
  return b;
}

}  // namespace
}  // namespace ladder::link

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ladder::link;
  // Keeps a replayed giant file from taking long (fed one byte at a time, three times over).
  if (size > (size_t{1} << 16)) return -1;
  CheckStream(data, size);
  const std::vector<uint8_t> repaired = WithChecksRepaired(data, size);
  if (size > 0 && std::memcmp(repaired.data(), data, size) != 0) {
    CheckStream(repaired.data(), repaired.size());
  }
  return 0;
}
