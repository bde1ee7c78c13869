// The engine's side of the robot link for one robot, with the lifecycle of ros2_control's
// hardware interfaces: unconfigured -> (Configure) -> inactive -> (Activate) -> active ->
// (Deactivate) -> inactive; Connect first, Close at the end. Each call waits at most its timeout
// for the robot's answer and fails with a LinkError that names the robot and what happened; a
// failing driver sends stop (best effort) before it throws.
#ifndef LADDER_HW_DRIVERS_ROBOT_DRIVER_H_
#define LADDER_HW_DRIVERS_ROBOT_DRIVER_H_

#include <chrono>
#include <optional>
#include <string>

#include "robot_link.h"
#include "tcp.h"

namespace ladder::link {

class RobotDriver {
 public:
  enum class Lifecycle { kUnconfigured, kInactive, kActive, kFinalized };

  /// `name` appears in every message ("robot A").
  RobotDriver(std::string name, Endpoint endpoint, std::chrono::milliseconds timeout);
  RobotDriver(const RobotDriver&) = delete;
  RobotDriver& operator=(const RobotDriver&) = delete;
  ~RobotDriver();

  /// TCP connection and the hello exchange (same major version). @throws LinkError
  void Connect(uint8_t robot);
  /// Sends the instance; the robot answers with its first state. @throws LinkError
  State Configure(const link::Configure& configure);
  /// Starts accepting velocity commands; answers with a state. @throws LinkError
  State Activate();
  /// The command for the next control step. @throws LinkError
  void Write(const Velocity& command);
  /// The robot's next state report. @throws LinkError (timeout, error report, garbage only)
  State Read();
  /// The newest state report: waits for one (as Read), then takes every report already received
  /// and returns the last, so a free-running robot's queue never lags the engine. @throws LinkError
  State ReadLatest();
  /// Stop and deactivate; the robot answers with a state. @throws LinkError
  State Deactivate();
  /// Stop now, never throws (used on every failure path).
  void Stop() noexcept;
  void Close() noexcept;

  Lifecycle lifecycle() const { return lifecycle_; }
  const std::string& name() const { return name_; }

 private:
  [[noreturn]] void Fail(const std::string& what);
  // The next frame that is not a heartbeat; error reports and timeouts throw.
  Frame Expect(const char* waiting_for);
  State ExpectState(const char* waiting_for);
  // Checks a state report's status and returns it.
  State Accept(const Frame& f);
  void Require(Lifecycle state, const char* call) const;

  std::string name_;
  Endpoint endpoint_;
  std::chrono::milliseconds timeout_;
  std::optional<Connection> connection_;
  Lifecycle lifecycle_ = Lifecycle::kUnconfigured;
};

const char* LifecycleName(RobotDriver::Lifecycle l);

}  // namespace ladder::link

#endif  // LADDER_HW_DRIVERS_ROBOT_DRIVER_H_
