// The live progress line of `ignis run`: rewritten in place on a terminal, a plain line every
// few seconds otherwise (logs, CI, sweeps).
#pragma once
#include <cstdio>
#include <functional>
#include <string>

namespace ignis {

class Progress {
 public:
  // `sink` also receives every plain line (the run's log.txt).
  Progress(double t_end, double interval_s, std::FILE* out, std::function<void(const std::string&)> sink);
  // max_F < 0: no reaction to report. Returns whether a line was written.
  bool update(double t, long step, double dt, std::size_t particles, double wall_s,
              double max_F = -1);
  void finish(double t, long step, double dt, std::size_t particles, double wall_s,
              double max_F = -1);

 private:
  std::string line(double t, long step, double dt, std::size_t particles, double wall_s,
                   double max_F) const;
  double t_end_, interval_;
  std::FILE* out_;
  bool tty_;
  std::function<void(const std::string&)> sink_;
  double last_wall_ = -1e300;
};

}  // namespace ignis
