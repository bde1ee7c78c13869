#include "robot_driver.h"

namespace ladder::link {

const char* LifecycleName(RobotDriver::Lifecycle l) {
  switch (l) {
    case RobotDriver::Lifecycle::kUnconfigured:
      return "unconfigured";
    case RobotDriver::Lifecycle::kInactive:
      return "inactive";
    case RobotDriver::Lifecycle::kActive:
      return "active";
    case RobotDriver::Lifecycle::kFinalized:
      return "finalized";
  }
  return "?";
}

RobotDriver::RobotDriver(std::string name, Endpoint endpoint, std::chrono::milliseconds timeout)
    : name_(std::move(name)), endpoint_(std::move(endpoint)), timeout_(timeout) {}

RobotDriver::~RobotDriver() {
  Close();
}

void RobotDriver::Fail(const std::string& what) {
  Stop();
  throw LinkError(name_ + " (" + endpoint_.ToString() + "): " + what);
}

void RobotDriver::Require(Lifecycle state, const char* call) const {
  if (lifecycle_ != state || !connection_) {
    throw LinkError(name_ + ": " + call + " needs the " + LifecycleName(state) +
                    " state, the driver is " + LifecycleName(lifecycle_) +
                    (connection_ ? "" : " and not connected"));
  }
}

void RobotDriver::Connect(uint8_t robot) {
  try {
    connection_ = Connection::Connect(endpoint_, timeout_);
    connection_->Send(Hello{kLinkVersionMajor, kLinkVersionMinor, robot});
  } catch (const LinkError& e) {
    connection_.reset();
    throw LinkError(name_ + ": " + e.what());
  }
  const Frame f = Expect("its hello");
  const auto* hello = std::get_if<Hello>(&f.message);
  if (hello == nullptr) {
    Fail(std::string("answered the hello with a ") + MessageTypeName(TypeOf(f.message)));
  }
  if (hello->major != kLinkVersionMajor) {
    Fail("speaks robot-link version " + std::to_string(hello->major) + "." +
         std::to_string(hello->minor) + ", this engine " + std::to_string(kLinkVersionMajor) + "." +
         std::to_string(kLinkVersionMinor));
  }
  lifecycle_ = Lifecycle::kUnconfigured;
}

Frame RobotDriver::Expect(const char* waiting_for) {
  if (!connection_) throw LinkError(name_ + ": not connected");
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    std::optional<Frame> f;
    try {
      f = connection_->Receive(std::max(left, std::chrono::milliseconds(0)));
    } catch (const LinkError& e) {
      Fail(std::string("stopped answering while the engine waited for ") + waiting_for + " (" +
           e.what() + ")");
    }
    if (!f) {
      std::string why = "sent nothing valid for " + std::to_string(timeout_.count()) +
                        " ms while the engine waited for " + waiting_for;
      if (const std::string refused = connection_->DescribeRefused(); !refused.empty()) {
        why += " (" + refused + ", the first: " + connection_->first_malformed() + ")";
      }
      Fail(why);
    }
    if (std::holds_alternative<Heartbeat>(f->message)) continue;
    if (const auto* e = std::get_if<Error>(&f->message)) {
      Fail("reports error " + std::to_string(e->code) + ": " + e->text);
    }
    return *f;
  }
}

State RobotDriver::ExpectState(const char* waiting_for) {
  return Accept(Expect(waiting_for));
}

State RobotDriver::Accept(const Frame& f) {
  const auto* s = std::get_if<State>(&f.message);
  if (s == nullptr) {
    Fail(std::string("sent a ") + MessageTypeName(TypeOf(f.message)) + " where a state was due");
  }
  if (s->status == RobotStatus::kFault) Fail("reports a fault in its state");
  return *s;
}

State RobotDriver::Configure(const link::Configure& configure) {
  Require(Lifecycle::kUnconfigured, "configure");
  try {
    connection_->Send(configure);
  } catch (const LinkError& e) {
    Fail(e.what());
  }
  State s = ExpectState("the state after configure");
  lifecycle_ = Lifecycle::kInactive;
  return s;
}

State RobotDriver::Activate() {
  Require(Lifecycle::kInactive, "activate");
  try {
    connection_->Send(link::Activate{});
  } catch (const LinkError& e) {
    Fail(e.what());
  }
  State s = ExpectState("the state after activate");
  lifecycle_ = Lifecycle::kActive;
  return s;
}

void RobotDriver::Write(const Velocity& command) {
  Require(Lifecycle::kActive, "write");
  try {
    connection_->Send(command);
  } catch (const LinkError& e) {
    Fail(e.what());
  }
}

State RobotDriver::Read() {
  Require(Lifecycle::kActive, "read");
  return ExpectState("a state report");
}

State RobotDriver::ReadLatest() {
  Require(Lifecycle::kActive, "read");
  State latest = ExpectState("a state report");
  for (;;) {
    std::optional<Frame> f;
    try {
      f = connection_->Receive(std::chrono::milliseconds(0));
    } catch (const LinkError& e) {
      Fail(std::string("stopped answering while the engine read its state reports (") + e.what() +
           ")");
    }
    if (!f) return latest;
    if (std::holds_alternative<Heartbeat>(f->message)) continue;
    if (const auto* e = std::get_if<Error>(&f->message)) {
      Fail("reports error " + std::to_string(e->code) + ": " + e->text);
    }
    latest = Accept(*f);
  }
}

State RobotDriver::Deactivate() {
  Require(Lifecycle::kActive, "deactivate");
  try {
    connection_->Send(link::Stop{});
    connection_->Send(link::Deactivate{});
  } catch (const LinkError& e) {
    Fail(e.what());
  }
  State s;
  // The state answering stop, then the one answering deactivate.
  ExpectState("the state after stop");
  s = ExpectState("the state after deactivate");
  lifecycle_ = Lifecycle::kInactive;
  return s;
}

void RobotDriver::Stop() noexcept {
  if (!connection_ || !connection_->open()) return;
  try {
    connection_->Send(link::Stop{});
  } catch (...) {
  }
}

void RobotDriver::Close() noexcept {
  if (lifecycle_ == Lifecycle::kActive) Stop();
  connection_.reset();
  lifecycle_ = Lifecycle::kFinalized;
}

}  // namespace ladder::link
