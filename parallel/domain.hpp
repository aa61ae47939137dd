// A distributed run's domain decomposition (2D and 3D): the partition of grid/partition.hpp
// decides which rank owns a particle (the one owning the leaf its position lies in), the
// halo (particles/halo.hpp) brings each rank copies of the other ranks' particles within
// the kernel's reach, and migration hands particles to their new owners.
//
// The partition's leaves are cut = reach + 2 skin wide: at its last migration every particle
// lay in one of its owner's leaves, and it is migrated again before it strays more than
// `skin` from them (must_migrate, which predicts the step's drift). Two particles within
// reach then lie in leaves that touch, so the other rank is in this rank's ghost layer. At
// every evaluation each rank tells its neighbours the box and the largest h of its particles
// in each leaf they see (and of its strays), and a particle a is sent to a neighbour when it
// lies within (h_a + that h) of such a box next to it: the pairs' reach, however fine the
// particles are against the leaves. A stage's halo (fill_deep) is every particle within
// reach + skin of a neighbour's leaves. The halo is chosen anew at every evaluation from the
// positions of then; particles change ranks only at migrations, which reorder them and
// cost one evaluation (Simulation::step).
//
// Every exchange goes to the ranks next to this one only, except a migration after a
// repartition, where a particle may go to any rank (MPI_Alltoallv).
//
// Along a periodic axis the partition is periodic too (grid/partition.hpp), and distances are
// to a leaf's nearest periodic image. A halo copy keeps its owner's position: the rank makes
// its periodic images as it makes those of its own particles (sph::make_ghosts), so a
// particle across the period arrives once, however many of its images the rank needs.
#pragma once
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "grid/partition.hpp"
#include "parallel/comm.hpp"
#include "particles/halo.hpp"
#include "particles/particle_set.hpp"
#include "particles/rates.hpp"
#include "src/io/archive.hpp"
#include "src/io/run_directory.hpp"

namespace ignis::parallel {

// What the decomposition did, for the summary and the scaling figures.
struct DomainStats {
  long migrations = 0, repartitions = 0, fills = 0;
  double bytes_sent = 0;        // by this rank, over the run
  double halo_particles = 0;    // summed over fills
  double migrated = 0;          // particles sent at migrations
};

// What the simulation asks of a decomposition beside the halo.
template <int D>
struct Decomposition : sph::Halo<D> {
  // Whether a migration must come before a step of dt with these rates. Collective.
  virtual bool must_migrate(const sph::ParticleSet<D>& p, const sph::Rates<D>& r, double dt,
                            long every) const = 0;
  // Particles to their owners (ghosts dropped); they are to be reordered and evaluated.
  virtual void migrate(sph::ParticleSet<D>& p) = 0;
  virtual void stepped() = 0;
  virtual const DomainStats& stats() const = 0;
  // Whether this rank owns a particle at x.
  virtual bool owns(const sph::Vec<D>& x) const = 0;
  // A halo of every particle within reach + skin of this rank's leaves, for a stage that
  // needs more than the pairs (a regularisation's sites near the boundary). Collective.
  virtual void fill_deep(sph::ParticleSet<D>& p) = 0;
  // The real particles of a set apart from the run's (a moving domain's reserve entering)
  // to the ranks that own their positions. Collective.
  virtual void route(sph::ParticleSet<D>& q) = 0;
  // After a stage gave the run's particles a field they lacked (the moving domain's held):
  // migrations, halos and checkpoints carry it from now on. Collective.
  virtual void agree_fields(const sph::ParticleSet<D>& p) = 0;
  // A checkpoint's particles: every rank's real particles in one file at `path`, in rank
  // order (Domain::read_particles reads it back on any number of ranks), and after them
  // each rank's `state`, the bytes that restore it exactly on as many ranks
  // (Domain::read_rank_state). Collective; throws io::OutputError on every rank when one
  // fails.
  virtual void write_particles(const std::string& path, sph::ParticleSet<D>& p, std::uint64_t tag,
                               const std::string& state) const = 0;
  // The decomposition as it stands (the split, the halo's last two plans, the counters),
  // for a checkpoint; Domain's constructor from an archive restores it on as many ranks.
  virtual void archive(io::Archive& a) = 0;
};

// What a particle weighs in the split, relative to one that moves and does not burn: the
// share of a step's work it costs (bench/RESULTS.md, "Weights by cost").
struct Weights {
  double at_rest = 0.4;  // still at rest, so that its rates are skipped (sph.skip_rest)
  double burning = 2.0;  // 0 < F < 1: its mixture state and I&G sub-steps besides
};

template <int D>
class Domain final : public Decomposition<D> {
 public:
  using Set = sph::ParticleSet<D>;
  using Point = std::array<double, D>;

