#include "emulator.h"

#include <poll.h>

#include <array>
#include <cstddef>
#include <optional>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "robot_link.h"
#include "spring_damper_model.h"
#include "tcp.h"

namespace ladder::link {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const char* kRobotNames[2] = {"robot A", "robot B"};

// Above this many unsent bytes of answers, an engine's requests are not read until it takes some:
// a flood of requests that never reads its answers fills its own socket, not the emulator's memory.
constexpr size_t kQueueHighWater = 64 * 1024;
// Free-running states are sent whether or not the engine asks; beyond this many unsent bytes the
// engine is dropped at once rather than after the send timeout.
constexpr size_t kQueueLimit = 1024 * 1024;
// Connections waiting for their hello, per robot; a new one closes the oldest beyond this.
constexpr size_t kMaxWaiting = 16;

using Millis = std::chrono::duration<double, std::milli>;

std::string MsText(double ms) {
  return std::to_string(static_cast<int64_t>(ms)) + " ms";
}

// A connection that has not said hello yet: it holds no robot, and is closed if its hello does not
// come within the hello timeout.
struct Waiting {
  Connection connection;
  Clock::time_point since;
};

// What a peer sent that was not a frame: "7 bytes of an unfinished frame", "nothing".
std::string Leftovers(const Connection& c) {
  std::string out = c.DescribeRefused();
  if (c.unfinished_bytes() > 0) {
    out += (out.empty() ? "" : " and ") + std::to_string(c.unfinished_bytes()) +
           " bytes of an unfinished frame";
  }
  return out;
}

// One robot's endpoint and what its engine has told it.
struct Session {
  std::optional<Connection> connection;
  Clock::time_point last_frame;  // the engine's last valid frame (the idle timeout)
  // Since when its socket has been full, with answers queued behind it (the send timeout); empty
  // while everything sent has been taken.
  std::optional<Clock::time_point> full_since;
  bool configured = false, active = false, stopped = false, watchdog = false;
  bool has_command = false;
  Vec2 command = Vec2::Zero();
  Clock::time_point last_command;
  uint64_t malformed_seen = 0;
  uint64_t stray_seen = 0;
};

std::string Format(const Vec2& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ")";
  return s.str();
}

bool SameInstance(const Configure& a, const Configure& b) {
  return a.a_start == b.a_start && a.b_start == b.b_start && a.ladder_length == b.ladder_length &&
         a.robot_radius == b.robot_radius && a.max_speed == b.max_speed && a.dt == b.dt &&
         a.lockstep == b.lockstep;
}

}  // namespace

