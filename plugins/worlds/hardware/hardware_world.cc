// The hardware world: a run's physics is two real robots (or ladder-robotd, which emulates them
// behind the same protocol), driven through the robot link (hw_drivers/, docs/hardware.md).
// Reset connects to both robots, configures them with the instance and activates them; each step
// sends both commands and reads both state reports; the world ends by deactivating both. Any fault
// of either robot (no answer within timeout_ms, garbage only, an error report, a fault or a
// watchdog stop in its state) sends stop to both and ends the run with an error naming the robot.
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ladder/plugin.h"
#include "robot_driver.h"

namespace ladder::hardware {

using link::Endpoint;
using link::LinkError;
using link::RobotDriver;

class HardwareWorld {
 public:
  static constexpr const char* kName = "hardware";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "two robots (or ladder-robotd) driven through the robot link; faults end the run with an "
      "error naming the robot";
  static constexpr ParamSpec kParams[] = {
      StringParam("a_endpoint", "127.0.0.1:7400", "robot A's host:port"),
      StringParam("b_endpoint", "127.0.0.1:7401", "robot B's host:port"),
      DoubleParam("rate_hz", 50.0, 0.01, 10000.0,
                  "control steps per second when not in lockstep (the engine paces itself)"),
      DoubleParam("timeout_ms", 1000.0, 1.0, 3.6e6,
                  "longest wait for a robot's answer before the run fails"),
      BoolParam("lockstep", false,
                "true: each robot advances one control step per command (emulator, tests); "
                "false: robots run on their own clocks")};

  explicit HardwareWorld(const ParamValues& params)
      : a_endpoint_(Parse(params.String("a_endpoint"), "a_endpoint")),
        b_endpoint_(Parse(params.String("b_endpoint"), "b_endpoint")),
        period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(1.0 / params.Double("rate_hz")))),
        timeout_(static_cast<int64_t>(params.Double("timeout_ms"))),
        lockstep_(params.Bool("lockstep")) {
    if (a_endpoint_.ToString() == b_endpoint_.ToString()) {
      throw std::invalid_argument("a_endpoint and b_endpoint are both " + a_endpoint_.ToString() +
                                  "; each robot needs its own endpoint");
    }
  }

  ~HardwareWorld() {
    // Best effort: leave both robots stopped and inactive; never throw from here.
    for (auto& d : {&a_, &b_}) {
      if (*d && (*d)->lifecycle() == RobotDriver::Lifecycle::kActive) {
        try {
          (*d)->Deactivate();
        } catch (const std::exception&) {
        }
      }
      if (*d) (*d)->Close();
    }
  }

  HardwareWorld(const HardwareWorld&) = delete;
  HardwareWorld& operator=(const HardwareWorld&) = delete;

  // The two robots: the sweep runner never runs two instances naming one of them at once (ABI
  // 1.3), so a sweep on several threads takes turns on a robot pair instead of connecting twice
  // (the robot would refuse the second engine), and runs other pairs in parallel.
  std::vector<std::string> ExclusiveResources() const {
    return {"robot at " + a_endpoint_.ToString(), "robot at " + b_endpoint_.ToString()};
  }

  void Reset(const Instance& instance, WorldState* state) {
    if (a_) throw std::logic_error("the hardware world is reset once per run");
    a_.emplace("robot A", a_endpoint_, timeout_);
    b_.emplace("robot B", b_endpoint_, timeout_);
    link::Configure configure;
    configure.a_start = instance.a_start;
    configure.b_start = instance.b_start;
    configure.ladder_length = instance.ladder_length;
    configure.robot_radius = instance.robot_radius;
    configure.max_speed = instance.max_speed;
    configure.dt = instance.dt;
    configure.lockstep = lockstep_;
    Guarded([&] {
      a_->Connect(0);
      b_->Connect(1);
      a_->Configure(configure);
      b_->Configure(configure);
      const link::State sa = a_->Activate();
      const link::State sb = b_->Activate();
      Report(sa, sb, state);
    });
    next_tick_ = std::chrono::steady_clock::now() + period_;
  }

  void Step(const Vec2& command_a, const Vec2& command_b, WorldState* state) {
    if (!a_) throw std::logic_error("the hardware world was stepped before its reset");
    Guarded([&] {
      if (!lockstep_) {
        std::this_thread::sleep_until(next_tick_);
        next_tick_ += period_;
        // A loop that fell behind does not try to catch up with a burst of commands.
        const auto now = std::chrono::steady_clock::now();
        if (next_tick_ < now) next_tick_ = now + period_;
      }
      a_->Write(link::Velocity{command_a});
      b_->Write(link::Velocity{command_b});
      const link::State sa = lockstep_ ? a_->Read() : a_->ReadLatest();
      const link::State sb = lockstep_ ? b_->Read() : b_->ReadLatest();
      Report(sa, sb, state);
    });
  }

 private:
  static Endpoint Parse(const std::string& text, const char* param) {
    try {
      return Endpoint::Parse(text);
    } catch (const LinkError& e) {
      throw std::invalid_argument(std::string(param) + ": " + e.what());
    }
  }

  // Runs `body`; on any failure both robots are told to stop before the error leaves the world.
  template <class Body>
  void Guarded(Body&& body) {
    try {
      body();
    } catch (const std::exception& e) {
      a_->Stop();
      b_->Stop();
      throw std::runtime_error(std::string(e.what()) + "; stop sent to both robots");
    }
  }

  static void Check(const link::State& s, const char* robot) {
    if (s.status == link::RobotStatus::kStoppedByWatchdog) {
      throw LinkError(std::string(robot) +
                      " reports that its watchdog stopped it (its commands came too late)");
    }
    if (s.status == link::RobotStatus::kStopped) {
      throw LinkError(std::string(robot) + " reports that it is stopped");
    }
  }

  static void Report(const link::State& sa, const link::State& sb, WorldState* state) {
    Check(sa, "robot A");
    Check(sb, "robot B");
    int r = 0;
    for (const link::State* s : {&sa, &sb}) {
      state->position[r] = s->position;
      state->ladder_end[r] = s->ladder_end;
      state->spring[r] = state->ladder_end[r] - state->position[r];
      state->force[r] = s->force;
      ++r;
    }
  }

  Endpoint a_endpoint_, b_endpoint_;
  std::chrono::steady_clock::duration period_;
  std::chrono::milliseconds timeout_;
  bool lockstep_;
  std::optional<RobotDriver> a_, b_;
  std::chrono::steady_clock::time_point next_tick_;
};

}  // namespace ladder::hardware

LADDER_EXPORT_WORLD(ladder::hardware::HardwareWorld)