  // `lo`, `hi`: the box the partition's brick covers (particles outside it belong to the
  // nearest boundary leaf), along a periodic axis the period; `reach`: the kernel's largest
  // support over the run so far. `imbalance`: a migration repartitions when the heaviest
  // rank's weight exceeds the mean by more than this fraction. Collective.
  Domain(Comm comm, const Point& lo, const Point& hi, double reach, double imbalance,
         const Weights& weights = {}, const std::array<bool, D>& periodic = {})
      : comm_(comm), lo_(lo), hi_(hi), imbalance_(imbalance), weights_(weights), periodic_(periodic) {
    build(reach);
  }

  // The decomposition of a checkpoint (archive()) on as many ranks as wrote it, with the
  // scene's periodic axes. Collective.
  Domain(Comm comm, io::Archive& a, double imbalance, const Weights& weights,
         const std::array<bool, D>& periodic = {})
      : comm_(comm), imbalance_(imbalance), weights_(weights), periodic_(periodic) {
    archive(a);
  }

  const grid::Partition<D>& partition() const { return *partition_; }
  const DomainStats& stats() const override { return stats_; }

  // The scene, which every rank built whole (or its share of it: SceneShare), split by
  // weight: each rank keeps or receives what it owns. Collective.
  void distribute(Set& p, bool whole = true) {
    present_ = present_fields(p);
    if (!whole) {
      send_to_owners(p);  // by the even first split, so that each rank weighs its leaves
      split_by_weight(p);
      send_to_owners(p);
      stats_.migrated = 0;
      return;
    }
    split_by_weight(p);  // each rank weighs its leaves, holding every particle
    std::vector<std::uint32_t> mine;
    for (std::uint32_t a = 0; a < p.n_real; ++a)
      if (partition_->owner(point(p.x[a])) == comm_.rank()) mine.push_back(a);
    p = sph::subset(p, mine);
  }

  // Whether a migration must come before a step of dt with these rates: a particle would
  // stray more than the skin from its owner's leaves, the kernel outgrew the reach, or
  // `every` steps passed since the last one (the particles' order decays). Collective.
  bool must_migrate(const Set& p, const sph::Rates<D>& r, double dt, long every) const override {
    bool due = joined_ || steps_since_ >= every;
    double h_max = 0;
    for (std::size_t a = 0; a < p.n_real && !due; ++a) {
      h_max = std::max(h_max, p.h[a]);
      const sph::Vec<D> v_half = p.v[a] + 0.5 * dt * r.dv[a];
      const sph::Vec<D> x = p.x[a] + dt * (v_half + (r.dx[a] - p.v[a]));
      due = stray(point(x)) > skin_;
    }
    due = due || 2.0 * h_max * kReachMargin > reach_;
    return comm_.any(due);
  }
  void stepped() override { ++steps_since_; }
  // What joined shifts the load (a moving domain's chunk, all on the ranks ahead): the next
  // step migrates, and repartitions if the balance drifted (measured: 2 ranks 1.04 -> 1.35).
  void route(Set& q) override {
    send_to_owners(q);
    joined_ = true;
  }
  void agree_fields(const Set& p) override { present_ = present_fields(p); }
  bool owns(const sph::Vec<D>& x) const override { return partition_->owner(point(x)) == comm_.rank(); }

  // Particles to their owners (ghosts dropped), after a repartition when the load has
  // drifted, and a partition of wider leaves when the kernel outgrew the reach. Collective.
  void migrate(Set& p) override {
    p.drop_ghosts();
    double h_max = 0;
    for (std::size_t a = 0; a < p.n_real; ++a) h_max = std::max(h_max, p.h[a]);
    h_max = comm_.max(h_max);
    const bool wider = 2.0 * h_max * kReachMargin > reach_;
    if (wider) build(2.0 * h_max * kReachMargin * kReachGrowth);
    if (wider || imbalanced(p)) {
      send_to_owners(p);  // each rank weighs the leaves it owns: their particles first come to it
      split_by_weight(p);
      ++stats_.repartitions;
    }
    send_to_owners(p);
    steps_since_ = 0;
    joined_ = false;
    ++stats_.migrations;
  }

  // The file: a header, then the records (record_bytes each, the fields of `present`),
  // every rank's at its offset in rank order; then, from `states_at`, a table of ranks + 1
  // offsets and the ranks' states at them. Written with MPI-IO.
  struct FileHeader {
    char magic[8] = {'i', 'g', 'n', 'i', 's', 'P', '2', '\n'};
    std::uint64_t tag = 0, count = 0, bytes = 0, present = 0, ranks = 0, states_at = 0;
  };

