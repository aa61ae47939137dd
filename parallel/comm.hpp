// The ranks of a distributed run, as the rest of the code needs them: who this rank is, and
// the reductions the step, the gauges, the burn and the summary take over all ranks. A
// default Comm is one process without MPI (every reduction is the value itself), so serial
// code calls the same functions and stays bit for bit what it was.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ignis::parallel {

class Comm {
 public:
  Comm() = default;  // one process, no MPI
  explicit Comm(MPI_Comm c) : comm_(c) {
    MPI_Comm_rank(c, &rank_);
    MPI_Comm_size(c, &size_);
  }
  bool distributed() const { return size_ > 1; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  MPI_Comm get() const { return comm_; }

  double min(double x) const { return reduce(x, MPI_MIN); }
  double max(double x) const { return reduce(x, MPI_MAX); }
  double sum(double x) const { return reduce(x, MPI_SUM); }
  long max(long x) const { return reduce(x, MPI_MAX); }
  long sum(long x) const { return reduce(x, MPI_SUM); }
  std::uint64_t sum(std::uint64_t x) const { return reduce(x, MPI_SUM); }
  bool any(bool x) const { return reduce(static_cast<int>(x), MPI_LOR) != 0; }
  std::uint64_t bit_or(std::uint64_t x) const { return reduce(x, MPI_BOR); }
  // Element-wise over ranks, in place.
  void sum(std::vector<double>& v) const { reduce_in_place(v, MPI_SUM); }
  void max(std::vector<double>& v) const { reduce_in_place(v, MPI_MAX); }
  void min(std::vector<double>& v) const { reduce_in_place(v, MPI_MIN); }

  // The rank holding the smallest x (the lowest such rank on a tie) and that x.
  std::pair<double, int> min_location(double x) const {
    if (!distributed()) return {x, 0};
    struct {
      double value;
      int rank;
    } in{x, rank_}, out{};
    MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, comm_);
    return {out.value, out.rank};
  }
  // Rank `from`'s text, on every rank.
  std::string broadcast(std::string text, int from) const {
    if (!distributed()) return text;
    unsigned long n = text.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, from, comm_);
    text.resize(n);
    MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, from, comm_);
    return text;
  }
  void barrier() const {
    if (distributed()) MPI_Barrier(comm_);
  }

 private:
  template <class T>
  static MPI_Datatype type() {
    if constexpr (std::is_same_v<T, double>) return MPI_DOUBLE;
    else if constexpr (std::is_same_v<T, long>) return MPI_LONG;
    else if constexpr (std::is_same_v<T, std::uint64_t>) return MPI_UINT64_T;
    else return MPI_INT;
  }
  template <class T>
  T reduce(T x, MPI_Op op) const {
    if (!distributed()) return x;
    T out{};
    MPI_Allreduce(&x, &out, 1, type<T>(), op, comm_);
    return out;
  }
  void reduce_in_place(std::vector<double>& v, MPI_Op op) const {
    if (!distributed() || v.empty()) return;
    MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, op, comm_);
  }

  MPI_Comm comm_ = MPI_COMM_SELF;
  int rank_ = 0, size_ = 1;
};

}  // namespace ignis::parallel