struct Emulator::Impl {
  EmulatorOptions options;
  std::function<void(const std::string&)> log;
  Listener listener_a, listener_b;
  std::array<Session, 2> sessions;
  std::array<std::vector<Waiting>, 2> waiting;
  spring_damper::Model model{spring_damper::Parameters{}};
  bool model_ready = false;
  bool lockstep = false;
  std::optional<link::Configure> instance;
  std::mt19937_64 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};
  Clock::time_point last_step = Clock::now();

  Impl(const EmulatorOptions& o, std::function<void(const std::string&)> l)
      : options(o),
        log(std::move(l)),
        listener_a(o.port),
        listener_b(static_cast<uint16_t>(listener_a.port() + 1)),
        lockstep(o.lockstep),
        rng(o.seed) {
    if (!log) log = [](const std::string&) {};
  }

  double Noise() { return options.noise > 0 ? options.noise * gauss(rng) : 0.0; }

  State StateOf(int r) {
    State s;
    s.t = model_ready ? model.time() : 0.0;
    if (model_ready) {
      // The noise is drawn in this order (x before y, the position before the force), so that a
      // seed gives the same states.
      s.position = model.robot(r);
      s.position.x() += Noise();
      s.position.y() += Noise();
      s.velocity = model.robot_velocity(r);
      s.ladder_end = model.End(r);
      s.force = model.Sensed(r);
      s.force.x() += Noise();
      s.force.y() += Noise();
    } else if (instance) {
      s.position = r == 0 ? instance->a_start : instance->b_start;
    }
    const Session& session = sessions[r];
    s.status = session.watchdog  ? RobotStatus::kStoppedByWatchdog
               : session.stopped ? RobotStatus::kStopped
                                 : RobotStatus::kOk;
    return s;
  }

  // Queues an answer and sends what the socket takes now; never waits for the engine to read.
  void Answer(int r, const Message& m) {
    Session& s = sessions[r];
    if (!s.connection) return;
    if (options.latency_ms > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(options.latency_ms));
    }
    s.connection->Enqueue(m);
    Flush(r);
  }

  void Flush(int r) {
    Session& s = sessions[r];
    if (!s.connection || s.connection->queued() == 0) return;
    try {
      s.connection->Flush();
    } catch (const LinkError& e) {
      Drop(r, e.what());
      return;
    }
    // An engine that reads keeps its socket from filling (loopback takes megabytes a
    // millisecond); one whose socket stays full does not read, however little it takes.
    if (s.connection->queued() == 0) {
      s.full_since.reset();
    } else if (!s.full_since) {
      s.full_since = Clock::now();
    }
    if (s.connection->queued() > kQueueLimit) {
      Drop(r, "more than " + std::to_string(kQueueLimit) + " bytes of its answers unread");
    }
  }

  void Drop(int r, const std::string& why) {
    log(std::string(kRobotNames[r]) + ": disconnected (" + why + "); it brakes");
    sessions[r] = Session{};
    if (model_ready) model.SetBraking(r, true);
  }

  // An engine that is silent too long, or does not take its answers, gives its robot up. A silent
  // one is told why first (best effort: it may not read either).
  void CheckTimeouts(int r) {
    Session& s = sessions[r];
    if (!s.connection) return;
    const auto now = Clock::now();
    if (s.full_since && Millis(now - *s.full_since).count() > options.send_timeout_ms) {
      Drop(r, "it does not read its answers: its socket stayed full for " +
                  MsText(options.send_timeout_ms) + ", " + std::to_string(s.connection->queued()) +
                  " bytes more waiting");
    } else if (Millis(now - s.last_frame).count() > options.idle_timeout_ms) {
      const std::string left = Leftovers(*s.connection);
      const std::string why = "no valid frame for " + MsText(options.idle_timeout_ms) +
                              (left.empty() ? "" : ", only " + left);
      Answer(r, Error{10, "closing the connection: " + why +
                              "; an engine with nothing to say sends heartbeats"});
      if (s.connection) Drop(r, why);
    }
  }

  void OnConfigure(int r, const link::Configure& c) {
    // Both robots of one run configure the same instance and must share one model; anything else
    // (another instance, a robot configuring again, or no partner configured: a new run) starts
    // the physics afresh.
    const bool joins_partner = instance && SameInstance(*instance, c) && !sessions[r].configured &&
                               sessions[1 - r].configured;
    if (!joins_partner) {
      Instance i;
      i.a_start = c.a_start;
      i.b_start = c.b_start;
      i.a_goal = i.a_start;
      i.b_goal = i.b_start;
      i.ladder_length = c.ladder_length;
      i.robot_radius = c.robot_radius;
      i.max_speed = c.max_speed;
      i.dt = c.dt;
      try {
        model.Reset(i);
      } catch (const std::exception& e) {
        Answer(r, Error{4, std::string("cannot configure: ") + e.what()});
        return;
      }
      model_ready = true;
      instance = c;
      lockstep = options.lockstep || c.lockstep;
      for (Session& s : sessions) s.configured = s.active = s.has_command = false;
      log(std::string(kRobotNames[r]) + ": configured A at " + Format(i.a_start) + ", B at " +
          Format(i.b_start) + ", ladder " + std::to_string(c.ladder_length) +
          (lockstep ? ", lockstep" : ", free-running"));
    }
    sessions[r].configured = true;
    Answer(r, StateOf(r));
  }

  void Handle(int r, const Frame& f) {
    Session& s = sessions[r];
    const auto now = Clock::now();
    std::visit(
        [&](const auto& m) {
          using T = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<T, Hello>) {
            if (m.robot != r) {
              Answer(r, Error{1, std::string("this endpoint is ") + kRobotNames[r] +
                                     ", the hello asked for robot " + (m.robot ? "B" : "A")});
              return;
            }
            Answer(r, Hello{kLinkVersionMajor, kLinkVersionMinor, static_cast<uint8_t>(r)});
          } else if constexpr (std::is_same_v<T, link::Configure>) {
            OnConfigure(r, m);
          } else if constexpr (std::is_same_v<T, Activate>) {
            if (!s.configured) {
              Answer(r, Error{2, "activate before configure"});
              return;
            }
            s.active = true;
            s.stopped = s.watchdog = false;
            s.last_command = now;
            model.SetBraking(r, false);
            Answer(r, StateOf(r));
          } else if constexpr (std::is_same_v<T, Deactivate>) {
            s.active = false;
            s.has_command = false;
            if (model_ready) model.SetBraking(r, true);
            Answer(r, StateOf(r));
          } else if constexpr (std::is_same_v<T, Velocity>) {
            if (!s.active) {
              Answer(r, Error{3, "a velocity command while not active"});
              return;
            }
            s.command = m.velocity;
            s.has_command = true;
            s.last_command = now;
            if (s.watchdog)
              log(std::string(kRobotNames[r]) + ": commands again after the watchdog");
            if (s.watchdog || !s.stopped) model.SetBraking(r, false);
            s.watchdog = false;
          } else if constexpr (std::is_same_v<T, Stop>) {
            s.stopped = true;
            if (model_ready) model.SetBraking(r, true);
            Answer(r, StateOf(r));
          } else if constexpr (std::is_same_v<T, Error>) {
            log(std::string(kRobotNames[r]) + ": the engine reports error " +
                std::to_string(m.code) + ": " + m.text);
          } else if constexpr (std::is_same_v<T, State>) {
            Answer(r, Error{5, "a state is sent by robots, not to them"});
          }
        },
        f.message);
  }

  void AcceptAndRead(int r) {
    // The current engine's frames first, so that an engine that hung up and connects again (the
    // next run of a sweep) finds its old session dropped rather than "already connected".
    ReadFrames(r);
    Listener& listener = r == 0 ? listener_a : listener_b;
    std::vector<Waiting>& queue = waiting[r];
    while (std::optional<Connection> c = listener.Accept(0ms)) {
      if (queue.size() >= kMaxWaiting) {
        log(std::string(kRobotNames[r]) + ": closed the oldest of " + std::to_string(kMaxWaiting) +
            " connections waiting for their hello");
        queue.erase(queue.begin());
      }
      queue.push_back(Waiting{std::move(*c), Clock::now()});
    }
    for (size_t i = 0; i < queue.size();) {
      if (ServeWaiting(r, queue[i])) {
        queue.erase(queue.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
    if (sessions[r].connection) ReadFrames(r);  // what a new engine sent after its hello
    CheckTimeouts(r);
  }

  // Reads a connection that has not said hello; true when it is done with (it became the robot's
  // engine, was refused, hung up or timed out).
  bool ServeWaiting(int r, Waiting& w) {
    const auto Refuse = [&](const Error& e) {
      try {
        w.connection.Enqueue(e);
        w.connection.Flush();
      } catch (const LinkError&) {
      }
    };
    try {
      // Refusals queue up too: a peer that sends frames and reads nothing is not read further.
      std::optional<Frame> f;
      while (w.connection.queued() < kQueueHighWater && (f = w.connection.Receive(0ms))) {
        const Hello* hello = std::get_if<Hello>(&f->message);
        if (!hello) {
          Refuse(Error{11, std::string(kRobotNames[r]) + " answers nothing before a hello"});
          continue;
        }
        if (hello->robot != r) {
          Refuse(Error{1, std::string("this endpoint is ") + kRobotNames[r] +
                              ", the hello asked for robot " + (hello->robot ? "B" : "A")});
          continue;
        }
        if (sessions[r].connection) {
          log(std::string(kRobotNames[r]) +
              ": refused a second engine's hello: it already has an engine connected");
          Refuse(Error{6, std::string(kRobotNames[r]) + " already has an engine connected"});
          return true;
        }
        Session& s = sessions[r];
        s = Session{};
        s.connection = std::move(w.connection);
        s.last_frame = Clock::now();
        log(std::string(kRobotNames[r]) + ": connected");
        Answer(r, Hello{kLinkVersionMajor, kLinkVersionMinor, static_cast<uint8_t>(r)});
        return true;
      }
    } catch (const LinkError&) {
      return true;  // it hung up before its hello
    }
    if (Millis(Clock::now() - w.since).count() > options.hello_timeout_ms) {
      const std::string left = Leftovers(w.connection);
      log(std::string(kRobotNames[r]) + ": closed a connection that sent no hello within " +
          MsText(options.hello_timeout_ms) + " (it sent " + (left.empty() ? "nothing" : left) +
          ")");
      Refuse(
          Error{9, "closing the connection: no hello within " + MsText(options.hello_timeout_ms)});
      return true;
    }
    return false;
  }

  void ReadFrames(int r) {
    Session& s = sessions[r];
    if (!s.connection) return;
    // An engine with many answers unread is not read either, until it takes some (or is dropped
    // by the send timeout); meanwhile its silence is not its own, so the idle time does not run.
    if (s.connection->queued() >= kQueueHighWater) {
      s.last_frame = Clock::now();
      return;
    }
    try {
      // An answer that fails drops the session (and its connection) inside Handle.
      while (s.connection && s.connection->queued() < kQueueHighWater) {
        std::optional<Frame> f = s.connection->Receive(0ms);
        if (!f) break;
        s.last_frame = Clock::now();
        Handle(r, *f);
      }
      if (s.connection && (s.connection->malformed() > s.malformed_seen ||
                           s.connection->stray_bytes() > s.stray_seen)) {
        log(std::string(kRobotNames[r]) + ": refused " +
            std::to_string(s.connection->malformed() - s.malformed_seen) +
            " malformed frames and " + std::to_string(s.connection->stray_bytes() - s.stray_seen) +
            " stray bytes (first ever: " + s.connection->first_malformed() + ")");
        s.malformed_seen = s.connection->malformed();
        s.stray_seen = s.connection->stray_bytes();
      }
    } catch (const LinkError& e) {
      Drop(r, e.what());
    }
  }

  void Step() {
    try {
      model.Step(sessions[0].command, sessions[1].command);
    } catch (const std::exception& e) {
      log(std::string("the physics failed: ") + e.what());
      for (int r = 0; r < 2; ++r) Answer(r, Error{7, std::string("physics: ") + e.what()});
      model_ready = false;
      return;
    }
    last_step = Clock::now();
    for (int r = 0; r < 2; ++r) {
      if (sessions[r].active) Answer(r, StateOf(r));
      sessions[r].has_command = false;
    }
  }

  void Tick() {
    const auto now = Clock::now();
    for (int r = 0; r < 2; ++r) {
      Session& s = sessions[r];
      if (s.active && !s.watchdog &&
          now - s.last_command > std::chrono::duration<double, std::milli>(options.watchdog_ms)) {
        s.watchdog = true;
        s.command = Vec2::Zero();
        if (model_ready) model.SetBraking(r, true);
        log(std::string(kRobotNames[r]) + ": watchdog: no command for " +
            std::to_string(static_cast<int>(options.watchdog_ms)) + " ms, braking");
      }
    }
    if (!model_ready) return;
    if (lockstep) {
      if (sessions[0].active && sessions[1].active && sessions[0].has_command &&
          sessions[1].has_command) {
        Step();
      }
    } else if ((sessions[0].active || sessions[1].active) &&
               now - last_step >= std::chrono::duration<double>(1.0 / options.rate_hz)) {
      Step();
    }
  }
};

Emulator::Emulator(const EmulatorOptions& options, std::function<void(const std::string&)> log)
    : impl_(std::make_unique<Impl>(options, std::move(log))) {}

Emulator::~Emulator() = default;

uint16_t Emulator::port() const {
  return impl_->listener_a.port();
}

void Emulator::Run(const std::atomic<bool>& stop) {
  impl_->log("serving robot A on 127.0.0.1:" + std::to_string(impl_->listener_a.port()) +
             " and robot B on 127.0.0.1:" + std::to_string(impl_->listener_b.port()));
  while (!stop.load()) {
    for (int r = 0; r < 2; ++r) impl_->AcceptAndRead(r);
    impl_->Tick();
    // Wait for the next byte, for room to send queued answers, or at most 1 ms; lockstep answers
    // as soon as both commands are in.
    std::vector<pollfd> fds;
    for (int r = 0; r < 2; ++r) {
      fds.push_back({(r == 0 ? impl_->listener_a : impl_->listener_b).fd(), POLLIN, 0});
      if (const std::optional<Connection>& c = impl_->sessions[r].connection) {
        const short events = static_cast<short>((c->queued() < kQueueHighWater ? POLLIN : 0) |
                                                (c->queued() > 0 ? POLLOUT : 0));
        fds.push_back({c->fd(), events, 0});
      }
      for (const Waiting& w : impl_->waiting[r]) fds.push_back({w.connection.fd(), POLLIN, 0});
    }
    ::poll(fds.data(), fds.size(), 1);
    for (int r = 0; r < 2; ++r) impl_->Flush(r);
  }
  for (int r = 0; r < 2; ++r) {
    if (impl_->sessions[r].connection) impl_->Answer(r, Error{8, "the emulator is shutting down"});
  }
  impl_->log("stopped");
}

}  // namespace ladder::link
