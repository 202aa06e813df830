// Ctrl-C for long jobs: the first SIGINT/SIGTERM asks the job to stop after the item in
// hand (so only complete outputs remain); a second one ends the process at once.
#pragma once

namespace speechface {

void install_interrupt_handler();
bool interrupt_requested();

}  // namespace speechface
