#include "src/scene/flyer_scene.hpp"

#include <cmath>

namespace ignis {

materials::HnsEos make_pellet_eos(const MaterialsConfig& m) {
  materials::HnsEos h = materials::hns4(m.form, m.low_density);
  if (m.low_density == materials::LowDensityCorrection::exponential)
    h.unreacted = materials::with_exponential_correction(materials::hns4_unreacted(m.form), m.mu_L);
  return h;
}

namespace {

// n particles of equal spacing filling [x0, x0 + length) with their centres half a spacing in.
void fill_slab(sph::ParticleSet<1>& p, std::size_t first, std::size_t n, double x0,
               double length, double rho, double e, double v, double h, int material) {
  const double dx = length / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = first + k;
    p.x[a][0] = x0 + (static_cast<double>(k) + 0.5) * dx;
    p.v[a][0] = v;
    p.rho[a] = rho;
    p.e[a] = e;
    p.m[a] = rho * dx;
    p.h[a] = h;
    p.material[a] = material;
  }
}

}  // namespace

FlyerScene make_flyer_scene(const RunConfig& c) {
  FlyerScene s;
  s.materials.flyer = materials::kapton(c.materials.form);
  s.materials.flyer.linear_expansion = c.materials.kapton_linear_expansion;
  s.materials.pellet = make_pellet_eos(c.materials);
  const auto& sc = c.scene;
  s.n_flyer = static_cast<std::size_t>(std::max(1.0, std::round(sc.thickness / sc.dx)));
  s.n_pellet = static_cast<std::size_t>(std::max(1.0, std::round(sc.pellet_length / sc.dx)));
  const double rho_p = s.materials.pellet.unreacted.rho0;
  s.pellet_e0 = sc.pellet_zero_pressure
                    ? materials::energy_at_pressure(s.materials.pellet.unreacted, rho_p, 0.0)
                    : 0.0;
  auto& p = s.particles;
  p.resize(s.n_flyer + s.n_pellet);
  p.n_real = p.size();
  const double h = sc.h_over_dx * sc.dx;
  fill_slab(p, 0, s.n_flyer, -sc.thickness, sc.thickness, s.materials.flyer.rho0, 0.0,
            sc.velocity, h, kKapton);
  fill_slab(p, s.n_flyer, s.n_pellet, 0.0, sc.pellet_length, rho_p, s.pellet_e0, 0.0, h, kHns);
  return s;
}

}  // namespace ignis
