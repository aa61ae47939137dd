// The background grid's p4est forest (2D). This room knows cells, not SPH; later issues add
// tagging near shocks, 2:1 balance, partition and cell data on top of this handle.
#pragma once
#include <cstddef>
#include <functional>

namespace ignis::grid {

// A p4est forest on the unit square, owned (created and destroyed) by this object.
class Forest2 {
 public:
  // sc and p4est must be initialised once per process; this does it on first use.
  explicit Forest2(int initial_level);
  ~Forest2();
  Forest2(const Forest2&) = delete;
  Forest2& operator=(const Forest2&) = delete;

  // Refines every leaf whose centre (in [0,1]^2) satisfies `tag`, once, then 2:1 balances.
  void refine_where(const std::function<bool(double x, double y)>& tag);
  std::size_t leaves() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace ignis::grid
