// The emulator behind the robot link: in lockstep its motion is the spring-damper model's step
// for step; its watchdog brakes robots whose engine went silent; random bytes do not hurt it; the
// ladder-robotd process serves, logs and ends cleanly on SIGTERM.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <random>
#include <thread>

#include "cli_runner.h"
#include "emulator.h"
#include "instance.h"
#include "robot_driver.h"
#include "robotd_process.h"
#include "spring_damper_model.h"

namespace ladder::link {
namespace {

using namespace std::chrono_literals;

// An emulator on a free pair of ports, served by a thread for the test's lifetime.
class Served {
 public:
  explicit Served(EmulatorOptions o) {
    for (uint16_t port = static_cast<uint16_t>(20000 + (getpid() * 7) % 30000);; port += 2) {
      o.port = port;
      try {
        emulator_ = std::make_unique<Emulator>(o);
        break;
      } catch (const LinkError&) {
      }
    }
    thread_ = std::thread([this] { emulator_->Run(stop_); });
  }
  ~Served() {
    stop_ = true;
    thread_.join();
  }
  Endpoint A() const { return Endpoint{"127.0.0.1", emulator_->port()}; }
  Endpoint B() const { return Endpoint{"127.0.0.1", static_cast<uint16_t>(emulator_->port() + 1)}; }