  void write_particles(const std::string& path, Set& p, std::uint64_t tag, const std::string& state) const override {
    std::vector<std::uint32_t> all(p.n_real);
    for (std::uint32_t a = 0; a < p.n_real; ++a) all[a] = a;
    std::vector<std::byte> mine;
    pack(p, all, mine);
    const std::uint64_t before = exclusive_sum(p.n_real), total = comm_.sum(std::uint64_t{p.n_real});
    FileHeader h;
    h.tag = tag, h.count = total, h.bytes = bytes_per_particle(p), h.present = present_;
    h.ranks = static_cast<std::uint64_t>(comm_.size()), h.states_at = sizeof h + total * h.bytes;
    // The table: every rank's state size, on the first rank.
    const std::uint64_t state_bytes = state.size(), state_before = exclusive_sum(state_bytes);
    std::vector<std::uint64_t> table(h.ranks + 1, 0);
    MPI_Gather(&state_bytes, 1, MPI_UINT64_T, table.data() + 1, 1, MPI_UINT64_T, 0, comm_.get());
    for (std::size_t r = 1; r < table.size(); ++r) table[r] += table[r - 1];
    const MPI_Offset states = static_cast<MPI_Offset>(h.states_at + table.size() * sizeof(std::uint64_t));
    const std::string tmp = path + ".tmp";
    MPI_File f;
    bool failed = MPI_File_open(comm_.get(), tmp.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &f) != MPI_SUCCESS;
    if (comm_.any(failed)) throw io::OutputError("cannot create " + tmp);
    if (comm_.root())
      failed = !write_at(f, 0, &h, sizeof h) ||
               !write_at(f, static_cast<MPI_Offset>(h.states_at), table.data(), table.size() * sizeof(std::uint64_t));
    failed = !write_at(f, static_cast<MPI_Offset>(sizeof h + before * h.bytes), mine.data(), mine.size()) || failed;
    failed = !write_at(f, states + static_cast<MPI_Offset>(state_before), state.data(), state.size()) || failed;
    failed = MPI_File_sync(f) != MPI_SUCCESS || failed;
    failed = MPI_File_close(&f) != MPI_SUCCESS || failed;
    if (comm_.any(failed)) throw io::OutputError("cannot write " + tmp);
    if (comm_.root()) failed = std::rename(tmp.c_str(), path.c_str()) != 0;
    if (comm_.any(failed)) throw io::OutputError("cannot rename " + tmp + " to " + path);
  }

  // The header of a file of write_particles, that of the checkpoint `tag`.
  static FileHeader read_header(std::ifstream& in, const std::string& path, std::uint64_t tag) {
    FileHeader h, expected;
    if (!in.read(reinterpret_cast<char*>(&h), sizeof h) || std::memcmp(h.magic, expected.magic, 8) != 0)
      throw io::OutputError("--restart: cannot read the checkpoint's particles " + path);
    if (h.tag != tag)
      throw io::OutputError("--restart: " + path + " is of another checkpoint (the run was killed while writing it)");
    return h;
  }

  // This rank's share of the particles of a file of write_particles (a contiguous slice;
  // all of them on one process, which needs no MPI), with the fields of `like`. Throws
  // io::OutputError when the file is missing, of another checkpoint (tag) or of other fields.
  static Set read_particles(const Comm& comm, const std::string& path, const Set& like, std::uint64_t tag) {
    std::ifstream in(path, std::ios::binary);
    const FileHeader h = read_header(in, path, tag);
    Set p = sph::subset(like, {});
    if (record_bytes(h.present, p, Scope::whole) != h.bytes)
      throw io::OutputError("--restart: " + path + " holds other fields than this deck's run");
    const std::uint64_t first = h.count * static_cast<std::uint64_t>(comm.rank()) / static_cast<std::uint64_t>(comm.size());
    const std::uint64_t last = h.count * static_cast<std::uint64_t>(comm.rank() + 1) / static_cast<std::uint64_t>(comm.size());
    std::vector<std::byte> records((last - first) * h.bytes);
    in.seekg(static_cast<std::streamoff>(sizeof h + first * h.bytes));
    if (!in.read(reinterpret_cast<char*>(records.data()), static_cast<std::streamsize>(records.size())))
      throw io::OutputError("--restart: " + path + " is cut short");
    resize_fields(h.present, p, last - first);
    unpack_fields(h.present, p, records.data(), last - first, 0, Scope::whole);
    p.n_real = last - first;
    p.next_id = like.next_id;
    return p;
  }

  // This rank's state in a file of write_particles, when as many ranks wrote it as there
  // are now (otherwise nothing: the particles then come from read_particles).
  static std::optional<std::string> read_rank_state(const Comm& comm, const std::string& path, std::uint64_t tag) {
    std::ifstream in(path, std::ios::binary);
    const FileHeader h = read_header(in, path, tag);
    if (h.ranks != static_cast<std::uint64_t>(comm.size())) return std::nullopt;
    std::uint64_t span[2];
    in.seekg(static_cast<std::streamoff>(h.states_at + static_cast<std::uint64_t>(comm.rank()) * sizeof(std::uint64_t)));
    std::string state;
    if (in.read(reinterpret_cast<char*>(span), sizeof span) && span[1] >= span[0]) {
      state.resize(span[1] - span[0]);
      in.seekg(static_cast<std::streamoff>(h.states_at + (h.ranks + 1) * sizeof(std::uint64_t) + span[0]));
      if (in.read(state.data(), static_cast<std::streamsize>(state.size()))) return state;
    }
    throw io::OutputError("--restart: " + path + " is cut short");
  }

