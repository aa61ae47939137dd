// The 1D forest: a row of dyadic trees, each leaf a (tree, level, index) interval, kept in
// x order (the curve of 1D).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "grid/forest.hpp"

namespace ignis::grid {

template <>
struct Forest<1>::Impl {
  struct Cell {
    int tree, level;
    std::int64_t index;  // within the tree, at its level
    std::uint32_t first;  // where its data come from (AdaptMap)
    std::uint8_t count;
  };
  double lo, tree_size;
  int trees;
  std::vector<Cell> cells;

  double left(const Cell& c) const {
    return lo + tree_size * (c.tree + std::ldexp(static_cast<double>(c.index), -c.level));
  }
  static std::array<Cell, 2> children(const Cell& c) {
    return {Cell{c.tree, c.level + 1, 2 * c.index, c.first, c.count},
            Cell{c.tree, c.level + 1, 2 * c.index + 1, c.first, c.count}};
  }
};

template <>
void Forest<1>::refresh();

template <>
Forest<1>::Forest(const std::array<double, 1>& lo, double tree_size, const std::array<int, 1>& trees,
                  int min_level, int max_level)
    : impl_(std::make_unique<Impl>()), min_level_(min_level), max_level_(max_level),
      lo_(lo), tree_size_(tree_size), trees_(trees) {
  if (!(tree_size > 0) || trees[0] < 1 || min_level < 0 || max_level < min_level || max_level > 60)
    throw std::invalid_argument("grid::Forest<1>: needs tree_size > 0, trees >= 1, 0 <= min_level <= max_level <= 60");
  impl_->lo = lo[0];
  impl_->tree_size = tree_size;
  impl_->trees = trees[0];
  for (int t = 0; t < trees[0]; ++t)
    for (std::int64_t i = 0; i < (std::int64_t{1} << min_level); ++i)
      impl_->cells.push_back({t, min_level, i, 0, 1});
  refresh();
}

#include "grid/forest_members.hpp"  // NOLINT: inside the namespace, now that Impl is known

template <>
void Forest<1>::refresh() {
  leaves_.resize(impl_->cells.size());
  faces_.clear();
  for (std::size_t k = 0; k < impl_->cells.size(); ++k) {
    const auto& c = impl_->cells[k];
    leaves_[k] = {c.level, {impl_->left(c)}, std::ldexp(impl_->tree_size, -c.level)};
    if (k > 0) faces_.push_back({static_cast<std::uint32_t>(k - 1), static_cast<std::uint32_t>(k), 0});
  }
}

template <>
AdaptMap Forest<1>::adapt(const std::vector<int>& tags) {
  auto& cells = impl_->cells;
  if (tags.size() != cells.size())
    throw std::invalid_argument("grid::Forest::adapt: " + std::to_string(tags.size()) + " tags for " +
                                std::to_string(cells.size()) + " leaves");
  using Cell = Impl::Cell;
  std::vector<Cell> next;
  next.reserve(cells.size() * 2);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    Cell c = cells[k];
    c.first = static_cast<std::uint32_t>(k);
    c.count = 1;
    const bool family = k + 1 < cells.size() && c.index % 2 == 0 && cells[k + 1].tree == c.tree &&
                        cells[k + 1].level == c.level && cells[k + 1].index == c.index + 1;
    if (family && c.level > min_level_ && tags[k] < 0 && tags[k + 1] < 0) {
      next.push_back({c.tree, c.level - 1, c.index / 2, c.first, 2});
      ++k;
    } else if (tags[k] > 0 && c.level < max_level_) {
      for (const auto& child : Impl::children(c)) next.push_back(child);
    } else {
      next.push_back(c);
    }
  }
  // 2:1 balance: neighbours differ by at most one level (refining the coarser one).
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<Cell> balanced;
    balanced.reserve(next.size());
    for (std::size_t k = 0; k < next.size(); ++k) {
      const int finest_neighbour = std::max(k > 0 ? next[k - 1].level : 0,
                                            k + 1 < next.size() ? next[k + 1].level : 0);
      if (finest_neighbour > next[k].level + 1) {
        for (const auto& child : Impl::children(next[k])) balanced.push_back(child);
        changed = true;
      } else {
        balanced.push_back(next[k]);
      }
    }
    next.swap(balanced);
  }
  cells.swap(next);
  AdaptMap map;
  for (const auto& c : cells) {
    map.first.push_back(c.first);
    map.count.push_back(c.count);
  }
  refresh();
  return map;
}

template <>
std::size_t Forest<1>::locate(const std::array<double, 1>& x) const {
  const double hi = impl_->lo + impl_->tree_size * impl_->trees;
  if (!(x[0] >= impl_->lo && x[0] <= hi))
    throw std::out_of_range("grid::Forest::locate: the point is outside the forest");
  const auto it = std::upper_bound(leaves_.begin(), leaves_.end(), x[0],
                                   [](double v, const Leaf<1>& l) { return v < l.lo[0]; });
  return static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - leaves_.begin() - 1));
}

template class Forest<1>;

}  // namespace ignis::grid
