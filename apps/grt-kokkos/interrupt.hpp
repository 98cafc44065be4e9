#pragma once
// Ctrl-C / SIGTERM as a request: the run finishes the current step, writes a checkpoint and
// closes its output, instead of dying with a half-written file.

namespace grt {

/// Installs handlers for SIGINT and SIGTERM that only set a flag. A second signal while the
/// first is pending restores the default action, so a stuck run can still be killed.
void install_interrupt_handlers();

/// True once SIGINT or SIGTERM arrived after install_interrupt_handlers().
bool interrupt_requested();

/// The signal that arrived (0 if none), e.g. to exit with 128 + signal.
int interrupt_signal();

}  // namespace grt