  void archive(io::Archive& a) override {
    for (int k = 0; k < D; ++k) a & lo_[k] & hi_[k];
    a & reach_;
    std::vector<long> split;
    if (!a.is_loading()) split = partition_->split();
    a & split;
    if (a.is_loading()) {
      build(reach_);
      partition_->split_as(split);
      neighbours_ = partition_->neighbours();
      index_mirrors();
    }
    a & present_ & steps_since_ & joined_ & now_ & previous_;
    a & stats_.migrations & stats_.repartitions & stats_.fills & stats_.bytes_sent & stats_.halo_particles &
        stats_.migrated;
  }

  // --- the halo (particles/halo.hpp) ---
  void fill(Set& p) override { fill_with(p, plan(p)); }
  void fill_deep(Set& p) override { fill_with(p, deep_plan(p)); }
  void refill(Set& p) override { send_state(p, now_); }
  void refresh(std::byte* data, std::size_t bytes, bool previous) override {
    const Plan& pl = previous ? previous_ : now_;
    std::vector<std::vector<std::byte>> out(pl.ranks.size());
    for (std::size_t i = 0; i < pl.ranks.size(); ++i) {
      out[i].resize(pl.send[i].size() * bytes);
      for (std::size_t j = 0; j < pl.send[i].size(); ++j)
        std::memcpy(out[i].data() + j * bytes, data + pl.send[i][j] * bytes, bytes);
    }
    std::vector<std::byte> in(pl.total * bytes);
    swap_with_neighbours(pl, out, in, bytes);
    std::memcpy(data + pl.n_real * bytes, in.data(), in.size());
  }
  std::size_t size(bool previous) const override { return previous ? previous_.total : now_.total; }

 private:
  // The reach carries a margin for h's growth between migrations, and a partition rebuilt
  // for a larger kernel is wider by a factor more, so that it is not rebuilt every step.
  static constexpr double kReachMargin = 1.05, kReachGrowth = 1.25;

  struct Plan {
    std::vector<int> ranks;                        // the neighbours, ascending
    std::vector<std::vector<std::uint32_t>> send;  // local particles each one gets
    std::vector<std::size_t> recv;                 // how many it sends here
    std::size_t n_real = 0, total = 0;             // total = sum of recv
    void archive(io::Archive& a) { a & ranks & send & recv & n_real & total; }
  };

  void fill_with(Set& p, Plan next) {
    previous_ = std::move(now_);
    now_ = std::move(next);
    exchange_counts(now_);
    const std::size_t n = p.n_real;
    resize_present(p, n + now_.total);
    p.origin.resize(now_.total);
    p.image.assign(now_.total, sph::GhostImage<D>{});
    for (std::size_t k = 0; k < now_.total; ++k) p.origin[k] = static_cast<std::uint32_t>(n + k);
    p.n_halo = now_.total;
    send_state(p, now_);
    ++stats_.fills;
    stats_.halo_particles += static_cast<double>(now_.total);
  }

  std::uint64_t exclusive_sum(std::uint64_t n) const {
    std::uint64_t before = 0;
    MPI_Exscan(&n, &before, 1, MPI_UINT64_T, MPI_SUM, comm_.get());
    return comm_.root() ? 0 : before;
  }
  // In pieces of at most 1 GiB (an MPI count is an int).
  static bool write_at(MPI_File f, MPI_Offset at, const void* data, std::size_t n) {
    const auto* bytes = static_cast<const char*>(data);
    for (std::size_t done = 0; done < n;) {
      const std::size_t piece = std::min<std::size_t>(n - done, std::size_t{1} << 30);
      if (MPI_File_write_at(f, at + static_cast<MPI_Offset>(done), bytes + done, static_cast<int>(piece), MPI_BYTE,
                            MPI_STATUS_IGNORE) != MPI_SUCCESS)
        return false;
      done += piece;
    }
    return true;
  }
  // A neighbour's leaf next to one of this rank's.
  struct Adjacent {
    std::uint32_t neighbour;
    std::uint32_t ghost;  // its place in that neighbour's ghosts
    grid::Box<D> box;
  };
  // The box of a rank's particles in one of its leaves (or of its strays) and their largest
  // h; h = 0: none.
  struct Extent {
    grid::Box<D> box;
    double h = 0;
    Extent() {
      box.lo.fill(std::numeric_limits<double>::infinity());
      box.hi.fill(-std::numeric_limits<double>::infinity());
    }
    void add(const sph::Vec<D>& x, double hx) {
      for (int k = 0; k < D; ++k) {
        box.lo[k] = std::min(box.lo[k], x[k]);
        box.hi[k] = std::max(box.hi[k], x[k]);
      }
      h = std::max(h, hx);
    }
    static constexpr std::size_t kDoubles = 2 * D + 1;
  };

