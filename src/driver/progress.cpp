#include "src/driver/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace ignis {

Progress::Progress(double t_end, double interval_s, std::FILE* out,
                   std::function<void(const std::string&)> sink)
    : t_end_(t_end), interval_(interval_s), out_(out), tty_(isatty(fileno(out)) != 0),
      sink_(std::move(sink)) {}

std::string Progress::line(double t, long step, double dt, std::size_t particles,
                           double wall_s, double max_F) const {
  const double done = t_end_ > 0 ? t / t_end_ : 1.0;
  const double eta = done > 0 ? wall_s * (1.0 - done) / done : 0.0;
  std::string l = fmt::format("t = {:.4f} us ({:5.1f} %)  step {}  dt = {:.3e} us  particles {}  "
                              "wall {:.1f} s  ETA {:.1f} s",
                              t, 100.0 * done, step, dt, particles, wall_s, eta);
  if (max_F >= 0) l += fmt::format("  max F {:.3f}", max_F);
  return l;
}

bool Progress::update(double t, long step, double dt, std::size_t particles, double wall_s,
                      double max_F) {
  const double every = tty_ ? 0.2 : interval_;
  if (wall_s - last_wall_ < every) return false;
  last_wall_ = wall_s;
  const std::string l = line(t, step, dt, particles, wall_s, max_F);
  if (tty_) {
    std::fprintf(out_, "\r%s\x1b[K", l.c_str());
    std::fflush(out_);
  } else {
    std::fprintf(out_, "%s\n", l.c_str());
    std::fflush(out_);
    if (sink_) sink_(l);
  }
  return true;
}

void Progress::finish(double t, long step, double dt, std::size_t particles, double wall_s,
                      double max_F) {
  const std::string l = line(t, step, dt, particles, wall_s, max_F);
  std::fprintf(out_, tty_ ? "\r%s\x1b[K\n" : "%s\n", l.c_str());
  std::fflush(out_);
  if (sink_) sink_(l);
}

}  // namespace ignis
