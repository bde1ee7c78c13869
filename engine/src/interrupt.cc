#include "interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace ladder {
namespace {

// Lock-free atomics are async-signal-safe; the handler touches nothing else.
std::atomic<int> g_count{0};
std::atomic<int> g_first{0};
std::atomic<bool> g_watchdog{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

extern "C" void OnSignal(int signal) {
  int none = 0;
  g_first.compare_exchange_strong(none, signal);
  if (g_count.fetch_add(1) >= 1 && !g_watchdog.load()) {
    // A second signal while no sweep runs: nothing finished waits to be stored.
    _exit(128 + g_first.load());
  }
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = &OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool InterruptRequested() {
  return g_count.load() != 0;
}

int InterruptCount() {
  return g_count.load();
}

int InterruptSignal() {
  return g_first.load();
}

int InterruptExitCode() {
  const int signal = g_first.load();
  return 128 + (signal != 0 ? signal : SIGINT);
}

void ResetInterrupts() {
  g_count.store(0);
  g_first.store(0);
}

void SetInterruptWatchdog(bool active) {
  g_watchdog.store(active);
}

}  // namespace ladder
