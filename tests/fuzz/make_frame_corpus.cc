// Writes the seed inputs of the frame decoder's fuzz target (tests/fuzz/corpus/frame_decoder):
// valid frames of every message type, streams of them, and streams with truncated, bit-flipped,
// CRC-valid but malformed frames and noise between them. Deterministic, so a re-run rewrites the
// same files; files it does not name (added by scripts/fuzz --merge) are left alone.
//   ninja -C build/release frame_decoder_corpus_gen
//   build/release/bin/frame_decoder_corpus_gen tests/fuzz/corpus/frame_decoder
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "reference_crc32.h"
#include "robot_link.h"

namespace ladder::link {
namespace {

using Bytes = std::vector<uint8_t>;

struct Named {
  std::string name;
  Message message;
};

// One or more samples of every message type, with the edges of their fields.
std::vector<Named> Samples() {
  Configure configure;
  configure.a_start = Vec2(70.7107, 70.7107);
  configure.b_start.y() = -0.0;
  configure.ladder_length = 200;
  configure.robot_radius = 0;
  configure.max_speed = 1.5;
  configure.dt = 0.01;
  configure.lockstep = true;
  Configure free_running;
  free_running.lockstep = false;
  free_running.dt = std::numeric_limits<double>::denorm_min();
  State state;
  state.t = 12.5;
  state.position.x() = 1.5;
  state.velocity.y() = -0.25;
  state.ladder_end.x() = 100;
  state.force.y() = -3.25;
  state.status = RobotStatus::kStoppedByWatchdog;
  State fault;
  fault.t = std::numeric_limits<double>::max();
  fault.force.x() = std::numeric_limits<double>::lowest();
  fault.status = RobotStatus::kFault;
  return {
      {"hello-a", Hello{1, 0, 0}},
      {"hello-b", Hello{1, 7, 1}},
      {"configure-lockstep", configure},
      {"configure-free", free_running},
      {"activate", Activate{}},
      {"deactivate", Deactivate{}},
      {"velocity", Velocity{Vec2(0.6, -0.8)}},
      {"state-watchdog", state},
      {"state-fault", fault},
      {"heartbeat", Heartbeat{}},
      {"stop", Stop{}},
      {"error-empty", Error{0, ""}},
      {"error-text", Error{7, "lost the ladder"}},
      {"error-longest", Error{0xFFFF, std::string(kMaxErrorText, 'x')}},
  };
}

void Append(Bytes* to, const Bytes& more) {
  to->insert(to->end(), more.begin(), more.end());
}

void PutU32(Bytes* b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// A frame of any type, version and payload, with a right header check and CRC.
Bytes Framed(uint8_t type, const Bytes& payload, uint32_t sequence = 1, uint8_t version = 1) {
  Bytes f = {'L', 'R', version, type};
  PutU32(&f, sequence);
  f.push_back(static_cast<uint8_t>(payload.size()));
  f.push_back(static_cast<uint8_t>(payload.size() >> 8));
  const uint32_t check = fuzz::ReferenceCrc32(f.data() + 2, 8);
  f.push_back(static_cast<uint8_t>(check));
  f.push_back(static_cast<uint8_t>(check >> 8));
  Append(&f, payload);
  PutU32(&f, fuzz::ReferenceCrc32(f.data() + 2, f.size() - 2));
  return f;
}

// A payload of little-endian numbers, then the bytes of tail.
Bytes Payload(const std::vector<double>& values, const Bytes& tail = {}) {
  Bytes b;
  for (double v : values) {
    uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  }
  Append(&b, tail);
  return b;
}

class Writer {
 public:
  explicit Writer(std::filesystem::path dir) : dir_(std::move(dir)) {}
  void Write(const std::string& name, const Bytes& bytes) {
    std::ofstream out(dir_ / (name + ".bin"), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", (dir_ / name).string().c_str());
      ok = false;
    }
    ++count;
  }
  bool ok = true;
  int count = 0;

 private:
  std::filesystem::path dir_;
};

}  // namespace
}  // namespace ladder::link

int main(int argc, char** argv) {
  using namespace ladder::link;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FOLDER\n", argv[0]);
    return 2;
  }
  std::filesystem::create_directories(argv[1]);
  Writer w(argv[1]);
  const std::vector<Named> samples = Samples();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  // Every sample alone, with a sequence number that exercises every byte.
  for (size_t i = 0; i < samples.size(); ++i) {
    w.Write(samples[i].name,
            Encode(samples[i].message, 0x01020304u * static_cast<uint32_t>(i + 1)));
  }

