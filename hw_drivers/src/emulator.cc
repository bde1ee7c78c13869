#include "emulator.h"

#include <poll.h>

#include <array>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "robot_link.h"
#include "spring_damper_model.h"
#include "tcp.h"

namespace ladder::link {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const char* kRobotNames[2] = {"robot A", "robot B"};

// One robot's endpoint and what its engine has told it.
struct Session {
  std::optional<Connection> connection;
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
  return a.a_start[0] == b.a_start[0] && a.a_start[1] == b.a_start[1] &&
         a.b_start[0] == b.b_start[0] && a.b_start[1] == b.b_start[1] &&
         a.ladder_length == b.ladder_length && a.robot_radius == b.robot_radius &&
         a.max_speed == b.max_speed && a.dt == b.dt && a.lockstep == b.lockstep;
}

}  // namespace

struct Emulator::Impl {
  EmulatorOptions options;
  std::function<void(const std::string&)> log;
  Listener listener_a, listener_b;
  std::array<Session, 2> sessions;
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
      const Vec2 p = model.robot(r), v = model.robot_velocity(r), e = model.End(r),
                 f = model.Sensed(r);
      s.position[0] = p.x() + Noise();
      s.position[1] = p.y() + Noise();
      s.velocity[0] = v.x();
      s.velocity[1] = v.y();
      s.ladder_end[0] = e.x();
      s.ladder_end[1] = e.y();
      s.force[0] = f.x() + Noise();
      s.force[1] = f.y() + Noise();
    } else if (instance) {
      const double* start = r == 0 ? instance->a_start : instance->b_start;
      s.position[0] = start[0];
      s.position[1] = start[1];
    }
    const Session& session = sessions[r];
    s.status = session.watchdog  ? RobotStatus::kStoppedByWatchdog
               : session.stopped ? RobotStatus::kStopped
                                 : RobotStatus::kOk;
    return s;
  }

  void Answer(int r, const Message& m) {
    Session& s = sessions[r];
    if (!s.connection) return;
    if (options.latency_ms > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(options.latency_ms));
    }
    try {
      s.connection->Send(m);
    } catch (const LinkError& e) {
      Drop(r, e.what());
    }
  }

  void Drop(int r, const std::string& why) {
    log(std::string(kRobotNames[r]) + ": disconnected (" + why + "); it brakes");
    sessions[r] = Session{};
    if (model_ready) model.SetBraking(r, true);
  }

  void OnConfigure(int r, const link::Configure& c) {
    // Both robots of one run configure the same instance and must share one model; anything else
    // (another instance, a robot configuring again, or no partner configured: a new run) starts
    // the physics afresh.
    const bool joins_partner = instance && SameInstance(*instance, c) && !sessions[r].configured &&
                               sessions[1 - r].configured;
    if (!joins_partner) {
      Instance i;
      i.a_start = Vec2(c.a_start[0], c.a_start[1]);
      i.b_start = Vec2(c.b_start[0], c.b_start[1]);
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
            s.command = Vec2(m.vx, m.vy);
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
    Listener& listener = r == 0 ? listener_a : listener_b;
    Session& s = sessions[r];
    // The current engine's frames first, so that an engine that hung up and connects again (the
    // next run of a sweep) finds its old session dropped rather than "already connected".
    ReadFrames(r);
    if (std::optional<Connection> c = listener.Accept(0ms)) {
      if (s.connection) {
        c->Send(Error{6, std::string(kRobotNames[r]) + " already has an engine connected"});
      } else {
        s = Session{};
        s.connection = std::move(*c);
        log(std::string(kRobotNames[r]) + ": connected");
        ReadFrames(r);
      }
    }
  }

  void ReadFrames(int r) {
    Session& s = sessions[r];
    if (!s.connection) return;
    try {
      // An answer that fails drops the session (and its connection) inside Handle.
      while (s.connection) {
        std::optional<Frame> f = s.connection->Receive(0ms);
        if (!f) break;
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
    // Wait for the next byte or at most 1 ms; lockstep answers as soon as both commands are in.
    std::vector<pollfd> fds;
    for (int r = 0; r < 2; ++r) {
      fds.push_back({(r == 0 ? impl_->listener_a : impl_->listener_b).fd(), POLLIN, 0});
      if (impl_->sessions[r].connection)
        fds.push_back({impl_->sessions[r].connection->fd(), POLLIN, 0});
    }
    ::poll(fds.data(), fds.size(), 1);
  }
  for (int r = 0; r < 2; ++r) {
    if (impl_->sessions[r].connection) impl_->Answer(r, Error{8, "the emulator is shutting down"});
  }
  impl_->log("stopped");
}

}  // namespace ladder::link