  static Point point(const sph::Vec<D>& x) {
    Point q;
    for (int k = 0; k < D; ++k) q[k] = x[k];
    return q;
  }
  // A particle's share of a step's work, in hundredths (p4est weighs leaves in integers).
  // At rest means v = 0 exactly: the rest region skips such a particle's rates unless a
  // moving one is within reach, a layer a few h thick.
  int weight(const Set& p, std::size_t a) const {
    double w = 1.0;
    if (!p.F.empty() && p.F[a] > 0.0 && p.F[a] < 1.0) w = weights_.burning;
    else if (p.v[a] == sph::Vec<D>::Zero()) w = weights_.at_rest;
    return static_cast<int>(std::lround(100.0 * w));
  }

  // Trees about as wide as the box's narrowest side, refined to leaves of at least `cut`.
  // Along a periodic axis a whole number of trees spans the period; a period narrower than
  // `cut` is one leaf wide (a particle's neighbours across it are then in its own leaf row).
  void build(double reach) {
    reach_ = reach;
    skin_ = 0.5 * reach;
    const double cut = reach_ + 2.0 * skin_;
    double narrow = std::numeric_limits<double>::infinity();
    for (int k = 0; k < D; ++k) narrow = std::min(narrow, std::max(hi_[k] - lo_[k], cut));
    const int level = std::clamp(static_cast<int>(std::floor(std::log2(narrow / cut))), 0, 12);
    const double tree = std::ldexp(cut, level);
    std::array<int, D> trees{};
    Point size{};
    for (int k = 0; k < D; ++k) {
      const double extent = hi_[k] - lo_[k];
      trees[k] = periodic_[k] ? std::max(1, static_cast<int>(std::floor(extent / tree)))
                              : std::max(1, static_cast<int>(std::ceil(extent / tree)));
      size[k] = periodic_[k] ? extent / trees[k] : tree;
    }
    partition_ = std::make_unique<grid::Partition<D>>(comm_.get(), lo_, size, trees, level, periodic_);
    neighbours_ = partition_->neighbours();
    index_mirrors();
  }

  // A new split by the weight of the particles here in this rank's leaves. Collective.
  void split_by_weight(const Set& p) {
    std::vector<int> w(partition_->leaves().size(), 0);
    for (std::size_t a = 0; a < p.n_real; ++a)
      if (long l = partition_->local_leaf(point(p.x[a])); l >= 0) w[static_cast<std::size_t>(l)] += weight(p, a);
    partition_->repartition(w);
    neighbours_ = partition_->neighbours();
    index_mirrors();
  }

  // Whether two leaves touch (across a period too).
  bool touch(const grid::Box<D>& a, const grid::Box<D>& b) const {
    const double tol = 1e-9 * partition_->leaf_size();
    const auto& period = partition_->periods();
    bool all = true;
    for (int k = 0; k < D && all; ++k) {
      auto meets = [&](double shift) { return b.lo[k] + shift <= a.hi[k] + tol && a.lo[k] <= b.hi[k] + shift + tol; };
      all = meets(0.0) || (period[k] > 0 && (meets(period[k]) || meets(-period[k])));
    }
    return all;
  }
  double distance(const grid::Box<D>& b, const Point& x) const {
    return grid::periodic_distance<D>(b, x, partition_->periods());
  }

  // Per local leaf, the neighbours' leaves that touch it.
  void index_mirrors() {
    adjacent_.assign(partition_->leaves().size(), {});
    mirror_boxes_.clear();
    for (std::uint32_t i = 0; i < neighbours_.size(); ++i)
      for (std::uint32_t m : neighbours_[i].mirrors) {
        const grid::Box<D>& own = partition_->leaves()[m];
        mirror_boxes_.push_back(own);
        for (std::uint32_t k = 0; k < neighbours_[i].ghosts.size(); ++k)
          if (touch(own, neighbours_[i].ghosts[k])) adjacent_[m].push_back({i, k, neighbours_[i].ghosts[k]});
      }
  }

  // How far x lies outside this rank's leaves (0 inside). Outside, the nearest of them is
  // on the boundary with another rank: a mirror.
  double stray(const Point& x) const {
    if (partition_->local_leaf(x) >= 0) return 0.0;
    double d = std::numeric_limits<double>::infinity();
    for (const auto& b : mirror_boxes_) d = std::min(d, distance(b, x));
    return d;
  }

  bool imbalanced(const Set& p) const {
    double w = 0;
    for (std::size_t a = 0; a < p.n_real; ++a) w += weight(p, a);
    const double heaviest = comm_.max(w), mean = comm_.sum(w) / comm_.size();
    return mean > 0 && heaviest > (1.0 + imbalance_) * mean;
  }

