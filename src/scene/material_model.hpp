// Binds the scene's materials to the particles: P and c from (rho, e) for every particle.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "particles/particle_set.hpp"
#include "particles/strength.hpp"
#include "src/materials/eos.hpp"

namespace ignis {

enum MaterialId : int { kKapton = 0, kHns = 1 };

// A particle whose state the EOS cannot take (NaN, or c^2 < 0): the run stops on it.
struct UnphysicalState : std::runtime_error {
  std::size_t particle;
  UnphysicalState(std::size_t i, const std::string& what) : std::runtime_error(what), particle(i) {}
};

struct MaterialModel {
  materials::MieGruneisen flyer;
  materials::HnsEos pellet;
  // Per material; inactive (G = 0) or absent: no strength.
  std::vector<sph::StrengthParams> strength;
  // The flyer's spall strength (GPa). Kapton torn in tension beyond it (P < -spall) has
  // failed for good: from then on it carries no tension (P >= 0) and no shear, and its
  // fragments fly apart, meeting again only in compression.
  double flyer_spall = std::numeric_limits<double>::infinity();

  // The flyer's P and c^2; marks `failed` when the tension exceeds the spall strength. A
  // failed particle in tension is at P = 0, where c^2 = dG/drho + e dK/drho (the cold
  // curve's stiffness, positive in tension on the linear branch).
  materials::PressureSound flyer_state(double rho, double e, std::uint8_t* failed) const {
    materials::PressureSound s = materials::state(flyer, rho, e);
    if (!failed) return s;
    if (s.P < -flyer_spall) *failed = 1;
    if (!*failed || s.P >= 0) return s;
    const materials::EosTerms t = materials::terms(flyer, rho);
    s.P = 0;
    s.c2 = t.dG_drho + e * t.dK_drho;
    return s;
  }

  // P and c of the real particles (ghosts copy theirs). A material with strength carries
  // elastic waves at sqrt(c^2 + 4G/(3 rho)): that speed enters the time step and the
  // viscosity's signal speed. A particle marked in `same` keeps its P and c: the last step
  // left its state bit for bit as it was (rest_region.hpp), and so did the burn if F = 0
  // (the burn changes only the F and P of particles it ignites).
  template <int D>
  void derive(sph::ParticleSet<D>& p, const std::uint8_t* same = nullptr) const {
    const std::size_t n = p.n_real;
    std::size_t bad = n;
    std::string why;
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t a = 0; a < n; ++a) {
      if (same && same[a] && (p.F.empty() || p.F[a] == 0.0)) continue;
      materials::PressureSound s;
      try {
        const double F = p.F.empty() ? 0.0 : p.F[a];
        s = p.material[a] == kKapton ? flyer_state(p.rho[a], p.e[a], p.failed.empty() ? nullptr : &p.failed[a])
                                     : materials::mixture_state(pellet, p.rho[a], p.e[a], F);
      } catch (const std::exception& e) {  // a density outside the EOS's domain
        record_failure(bad, why, a, e.what());
        continue;
      }
      if (!(s.c2 >= 0.0) || !std::isfinite(s.P)) {
        record_failure(bad, why, a, std::isfinite(s.P) ? "imaginary sound speed (c^2 < 0)"
                                                       : "pressure is not a number");
        continue;
      }
      const auto m = static_cast<std::size_t>(p.material[a]);
      const double shear = m < strength.size() ? strength[m].G : 0.0;
      p.P[a] = s.P;
      p.c[a] = std::sqrt(s.c2 + 4.0 * shear / (3.0 * p.rho[a]));
    }
    if (bad < n) throw UnphysicalState(bad, why);
  }

 private:
  // The failing particle of lowest index is reported, whatever the threads' order.
  static void record_failure(std::size_t& bad, std::string& why, std::size_t a, const char* what) {
#pragma omp critical(ignis_derive_failure)
    if (a < bad) {
      bad = a;
      why = what;
    }
  }
};

}  // namespace ignis
