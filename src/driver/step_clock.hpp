// The wall time of a plain step (one without a regularisation before it), so that each
// regularisation's cost is logged in steps of the run as it stands then (issue 12 asks for
// a regularisation under the cost of 5 steps). The step is the interval between two ticks:
// it includes what the observers did after it (a snapshot, a checkpoint) and a migration's
// evaluation, so where those fall just before a regularisation the figure is low. Wall time
// is no state: not in checkpoints.
#pragma once
#include <chrono>
#include <string>

#include <fmt/format.h>

namespace ignis {

class StepClock {
 public:
  using Clock = std::chrono::steady_clock;
  // At the start of each step's stages; `regularising`: this step regularises first, so the
  // interval to the next tick is not a plain step's.
  void tick(bool regularising) {
    const Clock::time_point now = Clock::now();
    if (started_ && plain_) step_s_ = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    started_ = true;
    plain_ = !regularising;
  }
  double step_seconds() const { return step_s_; }
  // "; 2.4 steps of 0.031 s" for a regularisation of `seconds`, or "" before a plain step.
  std::string in_steps(double seconds) const {
    return step_s_ > 0 ? fmt::format("; {:.2g} steps of {:.3g} s", seconds / step_s_, step_s_) : std::string();
  }

 private:
  Clock::time_point last_{};
  double step_s_ = 0;
  bool started_ = false, plain_ = false;
};

}  // namespace ignis
