// The emulator behind the robot link: in lockstep its motion is the spring-damper model's step
// for step; its watchdog brakes robots whose engine went silent; random bytes do not hurt it; no
// peer can lock a robot (a silent connection, half a frame, a flood that never reads its answers);
// the ladder-robotd process serves, logs and ends cleanly on SIGTERM.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <mutex>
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

// An emulator on a free pair of ports, served by a thread for the test's lifetime, its log kept.
class Served {
 public:
  explicit Served(EmulatorOptions o) {
    for (uint16_t port = static_cast<uint16_t>(20000 + (getpid() * 7) % 30000);; port += 2) {
      o.port = port;
      try {
        emulator_ = std::make_unique<Emulator>(o, [this](const std::string& line) {
          const std::lock_guard<std::mutex> lock(mutex_);
          log_ += line + "\n";
        });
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
  std::string Log() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  /// Waits at most `bound` for a log line containing `text`.
  bool WaitForLog(const std::string& text, std::chrono::milliseconds bound) const {
    for (const auto until = std::chrono::steady_clock::now() + bound;
         std::chrono::steady_clock::now() < until;) {
      if (Log().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(10ms);
    }
    return Log().find(text) != std::string::npos;
  }

 private:
  std::unique_ptr<Emulator> emulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::string log_;
};

Configure PaperConfigure(const Instance& i, bool lockstep) {
  Configure c;
  c.a_start = i.a_start;
  c.b_start = i.b_start;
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
    const Vec2 pa = sa.position, pb = sb.position;
    if ((pa - instance.a_goal).norm() < 0.5 && (pb - instance.b_goal).norm() < 0.5) break;
    const Vec2 ca = ToGoal(pa, instance.a_goal), cb = ToGoal(pb, instance.b_goal);
    a.Write(Velocity{ca});
    b.Write(Velocity{cb});
    sa = a.Read();
    sb = b.Read();
    model.Step(ca, cb);
    ASSERT_EQ(sa.position.x(), model.robot(0).x()) << "step " << steps;
    ASSERT_EQ(sb.position.y(), model.robot(1).y()) << "step " << steps;
    ASSERT_EQ(sa.force.x(), model.Sensed(0).x()) << "step " << steps;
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
  a.Write(Velocity{Vec2(1.0, 0.0)});  // then silence
  double fastest = 0.0;
  State last;
  for (auto until = std::chrono::steady_clock::now() + 1500ms;
       std::chrono::steady_clock::now() < until;) {
    last = a.Read();
    fastest = std::max(fastest, last.velocity.norm());
  }
  EXPECT_GT(fastest, 0.5) << "the robot never moved";
  EXPECT_EQ(last.status, RobotStatus::kStoppedByWatchdog);
  EXPECT_LT(last.velocity.norm(), 1e-9) << "the robot did not stop";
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

// Short timeouts for the tests of peers that misbehave; every wait of the tests is far longer, so
// that they hold on a loaded machine under AddressSanitizer.
EmulatorOptions ShortTimeouts() {
  EmulatorOptions o;
  o.hello_timeout_ms = 300;
  o.idle_timeout_ms = 600;
  o.send_timeout_ms = 600;
  return o;
}
constexpr auto kGenerous = 20s;

// What a peer saw until the emulator closed its connection (or `bound` passed).
struct Ending {
  bool closed = false;
  std::chrono::steady_clock::duration after{};  // from the `since` given
  std::vector<Error> errors;                    // the error frames it got before
};

Ending WaitUntilClosed(Connection& c, std::chrono::steady_clock::time_point since,
                       std::chrono::milliseconds bound) {
  Ending e;
  const auto until = std::chrono::steady_clock::now() + bound;
  try {
    while (std::chrono::steady_clock::now() < until) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      if (std::optional<Frame> f = c.Receive(std::max(left, 1ms))) {
        if (const Error* error = std::get_if<Error>(&f->message)) e.errors.push_back(*error);
      }
    }
  } catch (const LinkError&) {  // closed or reset: what the test waits for
    e.closed = true;
    e.after = std::chrono::steady_clock::now() - since;
  }
  return e;
}

// The first `n` bytes of a frame: a peer that stops in the middle of one.
std::vector<uint8_t> HalfFrame(const Message& m, size_t n) {
  std::vector<uint8_t> frame = Encode(m, 0);
  frame.resize(n);
  return frame;
}

void SendBytes(const Connection& c, const std::vector<uint8_t>& bytes) {
  ASSERT_EQ(::send(c.fd(), bytes.data(), bytes.size(), MSG_NOSIGNAL),
            static_cast<ssize_t>(bytes.size()));
}

// A real engine's whole exchange with one robot: hello, configure, activate, one step.
void ServesARealEngine(const Endpoint& endpoint, uint8_t robot) {
  const Instance instance = PaperFamilyInstance(400, 45, 100, 10, 1, 1);
  RobotDriver driver(robot == 0 ? "robot A" : "robot B", endpoint, 5000ms);
  ASSERT_NO_THROW(driver.Connect(robot));
  ASSERT_NO_THROW(driver.Configure(PaperConfigure(instance, false)));
  ASSERT_NO_THROW(driver.Activate());
  ASSERT_NO_THROW(driver.Write(Velocity{Vec2(1.0, 0.0)}));
  ASSERT_NO_THROW(driver.Deactivate());
}

TEST(EmulatorPeers, AConnectionThatSendsNothingHoldsNoRobotAndIsClosedAfterTheHelloTimeout) {
  Served served(ShortTimeouts());
  const auto since = std::chrono::steady_clock::now();
  Connection silent = Connection::Connect(served.A(), 5000ms);
  // A real engine is served at once, the silent connection notwithstanding.
  ServesARealEngine(served.A(), 0);
  const Ending e = WaitUntilClosed(silent, since, kGenerous);
  ASSERT_TRUE(e.closed) << "still open after " << kGenerous.count() << " s\n" << served.Log();
  EXPECT_GE(e.after, 300ms) << "closed before its hello timeout";
  ASSERT_EQ(e.errors.size(), 1u);
  EXPECT_EQ(e.errors[0].code, 9);
  EXPECT_EQ(e.errors[0].text, "closing the connection: no hello within 300 ms");
  EXPECT_TRUE(served.WaitForLog(
      "robot A: closed a connection that sent no hello within 300 ms (it sent nothing)", kGenerous))
      << served.Log();
}

TEST(EmulatorPeers, HalfAFrameHoldsNoRobotBeforeTheHelloAndIsDroppedAfterIt) {
  Served served(ShortTimeouts());
  // Before the hello: seven bytes of robot B's hello, then nothing. It holds nothing.
  Connection half_hello = Connection::Connect(served.B(), 5000ms);
  const auto since_b = std::chrono::steady_clock::now();
  SendBytes(half_hello, HalfFrame(Hello{kLinkVersionMajor, kLinkVersionMinor, 1}, 7));
  ServesARealEngine(served.B(), 1);
  const Ending b = WaitUntilClosed(half_hello, since_b, kGenerous);
  EXPECT_TRUE(b.closed) << served.Log();
  EXPECT_TRUE(
      served.WaitForLog("robot B: closed a connection that sent no hello within 300 ms "
                        "(it sent 7 bytes of an unfinished frame)",
                        kGenerous))
      << served.Log();

  // After the hello: robot A is this engine's, and it sends 20 bytes of a configure and stops.
  // Until the idle timeout, robot A refuses another engine; then it drops this one.
  const auto since_a = std::chrono::steady_clock::now();
  Connection half_configure = Connection::Connect(served.A(), 5000ms);
  half_configure.Send(Hello{kLinkVersionMajor, kLinkVersionMinor, 0});
  std::optional<Frame> hello = half_configure.Receive(5000ms);
  ASSERT_TRUE(hello && std::holds_alternative<Hello>(hello->message)) << served.Log();
  SendBytes(half_configure,
            HalfFrame(PaperConfigure(PaperFamilyInstance(400, 45, 100, 10, 1, 1), true), 20));
  const Ending a = WaitUntilClosed(half_configure, since_a, kGenerous);
  ASSERT_TRUE(a.closed) << "still open after " << kGenerous.count() << " s\n" << served.Log();
  EXPECT_GE(a.after, 600ms) << "dropped before its idle timeout";
  ASSERT_EQ(a.errors.size(), 1u);
  EXPECT_EQ(a.errors[0].code, 10);
  EXPECT_NE(a.errors[0].text.find("sends heartbeats"), std::string::npos) << a.errors[0].text;
  EXPECT_TRUE(
      served.WaitForLog("robot A: disconnected (no valid frame for 600 ms, only 20 bytes "
                        "of an unfinished frame); it brakes",
                        kGenerous))
      << served.Log();
  ServesARealEngine(served.A(), 0);
}

TEST(EmulatorPeers, AnEngineThatFallsSilentAfterItsHelloIsDroppedAndTheNextIsServed) {
  Served served(ShortTimeouts());
  Connection silent = Connection::Connect(served.A(), 5000ms);
  silent.Send(Hello{kLinkVersionMajor, kLinkVersionMinor, 0});
  std::optional<Frame> hello = silent.Receive(5000ms);
  ASSERT_TRUE(hello && std::holds_alternative<Hello>(hello->message)) << served.Log();
  // While it holds robot A, another engine is refused, saying why.
  RobotDriver other("robot A", served.A(), 5000ms);
  try {
    other.Connect(0);
    ADD_FAILURE() << "a second engine was let in";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("already has an engine connected"), std::string::npos)
        << e.what();
  }
  other.Close();
  EXPECT_TRUE(WaitUntilClosed(silent, std::chrono::steady_clock::now(), kGenerous).closed)
      << served.Log();
  EXPECT_TRUE(
      served.WaitForLog("robot A: disconnected (no valid frame for 600 ms); it brakes", kGenerous))
      << served.Log();
  ServesARealEngine(served.A(), 0);
}

// An engine of robot A with small socket buffers that says hello, then sends stop requests (16
// bytes, each answered with an 89-byte state) as fast as the socket takes them without reading,
// until the socket has taken nothing for 300 ms (or 16 MB went out).
Connection FloodingEngine(const Served& served) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  EXPECT_GE(fd, 0);
  Connection flooder(fd);
  const int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &small, sizeof small);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(served.A().port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  flooder.Send(Hello{kLinkVersionMajor, kLinkVersionMinor, 0});
  std::optional<Frame> hello = flooder.Receive(5000ms);
  EXPECT_TRUE(hello && std::holds_alternative<Hello>(hello->message)) << served.Log();
  std::vector<uint8_t> burst;
  for (uint32_t i = 0; i < 4096; ++i) {
    const std::vector<uint8_t> frame = Encode(Stop{}, i + 1);
    burst.insert(burst.end(), frame.begin(), frame.end());
  }
  size_t sent = 0, offset = 0;
  for (auto last_progress = std::chrono::steady_clock::now();
       std::chrono::steady_clock::now() - last_progress < 300ms && sent < (16u << 20);) {
    const ssize_t n =
        ::send(fd, burst.data() + offset, burst.size() - offset, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<size_t>(n);
      offset = (offset + static_cast<size_t>(n)) % burst.size();
      last_progress = std::chrono::steady_clock::now();
    } else if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      break;  // already dropped
    } else {
      std::this_thread::sleep_for(1ms);
    }
  }
  EXPECT_GT(sent, 100000u) << "the flood hardly started";
  return flooder;
}

constexpr const char* kDroppedForNotReading =
    "robot A: disconnected (it does not read its answers: its socket stayed full for 600 ms, ";

TEST(EmulatorPeers, AFloodThatNeverReadsItsAnswersStallsNobodyAndIsDropped) {
  Served served(ShortTimeouts());
  Connection flooder = FloodingEngine(served);
  // The other robot is served meanwhile: the emulator does not wait on robot A's engine.
  ServesARealEngine(served.B(), 1);
  EXPECT_TRUE(served.WaitForLog(kDroppedForNotReading, kGenerous)) << served.Log();
  // And once it is dropped, robot A serves the next engine.
  ServesARealEngine(served.A(), 0);
}

TEST(EmulatorPeers, AnEngineThatReadsTooLittleToKeepItsSocketFromFillingIsDroppedToo) {
  EmulatorOptions o = ShortTimeouts();
  o.send_timeout_ms = 2000;  // so that it is still connected when it starts reading
  Served served(o);
  Connection flooder = FloodingEngine(served);
  // It takes 4 KB every 20 ms, less than its requests ask for: its socket never empties, so that
  // reading now and then is no excuse.
  bool dropped = false;
  for (auto until = std::chrono::steady_clock::now() + kGenerous;
       !dropped && std::chrono::steady_clock::now() < until;) {
    uint8_t bytes[4096];
    ::recv(flooder.fd(), bytes, sizeof bytes, MSG_DONTWAIT);
    std::this_thread::sleep_for(20ms);
    dropped = served.Log().find(
                  "robot A: disconnected (it does not read its answers: its socket "
                  "stayed full for 2000 ms, ") != std::string::npos;
  }
  EXPECT_TRUE(dropped) << served.Log();
  ServesARealEngine(served.A(), 0);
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

TEST(Robotd, TakesItsTimeoutsFromItsFlags) {
  const std::string log =
      testing::ScratchDir(::testing::TempDir(), "ladder-robotd") + "/robotd-timeouts.log";
  testing::RobotdProcess robotd(
      LADDER_ROBOTD,
      {"--hello-timeout-ms", "200", "--idle-timeout-ms", "400", "--send-timeout-ms", "700"}, log);
  Connection silent =
      Connection::Connect(Endpoint{"127.0.0.1", static_cast<uint16_t>(robotd.port() + 1)}, 5000ms);
  EXPECT_TRUE(WaitUntilClosed(silent, std::chrono::steady_clock::now(), kGenerous).closed);
  Connection idle = Connection::Connect(Endpoint{"127.0.0.1", robotd.port()}, 5000ms);
  idle.Send(Hello{kLinkVersionMajor, kLinkVersionMinor, 0});
  EXPECT_TRUE(WaitUntilClosed(idle, std::chrono::steady_clock::now(), kGenerous).closed);
  const std::string text = robotd.Log();
  EXPECT_NE(text.find("robot B: closed a connection that sent no hello within 200 ms"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("robot A: disconnected (no valid frame for 400 ms)"), std::string::npos)
      << text;
  for (const char* flag : {"--hello-timeout-ms", "--idle-timeout-ms", "--send-timeout-ms"}) {
    const testing::CliResult bad = testing::RunProgram(LADDER_ROBOTD, {flag, "0"});
    EXPECT_EQ(bad.exit_code, 2) << flag;
    EXPECT_NE(bad.err.find(std::string(flag) + ": Value 0 not in range"), std::string::npos)
        << bad.err;
  }
}

}  // namespace
}  // namespace ladder::link