 private:
  std::unique_ptr<Emulator> emulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

Configure PaperConfigure(const Instance& i, bool lockstep) {
  Configure c;
  c.a_start[0] = i.a_start.x();
  c.a_start[1] = i.a_start.y();
  c.b_start[0] = i.b_start.x();
  c.b_start[1] = i.b_start.y();
  c.ladder_length = i.ladder_length;
  c.robot_radius = i.robot_radius;
  c.max_speed = i.max_speed;
  c.dt = i.dt;
  c.lockstep = lockstep;
  return c;
}

// Straight to the goal at full speed, never past it.
Vec2 ToGoal(const Vec2& p, const Vec2& goal) {
  const Vec2 d = goal - p;
  return d.norm() <= 1.0 ? d : Vec2(d / d.norm());
}

TEST(Emulator, InLockstepItsMotionIsTheSpringDamperModelsStepForStep) {
  gsl_set_error_handler_off();
  Served served(EmulatorOptions{});
  const Instance instance = PaperFamilyInstance(400, 45, 100, 10, 1, 1);
  RobotDriver a("robot A", served.A(), 2000ms), b("robot B", served.B(), 2000ms);
  a.Connect(0);
  b.Connect(1);
  State sa = a.Configure(PaperConfigure(instance, true));
  State sb = b.Configure(PaperConfigure(instance, true));
  a.Activate();
  b.Activate();
  spring_damper::Model model(spring_damper::Parameters{});
  model.Reset(instance);
  int steps = 0;
  for (; steps < 2000; ++steps) {
    const Vec2 pa(sa.position[0], sa.position[1]), pb(sb.position[0], sb.position[1]);
    if ((pa - instance.a_goal).norm() < 0.5 && (pb - instance.b_goal).norm() < 0.5) break;
    const Vec2 ca = ToGoal(pa, instance.a_goal), cb = ToGoal(pb, instance.b_goal);
    a.Write(Velocity{ca.x(), ca.y()});
    b.Write(Velocity{cb.x(), cb.y()});
    sa = a.Read();
    sb = b.Read();
    model.Step(ca, cb);
    ASSERT_EQ(sa.position[0], model.robot(0).x()) << "step " << steps;
    ASSERT_EQ(sb.position[1], model.robot(1).y()) << "step " << steps;
    ASSERT_EQ(sa.force[0], model.Sensed(0).x()) << "step " << steps;
    EXPECT_EQ(sa.t, steps + 1.0);
  }
  EXPECT_GE(steps, 399);
  EXPECT_LT(steps, 2000) << "the robots did not arrive";
  a.Deactivate();
  b.Deactivate();
}

TEST(Emulator, ItsWatchdogBrakesTheRobotsOfASilentEngine) {
  EmulatorOptions o;
  o.watchdog_ms = 100;
  o.rate_hz = 200;
  Served served(o);
  const Instance instance = PaperFamilyInstance(400, 45, 100, 10, 1, 1);
  RobotDriver a("robot A", served.A(), 2000ms);
  a.Connect(0);
  a.Configure(PaperConfigure(instance, false));
  a.Activate();
  a.Write(Velocity{1.0, 0.0});  // then silence
  double fastest = 0.0;
  State last;
  for (auto until = std::chrono::steady_clock::now() + 1500ms;
       std::chrono::steady_clock::now() < until;) {
    last = a.Read();
    fastest = std::max(fastest, std::hypot(last.velocity[0], last.velocity[1]));
  }
  EXPECT_GT(fastest, 0.5) << "the robot never moved";
  EXPECT_EQ(last.status, RobotStatus::kStoppedByWatchdog);
  EXPECT_LT(std::hypot(last.velocity[0], last.velocity[1]), 1e-9) << "the robot did not stop";
}

TEST(Emulator, RandomBytesDoNotHurtIt) {
  Served served(EmulatorOptions{});
  {
    Connection raw = Connection::Connect(served.A(), 1000ms);
    std::mt19937 rng(99);
    std::vector<uint8_t> junk(5000);
    for (auto& byte : junk) byte = static_cast<uint8_t>(rng());
    ::send(raw.fd(), junk.data(), junk.size(), MSG_NOSIGNAL);
    // Then a real hello on the same connection: answered.
    raw.Send(Hello{kLinkVersionMajor, kLinkVersionMinor, 0});
    bool answered = false;
    while (std::optional<Frame> f = raw.Receive(1000ms)) {
      if (std::holds_alternative<Hello>(f->message)) {
        answered = true;
        break;
      }
    }
    EXPECT_TRUE(answered);
  }
  // And a new engine can connect and work afterwards.
  std::this_thread::sleep_for(50ms);
  RobotDriver a("robot A", served.A(), 2000ms);
  EXPECT_NO_THROW(a.Connect(0));
}

TEST(Robotd, ServesLogsAndEndsCleanlyOnSigterm) {
  const std::string log =
      testing::ScratchDir(::testing::TempDir(), "ladder-robotd") + "/robotd.log";
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep"}, log);
  const uint16_t port = robotd.port();
  RobotDriver b("robot B", Endpoint{"127.0.0.1", static_cast<uint16_t>(port + 1)}, 5000ms);
  ASSERT_NO_THROW(b.Connect(1));
  // The log line comes when the emulator has seen the hello; wait for it however slow the
  // machine, then end the emulator as a service manager would.
  for (int i = 0; i < 1000 && robotd.Log().find("robot B: connected") == std::string::npos; ++i) {
    std::this_thread::sleep_for(10ms);
  }
  const int status = robotd.Kill(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  const std::string text = robotd.Log();
  EXPECT_NE(text.find("serving robot A on 127.0.0.1:" + std::to_string(port)), std::string::npos)
      << text;
  EXPECT_NE(text.find("robot B: connected"), std::string::npos) << text;
  EXPECT_NE(text.find("stopped"), std::string::npos) << text;
  // Bad flags and a taken port are exit 2 with one sentence.
  EXPECT_EQ(testing::RunProgram(LADDER_ROBOTD, {"--port", "0"}).exit_code, 2);
  Listener taken(port);
  const testing::CliResult busy =
      testing::RunProgram(LADDER_ROBOTD, {"--port", std::to_string(port)});
  EXPECT_EQ(busy.exit_code, 2);
  EXPECT_NE(busy.err.find("choose another --port"), std::string::npos) << busy.err;
}

}  // namespace
}  // namespace ladder::link
