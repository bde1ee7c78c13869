// ladder-robotd's core: the two robots and the ladder behind the robot link (docs/hardware.md).
// Robot A is served on 127.0.0.1:port, robot B on port + 1; the physics is the spring-damper
// world's. In lockstep mode the emulator steps once both active robots have sent a command and
// answers each with its state; free-running, it steps at a fixed rate with the latest commands.
// A robot whose commands stop for longer than the watchdog time brakes to rest within its
// acceleration limit. Reported positions and forces can carry seeded Gaussian noise, and answers
// a fixed latency.
//
// No peer can lock a robot: a connection holds its robot only from its hello on (others may say
// hello meanwhile), one without a hello in time is closed, an engine that sends no valid frame
// for the idle time is dropped, and answers go out through a queue that never blocks, so an
// engine that does not read them stalls nobody and is dropped when they stay unread too long.
#ifndef LADDER_HW_DRIVERS_EMULATOR_H_
#define LADDER_HW_DRIVERS_EMULATOR_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace ladder::link {

struct EmulatorOptions {
  uint16_t port = 7400;     ///< robot A; robot B on port + 1
  bool lockstep = false;    ///< also set by a configure message asking for it
  double latency_ms = 0.0;  ///< added before every answer
  double noise = 0.0;       ///< standard deviation added to reported positions and forces
  uint64_t seed = 1;
  double watchdog_ms = 500.0;        ///< no valid command for this long: the robot brakes
  double rate_hz = 50.0;             ///< control steps per second when free-running
  double hello_timeout_ms = 3000.0;  ///< a connection without a hello for this long is closed
  double idle_timeout_ms = 5000.0;   ///< an engine without a valid frame for this long is dropped
  double send_timeout_ms = 3000.0;   ///< an engine that takes none of its answers for this long
                                     ///< (its queue stays full) is dropped
};

class Emulator {
 public:
  /// Binds both ports. @throws LinkError if a port is taken.
  explicit Emulator(const EmulatorOptions& options,
                    std::function<void(const std::string&)> log = nullptr);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  /// Serves until `stop` becomes true (checked at least every 50 ms).
  void Run(const std::atomic<bool>& stop);
  uint16_t port() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ladder::link

#endif  // LADDER_HW_DRIVERS_EMULATOR_H_
