// What watches a simulation step by step: gauges, the closest approach of particles
// (pairing), snapshots and the progress line. Each is an Observer (simulation.hpp) and changes
// nothing of the state.
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "src/diagnostics/gauges.hpp"
#include "src/driver/progress.hpp"
#include "src/driver/simulation.hpp"
#include "src/io/particle_snapshot.hpp"
#include "src/io/run_directory.hpp"
#include "src/io/summary.hpp"

namespace ignis {

template <int D>
std::string vector_text(const sph::Vec<D>& x) {
  if constexpr (D == 1) return fmt::format("{:.6g}", x[0]);
  std::string s = "(";
  for (int k = 0; k < D; ++k) s += fmt::format("{}{:.6g}", k ? ", " : "", x[k]);
  return s + ")";
}

// The gauges of the deck, sampled at the initial state and after every step. With files to
// stream to (gauges.csv, gauges_max.csv, gauges_F.csv), the new rows are appended every
// `flush_interval` of simulated time (the snapshots'), at a checkpoint and at the end: a
// killed run keeps its gauges up to then.
template <int D>
struct GaugeObserver : Observer<D> {
  using Table = diagnostics::Gauges::Table;
  diagnostics::Gauges gauges;
  explicit GaugeObserver(diagnostics::Gauges g) : gauges(std::move(g)) {}

  // Where the tables go; `open` creates the files with their headers (a continued run
  // reopens them in archive() instead).
  void stream_to(std::vector<std::pair<Table, std::string>> files, double flush_interval, bool open) {
    targets_ = std::move(files);
    flush_interval_ = flush_interval;
    if (open)
      for (const auto& [table, path] : targets_) files_.emplace_back(path, gauges.csv_header(table));
  }
  void flush() {
    if (files_.empty()) return;
    for (std::size_t k = 0; k < files_.size(); ++k) {
      files_[k].append(gauges.csv_rows(targets_[k].first, written_));
      files_[k].flush();
    }
    written_ = gauges.rows();
  }

  void started(const Simulation<D>& s) override { gauges.sample(s.particles(), 0.0, s.comm()); }
  void stepped(const Simulation<D>& s) override {
    gauges.sample(s.particles(), s.time(), s.comm());
    if (flush_interval_ > 0 && s.time() >= next_flush_ - 1e-12) {
      flush();
      next_flush_ = (std::floor(s.time() / flush_interval_ + 1e-9) + 1) * flush_interval_;
    }
  }
  void finished(const Simulation<D>&) override { flush(); }

  // A checkpoint flushes first: the files then hold every row, and their sizes are saved.
  void archive(io::Archive& a) {
    if (!a.is_loading()) flush();
    a & gauges & written_ & next_flush_;
    std::vector<std::uint64_t> sizes;
    for (const auto& f : files_) sizes.push_back(f.size());
    a & sizes;
    if (!a.is_loading() || targets_.empty()) return;  // a distributed run's other ranks write none
    if (sizes.size() != targets_.size()) throw std::runtime_error("checkpoint: the gauge files differ");
    files_.clear();
    for (std::size_t k = 0; k < targets_.size(); ++k)
      files_.push_back(io::StreamFile::resume(targets_[k].second, sizes[k]));
  }

 private:
  std::vector<std::pair<Table, std::string>> targets_;
  std::vector<io::StreamFile> files_;
  std::size_t written_ = 0;
  double flush_interval_ = 0, next_flush_ = 0;
};

// The smallest distance between two particles over the initial spacing over the run, and its
// particle: pairing at free edges shows as a value well below 1. Among all particles, and
// among the intact ones (torn flyer fragments fly through each other at zero pressure:
// interpenetration, not pairing). The pair loop keeps each particle's nearest distance.
template <int D>
struct PairingObserver : Observer<D> {
  io::PairingFigure all{std::numeric_limits<double>::infinity(), 0, ""};
  io::PairingFigure intact{std::numeric_limits<double>::infinity(), 0, ""};

  void stepped(const Simulation<D>& s) override {
    update(s, all, false);
    update(s, intact, true);
  }
  void archive(io::Archive& a) { a & all & intact; }

