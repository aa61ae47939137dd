// The parameters of the SPH equations (rates.hpp): the deck's numerical choices, and what
// the pair terms need of each material (MaterialProps, made once from the scene's table).
#pragma once
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "particles/dissipation.hpp"
#include "particles/particle_set.hpp"
#include "particles/strength.hpp"

namespace ignis::sph {

struct TensileCorrection {
  bool enabled = false;  // the report leaves it off
  double epsilon = 0.3, exponent = 4;
  double h_over_dx = 1.5;  // the reference spacing of f = W(r) / W(dx)
};

// A short-range repulsion between two particles nearer than half their spacing s_ab
// (a contact core): the report's pair forces fade as r -> 0 with the kernel gradient, and
// vanish where P <= 0, so torn material (P = 0) and a splash in tension can fly through one
// another and pair. The force 2 mu C^2 / s_ab (1 - 2 r / s_ab)^2, mu the reduced mass, is
// a barrier of mu C^2 / 3: it stops any approach slower than 0.8 C. Nearest neighbours sit
// near s_ab apart, so it is silent wherever the particles are in order.
// C is the mean of the two materials' sound speeds at rest, fixed: a core scaled by the
// current c fed on itself in torn Kapton blown back by the products (6.2 at 2.5 um, from
// 0.37 us): its c rises as it thins (5 km/s at 5 % of rho0), the stiffer core flung the
// fragments apart, the work it drew drove e far below zero and c to hundreds of km/s.
// s_a is the particle's spacing at rest, (m / rho_rest)^(1/D), fixed like C: the force is
// then a function of r alone for each pair, a conservative pair potential, so the energy
// the compatible update books in e on approach comes back on parting. A core that grew
// with the current spacing (expansion) caught pairs inside it and pushed them apart on
// the internal energy of expanding products and torn Kapton (e < 0, c^2 < 0 at 0.37 us in
// 6.2 at 2.5 um). A lattice would enter it compressed to half its rest spacing along a
// shock, rho / rho0 = 2 in uniaxial strain; the report's shocks stay below (1.59 at most).
struct ContactCore {
  bool enabled = true;
  double radius = 0.5;  // in units of s_ab
};

// What the pair terms need of a material beyond P and c (the scene's material table makes
// them once, src/scene/material_table.hpp).
struct MaterialProps {
  StrengthParams strength;      // inactive (G = 0): no strength
  // The specific energy a unit of burn fraction has released (kJ/g). The energy e includes
  // the chemical energy, so at one temperature burnt material has the lower e; conductivity
  // and its switch act on the thermal part e + F q instead, which is e itself for inert
  // material.
  double heat_of_reaction = 0;
  // The contact core's C and rho_rest: the least sound speed and the largest density of the
  // material's particles in the initial state (each material is at rest in one state, or
  // two for a shock tube's gas); 0: no core.
  double rest_sound_speed = 0, rest_density = 0;
};

// rest_sound_speed and rest_density of each material from the particles of the initial
// state, where each process may hold a share of them: `reduce(c, rho)` takes the least c
// and the largest rho of every material over all of them.
template <int D, class Reduce>
void rest_state_of(const ParticleSet<D>& p, std::vector<MaterialProps>& props, Reduce&& reduce) {
  std::vector<double> c(props.size(), std::numeric_limits<double>::infinity()), rho(props.size(), 0.0);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    const auto m = static_cast<std::size_t>(p.material[a]);
    if (m >= props.size()) throw std::out_of_range("particle of material " + std::to_string(m) +
                                                   " outside the material table");
    c[m] = std::min(c[m], p.c[a]);
    rho[m] = std::max(rho[m], p.rho[a]);
  }
  reduce(c, rho);
  for (std::size_t m = 0; m < props.size(); ++m) {
    props[m].rest_sound_speed = std::isfinite(c[m]) ? c[m] : 0.0;  // no particle of it
    props[m].rest_density = rho[m];
  }
}

// The same from particles all here.
template <int D>
void rest_state_of(const ParticleSet<D>& p, std::vector<MaterialProps>& props) {
  rest_state_of(p, props, [](std::vector<double>&, std::vector<double>&) {});
}

// s_a = (m_a / rho_rest)^(1/D); 0 (no core) for a material without a rest state.
template <int D>
double contact_spacing(const MaterialProps& mat, double m) {
  if (mat.rest_density <= 0.0) return 0.0;
  const double v = m / mat.rest_density;
  if constexpr (D == 1) return v;
  else if constexpr (D == 2) return std::sqrt(v);
  else return std::cbrt(v);
}

