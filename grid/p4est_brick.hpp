// The brick of trees both forests stand on (forest_p4est.cpp, partition_p4est.cpp): its
// connectivity (periodic along the axes asked for: the last tree's far face joins the
// first's), a quadrant's corner in brick units (unwrapped: the last tree's far corner is at
// trees[k] along a periodic axis too), and the tree at each brick position.
// Included after p4est's (or, through p4est_to_p8est.h, p8est's) headers; internal to grid/.
#pragma once
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

namespace ignis::grid::detail {

// A template of the dimension (not an anonymous type): a forest's Impl derives from it, and
// each dimension's translation units define it alike.
template <int Dim>
struct Brick {
  static_assert(Dim == P4EST_DIM);
  p4est_connectivity_t* conn = nullptr;
  std::array<int, P4EST_DIM> trees{};
  std::vector<p4est_topidx_t> tree_at;  // the tree at brick position i + nx (j + ny k)

  Brick() = default;
  Brick(const Brick&) = delete;
  Brick& operator=(const Brick&) = delete;
  // A derived forest destroys its p4est first (its destructor runs before this one).
  ~Brick() {
    if (conn) p4est_connectivity_destroy(conn);
  }

  void build(const std::array<int, P4EST_DIM>& t, const std::array<bool, P4EST_DIM>& periodic = {}) {
    trees = t;
#ifndef P4_TO_P8
    conn = p4est_connectivity_new_brick(t[0], t[1], periodic[0], periodic[1]);
#else
    conn = p8est_connectivity_new_brick(t[0], t[1], t[2], periodic[0], periodic[1], periodic[2]);
#endif
    std::size_t cells = 1;
    for (int n : t) cells *= static_cast<std::size_t>(n);
    tree_at.assign(cells, -1);
    p4est_quadrant_t origin;
    std::memset(&origin, 0, sizeof origin);
    for (p4est_topidx_t tree = 0; tree < conn->num_trees; ++tree) {
      const auto v = corner(tree, &origin);
      std::size_t index = 0;
      for (int k = P4EST_DIM - 1; k >= 0; --k)
        index = index * static_cast<std::size_t>(t[k]) + static_cast<std::size_t>(std::lround(v[k]));
      tree_at[index] = tree;
    }
  }

  std::array<double, 3> corner(p4est_topidx_t t, const p4est_quadrant_t* q) const {
    std::array<double, 3> v{};
#ifndef P4_TO_P8
    p4est_qcoord_to_vertex(conn, t, q->x, q->y, v.data());
#else
    p4est_qcoord_to_vertex(conn, t, q->x, q->y, q->z, v.data());
#endif
    return v;
  }
};

}  // namespace ignis::grid::detail