  // The halo of an evaluation: a particle a goes to a neighbour that may hold a partner b,
  // |x_a - x_b| < h_a + h_b (the neighbour search's pairs), judged by the box and the
  // largest h of that neighbour's particles in each of its leaves next to a's (and of its
  // strays), exchanged first. Leaves are sized by the largest kernel of the run; where the
  // particles are finer than that (an adaptive run's band) the halo is as deep as their own
  // kernels, not the leaves' reach + skin.
  Plan plan(const Set& p) {
    std::vector<long> leaf(p.n_real);
    for (std::size_t a = 0; a < p.n_real; ++a) leaf[a] = partition_->local_leaf(point(p.x[a]));
    exchange_extents(p, leaf);
    Plan pl;
    pl.n_real = p.n_real;
    for (const auto& n : neighbours_) pl.ranks.push_back(n.rank);
    pl.send.resize(pl.ranks.size());
    pl.recv.assign(pl.ranks.size(), 0);
    std::vector<std::uint32_t> last(pl.ranks.size(), std::numeric_limits<std::uint32_t>::max());
    auto offer = [&](std::uint32_t a, std::uint32_t i, const Extent& e, const Point& x) {
      if (last[i] != a && e.h > 0 && distance(e.box, x) < (p.h[a] + e.h) * kReachMargin) {
        pl.send[i].push_back(a);
        last[i] = a;
      }
    };
    for (std::uint32_t a = 0; a < p.n_real; ++a) {
      const Point x = point(p.x[a]);
      if (leaf[a] >= 0) {
        for (const auto& adj : adjacent_[static_cast<std::size_t>(leaf[a])])
          offer(a, adj.neighbour, extents_[adj.neighbour][adj.ghost], x);
      } else {
        for (std::uint32_t i = 0; i < neighbours_.size(); ++i)
          for (std::uint32_t k = 0; k < neighbours_[i].ghosts.size(); ++k) offer(a, i, extents_[i][k], x);
      }
      for (std::uint32_t i = 0; i < neighbours_.size(); ++i) offer(a, i, extents_[i].back(), x);  // its strays
    }
    return pl;
  }

