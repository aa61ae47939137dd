// Binds the scene's materials to the particles: P and c from (rho, e) for every particle.
#pragma once
#include <cmath>
#include <stdexcept>
#include <string>

#include "particles/particle_set.hpp"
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

  template <int D>
  void derive(sph::ParticleSet<D>& p) const {
    for (std::size_t a = 0; a < p.size(); ++a) {
      materials::PressureSound s;
      try {
        const double F = p.F.empty() ? 0.0 : p.F[a];
        s = p.material[a] == kKapton ? materials::state(flyer, p.rho[a], p.e[a])
                                     : materials::mixture_state(pellet, p.rho[a], p.e[a], F);
      } catch (const std::exception& e) {  // a density outside the EOS's domain
        throw UnphysicalState(a, e.what());
      }
      if (!(s.c2 >= 0.0) || !std::isfinite(s.P))
        throw UnphysicalState(a, std::isfinite(s.P) ? "imaginary sound speed (c^2 < 0)"
                                                    : "pressure is not a number");
      p.P[a] = s.P;
      p.c[a] = std::sqrt(s.c2);
    }
  }
};

}  // namespace ignis
