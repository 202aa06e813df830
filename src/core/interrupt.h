// Ctrl-C for long jobs: the first SIGINT/SIGTERM asks the job to stop after the item in
// hand (so only complete outputs remain); a second one ends the process at once.
#pragma once

namespace speechface {

void install_interrupt_handler();
bool interrupt_requested();
// The signal that asked (SIGINT, SIGTERM), 0 when none: the process exits 128 + it, as
// shells expect of a program stopped by a signal (130 for Ctrl-C).
int interrupt_signal();

}  // namespace speechface
