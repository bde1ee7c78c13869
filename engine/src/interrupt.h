// Ctrl-C and SIGTERM during a sweep. The handler only counts the signals (and remembers the first
// one); the sweep's writer thread watches the count: the first signal stops the sweep cleanly
// (no new point, the runs in flight stop at their next step, every finished row is stored), a
// second one makes it store what is finished and exit at once, so that a plugin that never
// returns cannot make the process unkillable. Outside a sweep (while one is being prepared) a
// second signal exits at once from the handler: there is nothing finished to store.
#ifndef LADDER_ENGINE_INTERRUPT_H_
#define LADDER_ENGINE_INTERRUPT_H_

namespace ladder {

/// Installs handlers for SIGINT and SIGTERM that request a stop (idempotent).
void InstallInterruptHandlers();
/// True once SIGINT or SIGTERM has arrived.
bool InterruptRequested();
/// How many of SIGINT and SIGTERM have arrived (async-signal-safe to read).
int InterruptCount();
/// The first signal that arrived (SIGINT or SIGTERM), or 0.
int InterruptSignal();
/// The exit code for a process stopped by InterruptSignal(): 128 + the signal, so 130 for SIGINT
/// and 143 for SIGTERM (130 when no signal arrived).
int InterruptExitCode();
/// Forgets the signals that have arrived, for a front end whose process lives on after an
/// interrupted sweep (the Python module): the next sweep starts as if none had arrived.
void ResetInterrupts();
/// Whether a watchdog (the sweep's writer thread) handles a second signal. While none does, a
/// second signal ends the process from the handler with InterruptExitCode().
void SetInterruptWatchdog(bool active);

}  // namespace ladder

#endif  // LADDER_ENGINE_INTERRUPT_H_
