// The particle field registry: every per-particle array of ParticleSet is declared once,
// in particle_fields() below, with
// - its ghost rule: how a ghost (mirror image, periodic image, later an MPI halo copy) is made
//   from its origin through a GhostImage;
// - its transfer rule: how a remap onto a new particle set (regularisation, coupling/) carries
//   it;
// - its snapshot name (null: not written as is).
// Resize, ghost copies, permutations, mirror flips and snapshots all iterate this list, so a
// field added here is carried everywhere, and one cannot be forgotten in one of them.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <vector>

namespace ignis::sph {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;
// The in-plane deviatoric stress; in 1D and 2D plane strain the missing diagonal terms follow
// from the zero trace (strength.hpp).
template <int D>
using Tensor = Eigen::Matrix<double, D, D>;

// How a ghost is made from its origin: x = flip * x_origin + shift (component-wise),
// v = flip * v_origin, S_kl = flip_k flip_l S_origin,kl. A mirror in the plane x_k = 0 flips
// axis k; a periodic image shifts by the period; an MPI halo copy is the identity.
template <int D>
struct GhostImage {
  Vec<D> flip = Vec<D>::Ones();
  Vec<D> shift = Vec<D>::Zero();
};

// A particle's state at the last evaluation of the rates (time_step.hpp): the predicted
// state of the step that ended, from which the final kick moved v, rho, e, h, alpha, lambda
// and S, and before the burn moved F. A reorder re-evaluates at it, so that it changes the
// rates by round-off alone (summation order) and the run stays the one without it.
template <int D>
struct EvaluatedState {
  Vec<D> v = Vec<D>::Zero();
  double rho = 0, e = 0, h = 0, alpha = 0, lambda = 0, F = 0;
  Tensor<D> S = Tensor<D>::Zero();
  static EvaluatedState Zero() { return {}; }
};

enum class GhostRule {
  copy,      // the origin's value
  position,  // flip * x + shift
  vector,    // flip * v
  tensor,    // flip_k flip_l S_kl
};

enum class Transfer {
  placed,     // set by the new particle set itself (position, smoothing length)
  extensive,  // a share of the old particles' amounts (mass)
  intensive,  // the mass-weighted mean of the old particles' values (v, e, F, S, ...)
  lagrangian, // a point's initial position: the new position less the mean displacement
  label,      // taken from the old particle that contributes most (material, failed)
  identity,   // new particles get new ids; a particle kept as it is keeps its own
  derived,    // recomputed from the state afterwards (P, c)
};

// One field: a member of the particle set, its rules, and whether it exists only in scenes
// that need it (empty otherwise: burn fraction, strength, failure).
template <class Set, class T>
struct Field {
  const char* snapshot;  // dataset name in snapshots; nullptr: not written as is
  std::vector<T> Set::*member;
  GhostRule ghost;
  Transfer transfer;
  bool optional;
};

template <class Set, class T>
constexpr Field<Set, T> field(const char* snapshot, std::vector<T> Set::*member, GhostRule g,
                              Transfer t, bool optional = false) {
  return {snapshot, member, g, t, optional};
}

// The value of a new entry: zero (Eigen's default constructor leaves a vector uninitialised).
template <class T>
T zero_value() {
  if constexpr (std::is_arithmetic_v<T>) return T{};
  else return T::Zero();
}

// The ghost's value of a field under an image.
template <int D, class T>
T imaged(const T& value, GhostRule rule, const GhostImage<D>& g) {
  if constexpr (std::is_same_v<T, Vec<D>>) {
    if (rule == GhostRule::position) return g.flip.cwiseProduct(value) + g.shift;
    if (rule == GhostRule::vector) return g.flip.cwiseProduct(value);
    return value;
  } else if constexpr (std::is_same_v<T, Tensor<D>>) {
    if (rule == GhostRule::tensor) return g.flip.asDiagonal() * value * g.flip.asDiagonal();
    return value;
  } else if constexpr (std::is_same_v<T, EvaluatedState<D>>) {  // its vector and tensor turn too
    T image = value;
    image.v = g.flip.cwiseProduct(value.v);
    image.S = g.flip.asDiagonal() * value.S * g.flip.asDiagonal();
    return image;
  } else {
    return value;
  }
}

// Calls f(field, array) for every field of the set p (const or not).
template <class Set, class F>
void for_each_field(Set& p, F&& f) {
  using Plain = std::remove_const_t<Set>;
  std::apply([&](const auto&... fl) { (f(fl, p.*(fl.member)), ...); }, Plain::fields());
}

// A bit per field of the registry, in its order: set where the set has the field (every
// required one; an optional one where its array is not empty). A set without particles
// has empty arrays, which say nothing: over ranks, take the bitwise or.
template <class Set>
std::uint64_t field_bits(const Set& p) {
  std::uint64_t bits = 0;
  int i = 0;
  for_each_field(p, [&](const auto& f, const auto& a) {
    if (!f.optional || !a.empty()) bits |= 1ull << i;
    ++i;
  });
  return bits;
}

}  // namespace ignis::sph
