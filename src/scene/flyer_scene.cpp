#include "src/scene/flyer_scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "particles/lattice.hpp"

namespace ignis {

namespace {

struct Fill {
  double rho, e, v, h;
  int material;
};

// Places particles, or this rank's share of them (SceneShare); ids are places.
template <int D>
struct Placer {
  sph::ParticleSet<D>& p;
  SceneShare share;
  std::uint64_t placed = 0;
};

template <int D>
void add_particle(Placer<D>& to, const sph::Vec<D>& x, double mass, const Fill& f) {
  const std::uint64_t place = to.placed++;
  if (!to.share.keeps(place)) return;
  auto& p = to.p;
  const std::size_t a = p.size();
  p.resize(a + 1);
  p.id[a] = place;
  p.x[a] = x;
  p.v[a] = sph::Vec<D>::Zero();
  p.v[a][0] = f.v;
  p.rho[a] = f.rho;
  p.e[a] = f.e;
  p.m[a] = mass;
  p.h[a] = f.h;
  p.material[a] = f.material;
}

// A box [lo, hi) filled with a lattice of about spacing dx, each particle carrying the mass
// of its lattice cell.
template <int D>
std::size_t fill_box(Placer<D>& p, const sph::Vec<D>& lo, const sph::Vec<D>& hi,
                     double dx, const Fill& f) {
  std::size_t sites = 0;
  sph::for_each_site<D>(lo, hi, dx, [&](const sph::Vec<D>& x, double volume) {
    add_particle(p, x, f.rho * volume, f);
    ++sites;
  });
  return sites;
}

// A 2D flyer curved about a centre behind it: a circular shell of thickness d whose
// mid-surface (radius R) has the flat flyer's width W as its arc length, so thickness and mass
// are the flat flyer's; the front apex touches the pellet at the origin. Particles sit on a
// polar lattice (layers dx apart, arc spacing about dx), each with the mass of its polar cell.
std::size_t fill_curved_flyer(Placer<2>& p, double d, double W, double R, double dx,
                              bool half, const Fill& f) {
  const double centre = -(R + 0.5 * d);
  const double theta_max = 0.5 * W / R;
  const double theta_lo = half ? 0.0 : -theta_max;
  const long layers = std::max(1L, std::lround(d / dx));
  const double dr = d / static_cast<double>(layers);
  std::size_t count = 0;
  for (long i = 0; i < layers; ++i) {
    const double r = R - 0.5 * d + (static_cast<double>(i) + 0.5) * dr;
    const double span = theta_max - theta_lo;
    const long n_theta = std::max(1L, std::lround(r * span / dx));
    const double dtheta = span / static_cast<double>(n_theta);
    for (long j = 0; j < n_theta; ++j) {
      const double theta = theta_lo + (static_cast<double>(j) + 0.5) * dtheta;
      add_particle(p, sph::Vec<2>(centre + r * std::cos(theta), r * std::sin(theta)),
                   f.rho * r * dr * dtheta, f);
      ++count;
    }
  }
  return count;
}

// The transverse extent [lo, hi) of a body `width` across, per the domain's symmetry.
template <int D>
void transverse_extent(const FlyerSceneConfig& sc, double width, sph::Vec<D>& lo, sph::Vec<D>& hi) {
  for (int k = 1; k < D; ++k) {
    const bool mirrored = (k == 1 && sc.symmetry != Symmetry::full) ||
                          (k == 2 && sc.symmetry == Symmetry::quarter);
    lo[k] = sc.periodic ? 0.0 : mirrored ? 0.0 : -0.5 * width;
    hi[k] = sc.periodic ? width : mirrored ? 0.5 * width : 0.5 * width;
  }
}

template <int D>
sph::Boundaries<D> make_boundaries(const FlyerSceneConfig& sc) {
  sph::Boundaries<D> bc;
  if constexpr (D > 1) {
    if (sc.periodic) {
      for (int k = 1; k < D; ++k) bc.periodic.push_back({k, 0.0, sc.pellet_width});
    } else {
      if (sc.symmetry != Symmetry::full) bc.mirror_axes.push_back(1);
      if (sc.symmetry == Symmetry::quarter) bc.mirror_axes.push_back(2);
    }
  }
  return bc;
}

}  // namespace

MaterialTable flyer_scene_materials(const RunConfig& c) {
  MaterialTable t;
  t.add(kapton_material(c.materials, c.scene.flyer_strength, c.scene.flyer_spall));
  t.add(explosive_material(c.scene.pellet_material, c.materials,
                           c.reaction.F0max_explicit || c.scene.pellet_material == "hns4"
                               ? std::optional<double>(c.reaction.F0max)
                               : std::nullopt));
  return t;
}

template <int D>
Scene<D> make_flyer_scene(const RunConfig& c, const SceneShare& share) {
  Scene<D> s;
  s.materials = flyer_scene_materials(c);
  const Material& flyer_mat = s.materials[kFlyerMaterial];
  const Material& pellet_mat = s.materials[kPelletMaterial];
  const auto& sc = c.scene;
  const double rho_p = pellet_mat.rho0();
  const double pellet_e0 = sc.pellet_zero_pressure ? pellet_mat.zero_pressure_energy() : 0.0;
  const double h = sc.h_over_dx * sc.dx;
  auto& p = s.particles;
  Placer<D> place{p, share};
  const Fill flyer{flyer_mat.rho0(), 0.0, sc.velocity, h, kFlyerMaterial};
  const Fill pellet{rho_p, pellet_e0, 0.0, h, kPelletMaterial};
  std::size_t n_flyer = 0;
  sph::Vec<D> lo, hi;
  lo[0] = -sc.thickness;
  hi[0] = 0.0;
  transverse_extent<D>(sc, sc.width, lo, hi);
  if constexpr (D == 2) {
    if (sc.radius > 0)
      n_flyer = fill_curved_flyer(place, sc.thickness, sc.width, sc.radius, sc.dx,
                                  sc.symmetry == Symmetry::half, flyer);
  }
  if (n_flyer == 0) n_flyer = fill_box<D>(place, lo, hi, sc.dx, flyer);
  lo[0] = 0.0;
  hi[0] = sc.pellet_length;
  transverse_extent<D>(sc, sc.pellet_width, lo, hi);
  const std::size_t n_pellet = fill_box<D>(place, lo, hi, sc.dx, pellet);
  p.n_real = p.size();
  p.next_id = place.placed;
  s.whole = share.ranks == 1;
  s.boundaries = make_boundaries<D>(sc);
  if (s.materials.any_failure()) p.failed.assign(p.size(), 0);
  if (s.materials.any_strength()) p.enable_strength();
  s.spacing = sc.dx;
  s.gauge_material = kPelletMaterial;
  s.reactive_material = kPelletMaterial;
  s.bodies = {{"flyer", n_flyer}, {"pellet", n_pellet}};
  s.facts.push_back(fmt::format("pellet {} at rest: e0 = {:.6g} kJ/g ({})", pellet_mat.name,
                                pellet_e0, sc.pellet_zero_pressure ? "P = 0" : "e = 0"));
  return s;
}

double flyer_scene_particles(const RunConfig& c) {
  auto count = [&c]<int D>() {
    const auto& sc = c.scene;
    sph::Vec<D> lo, hi;
    lo[0] = -sc.thickness;
    hi[0] = 0.0;
    transverse_extent<D>(sc, sc.width, lo, hi);
    // A curved flyer's polar lattice has the flat flyer's thickness and arc length.
    const double flyer = sph::lattice_count<D>(lo, hi, sc.dx);
    lo[0] = 0.0;
    hi[0] = sc.pellet_length;
    transverse_extent<D>(sc, sc.pellet_width, lo, hi);
    return flyer + sph::lattice_count<D>(lo, hi, sc.dx);
  };
  switch (c.scene.dimension) {
    case 1: return count.template operator()<1>();
    case 2: return count.template operator()<2>();
    default: return count.template operator()<3>();
  }
}

template Scene<1> make_flyer_scene<1>(const RunConfig&, const SceneShare&);
template Scene<2> make_flyer_scene<2>(const RunConfig&, const SceneShare&);
template Scene<3> make_flyer_scene<3>(const RunConfig&, const SceneShare&);

}  // namespace ignis