  // To each neighbour, the extents of this rank's particles in the leaves it sees (in the
  // order of its ghosts, p4est's mirror order) and of its strays; from each, the same of its.
  void exchange_extents(const Set& p, const std::vector<long>& leaf) {
    std::vector<Extent> mine(partition_->leaves().size());
    Extent strays;
    for (std::size_t a = 0; a < p.n_real; ++a)
      (leaf[a] >= 0 ? mine[static_cast<std::size_t>(leaf[a])] : strays).add(p.x[a], p.h[a]);
    constexpr std::size_t m = Extent::kDoubles;
    auto put = [](const Extent& e, double* out) {
      for (int k = 0; k < D; ++k) {
        out[k] = e.box.lo[k];
        out[D + k] = e.box.hi[k];
      }
      out[2 * D] = e.h;
    };
    std::vector<std::vector<double>> out(neighbours_.size()), in(neighbours_.size());
    std::vector<MPI_Request> req;
    for (std::size_t i = 0; i < neighbours_.size(); ++i) {
      const auto& n = neighbours_[i];
      out[i].resize(m * (n.mirrors.size() + 1));
      for (std::size_t j = 0; j < n.mirrors.size(); ++j) put(mine[n.mirrors[j]], out[i].data() + m * j);
      put(strays, out[i].data() + m * n.mirrors.size());
      in[i].resize(m * (n.ghosts.size() + 1));
      req.emplace_back();
      MPI_Irecv(in[i].data(), static_cast<int>(in[i].size()), MPI_DOUBLE, n.rank, kExtentTag, comm_.get(), &req.back());
      req.emplace_back();
      MPI_Isend(out[i].data(), static_cast<int>(out[i].size()), MPI_DOUBLE, n.rank, kExtentTag, comm_.get(), &req.back());
      stats_.bytes_sent += static_cast<double>(out[i].size() * sizeof(double));
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    extents_.assign(neighbours_.size(), {});
    for (std::size_t i = 0; i < neighbours_.size(); ++i) {
      extents_[i].resize(neighbours_[i].ghosts.size() + 1);
      for (std::size_t j = 0; j < extents_[i].size(); ++j) {
        const double* e = in[i].data() + m * j;
        for (int k = 0; k < D; ++k) {
          extents_[i][j].box.lo[k] = e[k];
          extents_[i][j].box.hi[k] = e[D + k];
        }
        extents_[i][j].h = e[2 * D];
      }
    }
  }

  // The deep halo (fill_deep): each particle to the neighbours whose leaves lie within
  // reach + skin of it (those next to its leaf; all of them for a stray).
  Plan deep_plan(const Set& p) const {
    Plan pl;
    pl.n_real = p.n_real;
    for (const auto& n : neighbours_) pl.ranks.push_back(n.rank);
    pl.send.resize(pl.ranks.size());
    pl.recv.assign(pl.ranks.size(), 0);
    const double cut = reach_ + skin_;
    std::vector<std::uint32_t> last(pl.ranks.size(), std::numeric_limits<std::uint32_t>::max());
    auto offer = [&](std::uint32_t a, std::uint32_t i, const grid::Box<D>& box, const Point& x) {
      if (last[i] != a && distance(box, x) < cut) {
        pl.send[i].push_back(a);
        last[i] = a;
      }
    };
    for (std::uint32_t a = 0; a < p.n_real; ++a) {
      const Point x = point(p.x[a]);
      const long l = partition_->local_leaf(x);
      if (l >= 0) {
        for (const auto& adj : adjacent_[static_cast<std::size_t>(l)]) offer(a, adj.neighbour, adj.box, x);
      } else {
        for (std::uint32_t i = 0; i < neighbours_.size(); ++i)
          for (const auto& g : neighbours_[i].ghosts) offer(a, i, g, x);
      }
    }
    return pl;
  }

  void exchange_counts(Plan& pl) {
    std::vector<unsigned long> out(pl.ranks.size()), in(pl.ranks.size());
    std::vector<MPI_Request> req;
    for (std::size_t i = 0; i < pl.ranks.size(); ++i) {
      out[i] = pl.send[i].size();
      req.emplace_back();
      MPI_Irecv(&in[i], 1, MPI_UNSIGNED_LONG, pl.ranks[i], kCountTag, comm_.get(), &req.back());
      req.emplace_back();
      MPI_Isend(&out[i], 1, MPI_UNSIGNED_LONG, pl.ranks[i], kCountTag, comm_.get(), &req.back());
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    pl.total = 0;
    for (std::size_t i = 0; i < pl.ranks.size(); ++i) pl.total += pl.recv[i] = in[i];
  }

  // out[i] to neighbour i; what they send lands in `in` in neighbour order.
  void swap_with_neighbours(const Plan& pl, const std::vector<std::vector<std::byte>>& out,
                            std::vector<std::byte>& in, std::size_t bytes) {
    std::vector<MPI_Request> req;
    std::size_t at = 0;
    for (std::size_t i = 0; i < pl.ranks.size(); ++i) {
      if (pl.recv[i] > 0) {
        req.emplace_back();
        MPI_Irecv(in.data() + at, static_cast<int>(pl.recv[i] * bytes), MPI_BYTE, pl.ranks[i], kDataTag,
                  comm_.get(), &req.back());
      }
      at += pl.recv[i] * bytes;
      if (!out[i].empty()) {
        req.emplace_back();
        MPI_Isend(out[i].data(), static_cast<int>(out[i].size()), MPI_BYTE, pl.ranks[i], kDataTag,
                  comm_.get(), &req.back());
        stats_.bytes_sent += static_cast<double>(out[i].size());
      }
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  }

  // --- a particle's state as bytes: every field the run has, in the registry's order ---
  // The fields a run has are the same on every rank (a rank without particles has empty
  // arrays, which say nothing): agreed once, as a bit per field.
  std::uint64_t present_fields(const Set& p) const { return comm_.bit_or(sph::field_bits(p)); }
  // What a particle carries: everything when it moves to another rank (or into a
  // checkpoint), all but its recorded state when it is a halo copy (only a particle's own
  // rank re-evaluates at it): 112 of its 290 bytes in 2D.
  enum class Scope { whole, halo };
  // The fields of mask `present` (a bit per field of the registry, in its order).
  template <class F>
  static void each_field_of(std::uint64_t present, Set& p, F&& f, Scope scope) {
    int i = 0;
    sph::for_each_field(p, [&](const auto&, auto& a) {
      using T = typename std::remove_reference_t<decltype(a)>::value_type;
      const bool recorded = std::is_same_v<T, sph::EvaluatedState<D>>;
      if (present >> i & 1 && !(scope == Scope::halo && recorded)) f(a);
      ++i;
    });
  }
  static std::size_t record_bytes(std::uint64_t present, Set& p, Scope scope) {
    std::size_t b = 0;
    each_field_of(present, p, [&](auto& a) { b += sizeof(a[0]); }, scope);
    return b;
  }
  static void resize_fields(std::uint64_t present, Set& p, std::size_t n) {
    each_field_of(present, p, [&](auto& a) {
      using T = typename std::remove_reference_t<decltype(a)>::value_type;
      a.resize(n, sph::zero_value<T>());
    }, Scope::whole);
  }
  static void unpack_fields(std::uint64_t present, Set& p, const std::byte* in, std::size_t count,
                            std::size_t first, Scope scope) {
    const std::size_t bytes = record_bytes(present, p, scope);
    std::size_t offset = 0;
    each_field_of(present, p, [&](auto& a) {
      const std::size_t s = sizeof(a[0]);
      for (std::size_t j = 0; j < count; ++j) std::memcpy(static_cast<void*>(&a[first + j]), in + j * bytes + offset, s);
      offset += s;
    }, scope);
  }
  template <class F>
  void each_present(Set& p, F&& f, Scope scope = Scope::whole) const {
    each_field_of(present_, p, f, scope);
  }
  std::size_t bytes_per_particle(Set& p, Scope scope = Scope::whole) const {
    return record_bytes(present_, p, scope);
  }
  void resize_present(Set& p, std::size_t n) const { resize_fields(present_, p, n); }
  void pack(Set& p, const std::vector<std::uint32_t>& which, std::vector<std::byte>& out,
            Scope scope = Scope::whole) const {
    const std::size_t bytes = bytes_per_particle(p, scope);
    out.resize(which.size() * bytes);
    std::size_t offset = 0;
    each_present(p, [&](auto& a) {
      const std::size_t s = sizeof(a[0]);
      for (std::size_t j = 0; j < which.size(); ++j) std::memcpy(out.data() + j * bytes + offset, &a[which[j]], s);
      offset += s;
    }, scope);
  }
  void unpack(Set& p, const std::vector<std::byte>& in, std::size_t first, Scope scope = Scope::whole) const {
    unpack_fields(present_, p, in.data(), in.size() / bytes_per_particle(p, scope), first, scope);
  }
  void send_state(Set& p, const Plan& pl) {
    const std::size_t bytes = bytes_per_particle(p, Scope::halo);
    std::vector<std::vector<std::byte>> out(pl.ranks.size());
    for (std::size_t i = 0; i < pl.ranks.size(); ++i) pack(p, pl.send[i], out[i], Scope::halo);
    std::vector<std::byte> in(pl.total * bytes);
    swap_with_neighbours(pl, out, in, bytes);
    unpack(p, in, pl.n_real, Scope::halo);
  }

  // Every real particle to the rank that owns its position (any rank: MPI_Alltoallv).
  void send_to_owners(Set& p) {
    const int ranks = comm_.size(), me = comm_.rank();
    std::vector<std::vector<std::uint32_t>> to(static_cast<std::size_t>(ranks));
    std::vector<std::uint32_t> keep;
    for (std::uint32_t a = 0; a < p.n_real; ++a) {
      const int o = partition_->owner(point(p.x[a]));
      (o == me ? keep : to[static_cast<std::size_t>(o)]).push_back(a);
    }
    const std::size_t bytes = bytes_per_particle(p);
    std::vector<int> send_n(ranks), recv_n(ranks), send_at(ranks + 1, 0), recv_at(ranks + 1, 0);
    std::vector<std::byte> out;
    for (int r = 0; r < ranks; ++r) {
      std::vector<std::byte> part;
      pack(p, to[static_cast<std::size_t>(r)], part);
      out.insert(out.end(), part.begin(), part.end());
      send_n[r] = static_cast<int>(part.size());
      send_at[r + 1] = send_at[r] + send_n[r];
      stats_.migrated += static_cast<double>(to[static_cast<std::size_t>(r)].size());
    }
    MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm_.get());
    for (int r = 0; r < ranks; ++r) recv_at[r + 1] = recv_at[r] + recv_n[r];
    std::vector<std::byte> in(static_cast<std::size_t>(recv_at[ranks]));
    MPI_Alltoallv(out.data(), send_n.data(), send_at.data(), MPI_BYTE, in.data(), recv_n.data(),
                  recv_at.data(), MPI_BYTE, comm_.get());
    stats_.bytes_sent += static_cast<double>(out.size());
    const std::uint64_t next_id = p.next_id;
    Set kept = sph::subset(p, keep);
    const std::size_t n = kept.n_real, arrived = in.size() / bytes;
    resize_present(kept, n + arrived);
    unpack(kept, in, n);
    kept.n_real = n + arrived;
    kept.next_id = next_id;
    p = std::move(kept);
  }

  static constexpr int kCountTag = 7101, kDataTag = 7102, kExtentTag = 7103;
  Comm comm_;
  Point lo_, hi_;
  double imbalance_, reach_ = 0, skin_ = 0;
  Weights weights_;
  std::array<bool, D> periodic_{};
  std::unique_ptr<grid::Partition<D>> partition_;
  std::vector<typename grid::Partition<D>::Neighbour> neighbours_;
  std::vector<std::vector<Adjacent>> adjacent_;
  std::vector<std::vector<Extent>> extents_;  // per neighbour: per ghost, then its strays
  std::vector<grid::Box<D>> mirror_boxes_;
  std::uint64_t present_ = ~0ull;
  Plan now_, previous_;
  long steps_since_ = 0;
  bool joined_ = false;  // particles joined through route() since the last migration
  DomainStats stats_;
};

}  // namespace ignis::parallel
