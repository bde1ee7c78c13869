// Ctrl-C and SIGTERM during a sweep: the handler only sets a flag; the runner checks it between
// batches, so every stored batch is complete and the DB is consistent.
#ifndef LADDER_ENGINE_INTERRUPT_H_
#define LADDER_ENGINE_INTERRUPT_H_

namespace ladder {

/// Installs handlers for SIGINT and SIGTERM that request a stop (idempotent).
void InstallInterruptHandlers();
/// True once SIGINT or SIGTERM has arrived.
bool InterruptRequested();

}  // namespace ladder

#endif  // LADDER_ENGINE_INTERRUPT_H_
