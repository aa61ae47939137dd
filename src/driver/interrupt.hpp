// SIGINT and SIGTERM ask a run to stop: the handler only records the signal; the run checks
// it after each step, finishes the step, writes its last snapshot, a checkpoint and
// summary.json (exit "interrupted") and exits with code 2. A second signal of either kind
// takes its default action at once (the handlers are one-shot), so a run that does not stop
// can still be killed from the keyboard.
#pragma once

namespace ignis {

void install_stop_handlers();
int stop_signal();             // the signal received, 0 if none
void request_stop(int signal);  // as if `signal` had arrived (tests)
void clear_stop();

}  // namespace ignis