  // Streams: all samples in a row; the same with noise (stray magic halves among it) between them;
  // two frames with the largest and the smallest sequence numbers.
  Bytes all, noisy;
  const Bytes noise[] = {{}, {'x'}, {'L'}, {'R', 'L'}, {'L', 'L', 'R', 0x00}, {0xFF, 'L', 'R', 1}};
  for (size_t i = 0; i < samples.size(); ++i) {
    const Bytes f = Encode(samples[i].message, static_cast<uint32_t>(100 + i));
    Append(&all, f);
    Append(&noisy, noise[i % std::size(noise)]);
    Append(&noisy, f);
  }
  w.Write("stream-all", all);
  w.Write("stream-noisy", noisy);
  Bytes wrap = Encode(Heartbeat{}, 0xFFFFFFFFu);
  Append(&wrap, Encode(Heartbeat{}, 0));
  w.Write("stream-sequence-wraps", wrap);

  // Truncated: a frame cut inside the magic, the header, the payload and the CRC; alone, and
  // followed by an intact frame (which then waits behind the cut frame's announced length).
  const Bytes heartbeat = Encode(Heartbeat{}, 9);
  const Bytes state = Encode(samples[7].message, 5);
  for (size_t cut : {size_t{1}, size_t{11}, size_t{12}, size_t{40}, state.size() - 1}) {
    const Bytes cut_frame(state.begin(), state.begin() + static_cast<long>(cut));
    w.Write("truncated-state-" + std::to_string(cut), cut_frame);
    Bytes then = cut_frame;
    Append(&then, heartbeat);
    w.Write("truncated-state-" + std::to_string(cut) + "-then-heartbeat", then);
  }

  // Bit flips in every field of a velocity frame (magic, version, type, sequence, length, header
  // check, payload, CRC), followed by an intact frame the decoder must still find.
  const Bytes velocity = Encode(Velocity{ladder::Vec2(0.6, -0.8)}, 77);
  for (size_t byte : {size_t{0}, size_t{1}, size_t{2}, size_t{3}, size_t{5}, size_t{8}, size_t{9},
                      size_t{10}, size_t{12}, size_t{20}, size_t{27}, size_t{29}}) {
    Bytes flipped = velocity;
    flipped[byte] ^= static_cast<uint8_t>(1u << (byte % 8));
    Append(&flipped, heartbeat);
    w.Write("bitflip-velocity-byte" + std::to_string(byte), flipped);
  }

  // CRC-valid frames the protocol refuses, each followed by an intact frame.
  const struct {
    const char* name;
    Bytes frame;
  } malformed[] = {
      {"unknown-type", Framed(42, {})},
      {"type-zero", Framed(0, {})},
      {"version-2", Framed(7, {}, 1, 2)},
      {"velocity-short", Framed(5, {1, 2, 3})},
      {"velocity-nan", Framed(5, Payload({nan, 0}))},
      {"velocity-inf", Framed(5, Payload({0.5, -inf}))},
      {"hello-robot-2", Framed(1, {1, 0, 2})},
      {"heartbeat-with-payload", Framed(7, {0})},
      {"configure-dt-zero", Framed(2, Payload({0, 0, 0, 0, 100, 10, 1, 0}, {0}))},
      {"configure-negative-radius", Framed(2, Payload({0, 0, 0, 0, 100, -1, 1, 1}, {1}))},
      {"configure-lockstep-2", Framed(2, Payload({0, 0, 0, 0, 100, 10, 1, 1}, {2}))},
      {"state-status-4", Framed(6, Payload({0, 0, 0, 0, 0, 0, 0, 0, 0}, {4}))},
      {"state-nan", Framed(6, Payload({0, 0, 0, nan, 0, 0, 0, 0, 0}, {0}))},
      {"error-one-byte", Framed(9, {7})},
      {"error-text-too-long", Framed(9, Bytes(2 + kMaxErrorText + 1, 'y'))},
      {"payload-max", Framed(9, Bytes(kMaxPayload, 'z'))},
  };
  for (const auto& m : malformed) {
    Bytes s = m.frame;
    Append(&s, heartbeat);
    w.Write("malformed-" + std::string(m.name), s);
  }

  // A header announcing more than kMaxPayload with a right header check, then a frame.
  Bytes oversized = Framed(9, {});
  oversized[8] = 0xFF;
  oversized[9] = 0xFF;
  const uint32_t check = ladder::fuzz::ReferenceCrc32(oversized.data() + 2, 8);
  oversized[10] = static_cast<uint8_t>(check);
  oversized[11] = static_cast<uint8_t>(check >> 8);
  oversized.resize(kHeaderSize);
  Append(&oversized, heartbeat);
  w.Write("oversized-length-then-heartbeat", oversized);

  // Noise only: no magic at all, and magic halves only.
  w.Write("noise-no-magic", Bytes{'h', 'e', 'l', 'l', 'o', 0, 1, 2, 0xFE, 'R', 'R'});
  w.Write("noise-magic-halves", Bytes{'L', 'L', 'L', 'R', 'L', 'R', 'R', 'L'});

  std::printf("wrote %d inputs into %s\n", w.count, argv[1]);
  return w.ok ? 0 : 1;
}