struct SphParams {
  double xsph_chi = 0.5;
  bool contact_no_tension = true;
  ContactCore core;
  bool skip_rest = true;  // skip the particles of the region still at rest (rest_region.hpp)
  // How a pair's work -m_a m_b g_ab . u_ab heats its two particles (rates.hpp, pair_loop):
  // false, half each (Owen's compatible split); true, each its own pressure and stress work,
  // -m_a m_b (g_a + g_sym / 2) . u_ab, with g_sym the viscous, core and tensile parts. Both
  // conserve the pair's energy. The equal split gives a particle at a free face half of its
  // compressed neighbour's expansion work: released HNS-IV fell below its rest energy, where
  // JWL has c^2 < 0 (docs/physics.md).
  bool own_work = false;
  // 1D: every pair's kernel gradient divided by the mean of the two particles' lattice
  // moments (kernel.hpp, lattice_moment_1d at q = h rho / m, the particle's own spacing), so
  // that the gradient and divergence of a linear field are exact on a uniform lattice and
  // waves run at c, not at 0.996 c (h = 2 dx) or 0.988 c (1.5 dx). The factor is
  // pair-symmetric: momentum and energy are conserved as before. Below q = 1 (material
  // expanded to half its spacing at h = 2 dx) it keeps q = 1's 1 / 0.9375. The velocity
  // gradient of the Cullen-Dehnen switch and the reconstruction is not corrected.
  bool moment_correction = true;
  // 1D, with the moment corrected: each side of a particle (toward smaller and larger x)
  // divided by its own half moment -sum_side V_b r_ab^2 F_ab where material fills that side
  // (sum_side V_b W_ab plus half the particle's own share at least 0.45; elsewhere, at a
  // free surface, the lattice's moment as above), and a pair by the mean of a's side facing
  // b and b's side facing a, pair-symmetric as before. At a seam of resolution the lattice's
  // moment is off: the divergence of a linear flow across spacings 1 : 2 at h = 1.5 dx comes
  // out 1.09, 1.20, 1.03 of the true one on the three fine particles next to it and 0.95,
  // 0.88 on the two coarse ones; by sides 1.04, 1.07, 0.97 and 0.97, 0.94. Coarsened material
  // in motion drifted 5-10 % in density at such seams (bench/RESULTS.md). On a uniform
  // lattice it is the lattice's moment. (Each particle's own side alone would be exact but
  // not pair-symmetric; symmetric factors balanced to exactness converge slowly.)
  bool moment_by_side = false;
  DissipationParams dissipation;
  std::vector<MaterialProps> materials;  // by material index
  TensileCorrection tensile;
  // 0: every particle keeps its smoothing length. > 0: h follows the density,
  // h = h_eta (m / rho)^(1/D), so a particle keeps about the same number of neighbours as
  // the material compresses or expands (standard SPH; the report's 2D solution a).
  // The largest h it may reach: expanding material (a free surface, a vacuum) would
  // otherwise grow h without bound, and with it the neighbour search.
  double h_eta = 0, h_max = std::numeric_limits<double>::infinity();
  // With h following the density: h follows the particle's largest principal spacing
  // instead of its mean one, h = h_eta (m / rho)^(1/D) sqrt(lambda_max) with lambda_max the
  // largest eigenvalue of the unit-determinant shape of its stretch B (ParticleSet::stretch).
  // Material expanding along one axis only (the gas behind Sod's rarefaction in 2D and 3D)
  // keeps h at the same multiple of its spacing along that axis, as in 1D, where the density
  // rule lets h fall to one spacing and each particle sees a single column of neighbours.
  bool h_follows_spacing = false;
};

// The largest principal spacing over the mean one, sqrt(lambda_max(B / det(B)^(1/D))), of a
// stretch B - I (ParticleSet::stretch): 1 for an isotropic deformation.
template <int D>
double spacing_factor(const Tensor<D>& stretch) {
  if constexpr (D == 1) {
    return 1.0;
  } else {
    const Tensor<D> B = Tensor<D>::Identity() + 0.5 * (stretch + stretch.transpose());
    Eigen::SelfAdjointEigenSolver<Tensor<D>> eig;
    eig.computeDirect(B, Eigen::EigenvaluesOnly);
    const double lambda_max = eig.eigenvalues()(D - 1);
    const double volume = D == 2 ? std::sqrt(B.determinant()) : std::cbrt(B.determinant());
    return std::sqrt(lambda_max / volume);
  }
}

// The smoothing length of a particle of mass m at density rho when h follows the density;
// `spacing` its spacing_factor under the spacing rule.
template <int D>
double smoothing_length(const SphParams& prm, double m, double rho, double spacing = 1.0) {
  const double v = m / rho;
  double h;
  if constexpr (D == 1) h = prm.h_eta * v;
  else if constexpr (D == 2) h = prm.h_eta * std::sqrt(v);
  else h = prm.h_eta * std::cbrt(v);
  return std::min(h * spacing, prm.h_max);
}

}  // namespace ignis::sph