 private:
  static void update(const Simulation<D>& s, io::PairingFigure& f, bool intact_only) {
    const auto& p = s.particles();
    const auto& closest = s.work().rates.closest;
    std::size_t best = 0;
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < closest.size(); ++a)
      if (closest[a] < d && !(intact_only && !p.failed.empty() && p.failed[a])) {
        d = closest[a];
        best = a;
      }
    const double dx0 = s.scene().spacing;
    // Over ranks: the nearest pair's rank describes its particle to the others.
    const auto [nearest, rank] = s.comm().min_location(d);
    if (!(nearest / dx0 < f.min_over_dx)) return;
    f.min_over_dx = nearest / dx0;
    f.t_us = s.time();
    std::string text;
    if (rank == s.comm().rank())
      text = fmt::format("id {} (material {}{}) at x = {} mm", p.id[best], p.material[best],
                         !p.failed.empty() && p.failed[best] ? ", failed" : "", vector_text<D>(p.x[best]));
    f.particle = s.comm().broadcast(text, rank);
  }
};

// Snapshots every `interval` of simulated time from t = 0, and the last state at the end.
template <int D>
struct SnapshotObserver : Observer<D> {
  io::SnapshotSeries series;
  double interval, t_end, next = 0, last_written = -1;
  // The adaptive grid's leaves beside the particles (RUN_DIR/grid), when a stage has one.
  std::optional<io::SnapshotSeries> grid;
  std::function<std::optional<io::SnapshotData>(double)> grid_of;
  // `comm`: the ranks that write each snapshot together (one file; io/snapshot.hpp).
  SnapshotObserver(std::string dir, double interval_us, double t_end_us, MPI_Comm comm = MPI_COMM_SELF)
      : series(std::move(dir), "particles", comm), interval(interval_us), t_end(t_end_us) {}

  // `writes`: whether this rank writes it (every rank of a distributed run holds the same
  // grid: the first writes it, the others keep no series).
  void add_grid(std::string dir, std::function<std::optional<io::SnapshotData>(double)> source, bool writes = true) {
    if (writes) grid.emplace(std::move(dir), "grid");
    grid_of = std::move(source);
  }
  void started(const Simulation<D>& s) override { due(s); }
  // A step that ends the run leaves its state to finished().
  void stepped(const Simulation<D>& s) override {
    if (s.time() < t_end * (1 - 1e-12)) due(s);
  }
  void finished(const Simulation<D>& s) override {
    if (s.time() != last_written) write(s);
  }
  void archive(io::Archive& a) {
    a & series & next & last_written;
    if (grid) a & *grid;
    else if (grid_of) io::SnapshotSeries::skip(a);  // the first rank's series (its checkpoint)
  }

 private:
  void due(const Simulation<D>& s) {
    if (s.time() < next - 1e-12) return;
    write(s);
    next += interval;
  }
  void write(const Simulation<D>& s) {
    series.write(io::snapshot_of(s.particles(), s.time(), s.comm().bit_or(sph::field_bits(s.particles()))));
    if (grid)
      if (auto g = grid_of(s.time())) grid->write(*g);
    last_written = s.time();
  }
};

// The live progress line, and the burn's sub-step figures in the log with each shown line.
template <int D>
struct ProgressObserver : Observer<D> {
  Progress progress;
  std::function<double()> wall;
  std::function<void(const std::string&)> log;
  ProgressObserver(Progress p, std::function<double()> wall_s, std::function<void(const std::string&)> l)
      : progress(std::move(p)), wall(std::move(wall_s)), log(std::move(l)) {}

  void stepped(const Simulation<D>& s) override {
    const auto& r = s.reaction();
    const bool shown = progress.update(s.time(), s.steps(), s.dt(), s.particles_total(), wall(),
                                       r ? r->max_F() : -1);
    if (shown && r)
      log(fmt::format("  burn sub-steps: this step max {}, run max {}, mean {:.3f} per "
                      "reacting particle-step",
                      r->last_step_max(), r->substeps().max, r->substeps().mean()));
  }
  void finished(const Simulation<D>& s) override {
    const auto& r = s.reaction();
    progress.finish(s.time(), s.steps(), s.dt(), s.particles_total(), wall(), r ? r->max_F() : -1);
  }
};

}  // namespace ignis
