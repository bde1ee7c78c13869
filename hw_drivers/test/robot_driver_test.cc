// The driver against a fake robot on a loopback port: the whole lifecycle in lockstep, and every
// way a robot can fail (error report, silence, garbage, hanging up, another protocol version,
// nobody listening), each a LinkError naming the robot and what happened.
#include <gtest/gtest.h>

#include <functional>
#include <thread>

#include <sys/socket.h>

#include "crc32.h"
#include "robot_driver.h"

namespace ladder::link {
namespace {

using namespace std::chrono_literals;

// A robot played by a thread: accepts one connection and runs `script` on it.
class FakeRobot {
 public:
  explicit FakeRobot(const std::function<void(Connection&)>& script) : listener_(0) {
    thread_ = std::thread([this, script] {
      std::optional<Connection> c = listener_.Accept(5000ms);
      if (!c) return;
      try {
        script(*c);
      } catch (const LinkError&) {
        // the engine hung up: fine for a fake
      }
    });
  }
  ~FakeRobot() { thread_.join(); }
  Endpoint endpoint() const { return Endpoint{"127.0.0.1", listener_.port()}; }

 private:
  Listener listener_;
  std::thread thread_;
};

// Answers hello and then behaves as a kinematic robot in lockstep: p += v dt per command.
void GoodRobot(Connection& c) {
  Vec2 p = Vec2::Zero();
  double t = 0;
  for (;;) {
    std::optional<Frame> f = c.Receive(5000ms);
    if (!f) return;
    State s;
    if (std::holds_alternative<Hello>(f->message)) {
      c.Send(Hello{kLinkVersionMajor, kLinkVersionMinor, std::get<Hello>(f->message).robot});
      continue;
    }
    if (const auto* conf = std::get_if<Configure>(&f->message)) {
      p = conf->a_start;
    } else if (const auto* v = std::get_if<Velocity>(&f->message)) {
      p += v->velocity;
      t += 1;
      s.velocity = v->velocity;
    } else if (std::holds_alternative<Stop>(f->message)) {
      s.status = RobotStatus::kStopped;
    }
    s.t = t;
    s.position = p;
    c.Send(s);
  }
}

// Answers the hello, then runs `then`.
std::function<void(Connection&)> AfterHello(const std::function<void(Connection&)>& then) {
  return [then](Connection& c) {
    if (c.Receive(5000ms)) c.Send(Hello{});
    then(c);
  };
}

std::string FailureOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const LinkError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotDriver, TheWholeLifecycleInLockstep) {
  FakeRobot robot(GoodRobot);
  RobotDriver d("robot A", robot.endpoint(), 2000ms);
  d.Connect(0);
  Configure conf;
  conf.a_start = Vec2(5, 7);
  conf.lockstep = true;
  EXPECT_EQ(d.Configure(conf).position.x(), 5);
  EXPECT_EQ(d.lifecycle(), RobotDriver::Lifecycle::kInactive);
  d.Activate();
  for (int i = 0; i < 10; ++i) {
    d.Write(Velocity{Vec2(1.0, -0.5)});
    const State s = d.Read();
    EXPECT_DOUBLE_EQ(s.position.x(), 5 + (i + 1));
    EXPECT_DOUBLE_EQ(s.position.y(), 7 - 0.5 * (i + 1));
  }
  const State last = d.Deactivate();
  EXPECT_EQ(d.lifecycle(), RobotDriver::Lifecycle::kInactive);
  EXPECT_DOUBLE_EQ(last.position.x(), 15);
  d.Close();
  EXPECT_EQ(d.lifecycle(), RobotDriver::Lifecycle::kFinalized);
}

TEST(RobotDriver, CallsOutOfLifecycleOrderAreRefused) {
  FakeRobot robot(GoodRobot);
  RobotDriver d("robot B", robot.endpoint(), 2000ms);
  d.Connect(1);
  EXPECT_NE(FailureOf([&] { d.Write(Velocity{}); }).find("write needs the active state"),
            std::string::npos);
  EXPECT_NE(FailureOf([&] { d.Activate(); }).find("activate needs the inactive state"),
            std::string::npos);
}

TEST(RobotDriver, AnErrorReportNamesTheRobotAndTheReason) {
  FakeRobot robot(AfterHello([](Connection& c) {
    c.Receive(5000ms);
    c.Send(Error{7, "lost the ladder"});
  }));
  RobotDriver d("robot A", robot.endpoint(), 2000ms);
  d.Connect(0);
  const std::string why = FailureOf([&] { d.Configure(Configure{}); });
  EXPECT_NE(why.find("robot A (127.0.0.1:"), std::string::npos) << why;
  EXPECT_NE(why.find("reports error 7: lost the ladder"), std::string::npos) << why;
}

TEST(RobotDriver, SilenceIsATimeout) {
  FakeRobot robot(AfterHello([](Connection& c) {
    c.Receive(5000ms);  // the configure, unanswered
    c.Receive(1000ms);  // wait for the engine to give up (its stop)
  }));
  RobotDriver d("robot B", robot.endpoint(), 200ms);
  d.Connect(1);
  const std::string why = FailureOf([&] { d.Configure(Configure{}); });
  EXPECT_NE(why.find("sent nothing valid for 200 ms while the engine waited for the state after "
                     "configure"),
            std::string::npos)
      << why;
}

TEST(RobotDriver, GarbageIsNotAnAnswer) {
  FakeRobot robot(AfterHello([](Connection& c) {
    c.Receive(5000ms);
    const uint8_t junk[] = {'L', 'R', 1, 6, 0, 0,   0,   0,   3,   0,
                            0,   0,   9, 9, 9, 'n', 'o', 'i', 's', 'e'};
    ::send(c.fd(), junk, sizeof junk, MSG_NOSIGNAL);
    c.Receive(1000ms);
  }));
  RobotDriver d("robot A", robot.endpoint(), 300ms);
  d.Connect(0);
  const std::string why = FailureOf([&] { d.Configure(Configure{}); });
  // One refused frame (its magic dropped), then the rest of it skipped as stray bytes.
  EXPECT_NE(why.find("(1 malformed frame and 18 stray bytes, the first: a frame with a bad header "
                     "check"),
            std::string::npos)
      << why;
}

TEST(RobotDriver, ARobotThatHangsUpMidRun) {
  FakeRobot robot(AfterHello([](Connection& c) {
    c.Receive(5000ms);
    c.Send(State{});  // configure
    c.Receive(5000ms);
    c.Send(State{});  // activate
    c.Receive(5000ms);
    c.Close();  // gone after the first command
  }));
  RobotDriver d("robot B", robot.endpoint(), 2000ms);
  d.Connect(1);
  d.Configure(Configure{});
  d.Activate();
  const std::string why = FailureOf([&] {
    d.Write(Velocity{Vec2(1, 0)});
    d.Read();
  });
  EXPECT_NE(why.find("robot B"), std::string::npos) << why;
  EXPECT_NE(why.find("stopped answering while the engine waited for a state report"),
            std::string::npos)
      << why;
}

TEST(RobotDriver, AnotherProtocolVersionIsRefused) {
  FakeRobot robot([](Connection& c) {
    c.Receive(5000ms);
    // A hello framed as protocol version 2, correctly checked otherwise.
    std::vector<uint8_t> f = Encode(Hello{2, 0, 0}, 0);
    f[2] = 2;
    const uint32_t header = Crc32(f.data() + 2, 8);
    f[10] = static_cast<uint8_t>(header);
    f[11] = static_cast<uint8_t>(header >> 8);
    const uint32_t crc = Crc32(f.data() + 2, f.size() - 6);
    for (int i = 0; i < 4; ++i) f[f.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
    ::send(c.fd(), f.data(), f.size(), MSG_NOSIGNAL);
    c.Receive(1000ms);
  });
  RobotDriver d("robot A", robot.endpoint(), 300ms);
  const std::string why = FailureOf([&] { d.Connect(0); });
  EXPECT_NE(why.find("a frame of protocol version 2; this side speaks 1"), std::string::npos)
      << why;
}

TEST(RobotDriver, NobodyListening) {
  uint16_t port;
  { port = Listener(0).port(); }  // a port that was free a moment ago, now closed
  RobotDriver d("robot A", Endpoint{"127.0.0.1", port}, 500ms);
  const std::string why = FailureOf([&] { d.Connect(0); });
  EXPECT_NE(why.find("robot A: cannot connect to 127.0.0.1:" + std::to_string(port)),
            std::string::npos)
      << why;
}

TEST(Endpoint, ParsesHostAndPortAndSaysWhatIsWrong) {
  EXPECT_EQ(Endpoint::Parse("127.0.0.1:7400").port, 7400);
  EXPECT_EQ(Endpoint::Parse("localhost:7401").host, "127.0.0.1");
  for (const char* bad : {"7400", ":7400", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:70000",
                          "robot-a:7400", "127.0.0.1:74x0"}) {
    EXPECT_THROW(Endpoint::Parse(bad), LinkError) << bad;
  }
}

}  // namespace
}  // namespace ladder::link
