// ladder-robotd: an emulator of the two robots and the ladder behind the robot link, so that the
// hardware path runs end to end without hardware (docs/hardware.md).
//   ladder-robotd --port P [--lockstep] [--latency-ms X] [--noise SIGMA --seed N]
//                 [--watchdog-ms T] [--rate-hz R] [--hello-timeout-ms H]
//                 [--idle-timeout-ms I] [--send-timeout-ms S]
// serves robot A on 127.0.0.1:P and robot B on 127.0.0.1:P+1. Logs go to stderr, one line per
// event; SIGTERM or SIGINT ends it cleanly (exit 0).
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "emulator.h"
#include "tcp.h"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnSignal(int) {
  g_stop = true;
}

void Log(const std::string& line) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", &tm);
  std::fprintf(stderr, "ladder-robotd %s %s\n", stamp, line.c_str());
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ladder-robotd: the two robots and the ladder behind the robot link",
               "ladder-robotd"};
  ladder::link::EmulatorOptions o;
  int port = 7400;
  app.add_option("--port", port, "Robot A's port; robot B uses the next one")
      ->check(CLI::Range(1, 65534));
  app.add_flag("--lockstep", o.lockstep, "Step once per pair of commands (for tests)");
  app.add_option("--latency-ms", o.latency_ms, "Delay before every answer")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--noise", o.noise, "Standard deviation of the noise on positions and forces")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--seed", o.seed, "Seed of the noise");
  app.add_option("--watchdog-ms", o.watchdog_ms, "Brake a robot after this long without a command")
      ->check(CLI::Range(1.0, 3.6e6));
  app.add_option("--rate-hz", o.rate_hz, "Control steps per second when not in lockstep")
      ->check(CLI::Range(0.1, 10000.0));
  app.add_option("--hello-timeout-ms", o.hello_timeout_ms,
                 "Close a connection that sends no hello for this long")
      ->check(CLI::Range(1.0, 3.6e6));
  app.add_option("--idle-timeout-ms", o.idle_timeout_ms,
                 "Drop an engine that sends no valid frame for this long")
      ->check(CLI::Range(1.0, 3.6e6));
  app.add_option("--send-timeout-ms", o.send_timeout_ms,
                 "Drop an engine that takes none of its answers for this long")
      ->check(CLI::Range(1.0, 3.6e6));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "ladder-robotd: error: " << e.what() << "; run 'ladder-robotd --help'\n";
    return 2;
  }
  o.port = static_cast<uint16_t>(port);
  struct sigaction action {};
  action.sa_handler = &OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    ladder::link::Emulator emulator(o, Log);
    emulator.Run(g_stop);
  } catch (const ladder::link::LinkError& e) {
    std::cerr << "ladder-robotd: error: " << e.what() << "; choose another --port\n";
    return 2;
  }
  return 0;
}
