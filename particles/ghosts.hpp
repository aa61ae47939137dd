// Boundary conditions through ghost particles: symmetry planes (mirror images in the planes
// x_k = 0) and periodic directions (images one period away). Both make ghosts of the real
// particles near a boundary; an image near two boundaries is imaged again, so corners of a
// quarter domain and of a periodic strip with a symmetry plane are covered.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "particles/particle_set.hpp"

namespace ignis::sph {

template <int D>
struct Boundaries {
  // Axes with a symmetry plane at x_k = 0 (the real particles lie at x_k >= 0).
  std::vector<int> mirror_axes;
  struct Periodic {
    int axis;
    double lo, hi;  // the period is hi - lo; real particles lie in [lo, hi)
  };
  std::vector<Periodic> periodic;
  bool empty() const { return mirror_axes.empty() && periodic.empty(); }
};

// Particle a replaced by its own image through g (every field by its ghost rule).
template <int D>
void reflect(ParticleSet<D>& p, std::size_t a, const GhostImage<D>& g) {
  for_each_field(p, [&](const auto& f, auto& v) {
    if (!v.empty()) v[a] = imaged<D>(v[a], f.ghost, g);
  });
}

// Returns real particles that crossed a boundary in the last step: one that left a periodic
// strip comes in from the other side; one that crossed a symmetry plane becomes its own
// mirror image, its position, velocity, rates and deviator reflected with it (a particle
// left on the far side would approach its own ghost, which sits at twice its distance from
// the plane). The pair forces stored for the next step's energy closure keep the old side
// for that one step: an energy error of one particle-step per crossing, which is rare (the
// ghost's pressure pushes particles off the plane).
template <int D>
void apply_boundaries(ParticleSet<D>& p, Rates<D>& r, const Boundaries<D>& bc) {
  for (int k : bc.mirror_axes) {
    GhostImage<D> mirror;
    mirror.flip[k] = -1;
    for (std::size_t a = 0; a < p.n_real; ++a) {
      if (p.x[a][k] >= 0) continue;
      reflect(p, a, mirror);
      r.dv[a][k] = -r.dv[a][k];
      r.dx[a][k] = -r.dx[a][k];
      if (!r.dS.empty()) r.dS[a] = imaged<D>(r.dS[a], GhostRule::tensor, mirror);
    }
  }
  for (const auto& per : bc.periodic) {
    const double L = per.hi - per.lo;
    for (std::size_t a = 0; a < p.n_real; ++a) {
      double& x = p.x[a][per.axis];
      if (x < per.lo) x += L;
      else if (x >= per.hi) x -= L;
    }
  }
}

// Copies the current state of the sources (real and halo particles) into their images. An
// image of a halo particle comes after it, so one pass in order renews both.
template <int D>
void refresh_ghosts(ParticleSet<D>& p) {
  const std::size_t n = p.n_ghost();
#pragma omp parallel for schedule(static)
  for (std::size_t k = p.n_halo; k < n; ++k) p.copy_ghost(p.n_real + k, p.origin[k], p.image[k]);
}

// Replaces the images of p by those of its sources (real and halo particles) within `reach`
// of a boundary; the halo stays.
template <int D>
void make_ghosts(ParticleSet<D>& p, const Boundaries<D>& bc, double reach) {
  p.drop_images();
  if (bc.empty()) return;
  for (const auto& per : bc.periodic)
    if (2.0 * reach > per.hi - per.lo)
      throw std::runtime_error("periodic direction " + std::to_string(per.axis) + " is " +
                               std::to_string(per.hi - per.lo) + " wide, less than twice the "
                               "kernel reach " + std::to_string(reach) +
                               ": its ghosts would need second images");
  struct Candidate {
    std::uint32_t origin;
    GhostImage<D> image;
  };
  std::vector<Candidate> ghosts;
  std::vector<GhostImage<D>> images;
  auto near_a_boundary = [&](const Vec<D>& x) {
    for (int k : bc.mirror_axes)
      if (x[k] < reach) return true;
    for (const auto& per : bc.periodic)
      if (x[per.axis] < per.lo + reach || x[per.axis] >= per.hi - reach) return true;
    return false;
  };
  for (std::uint32_t a = 0; a < p.n_sources(); ++a) {
    if (!near_a_boundary(p.x[a])) continue;  // most particles: no image at all
    images.assign(1, GhostImage<D>{});  // the identity: the particle itself
    auto position = [&](const GhostImage<D>& g) { return Vec<D>(g.flip.cwiseProduct(p.x[a]) + g.shift); };
    for (int k : bc.mirror_axes) {
      const std::size_t n = images.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (position(images[i])[k] >= reach) continue;
        GhostImage<D> g = images[i];
        g.flip[k] = -g.flip[k];
        g.shift[k] = -g.shift[k];
        images.push_back(g);
      }
    }
    for (const auto& per : bc.periodic) {
      const std::size_t n = images.size();
      const double L = per.hi - per.lo;
      for (std::size_t i = 0; i < n; ++i) {
        const double xk = position(images[i])[per.axis];
        GhostImage<D> g = images[i];
        if (xk < per.lo + reach) g.shift[per.axis] += L;
        else if (xk >= per.hi - reach) g.shift[per.axis] -= L;
        else continue;
        images.push_back(g);
      }
    }
    for (std::size_t i = 1; i < images.size(); ++i) ghosts.push_back({a, images[i]});
  }
  const std::size_t first = p.n_halo;
  p.resize_storage(p.n_sources() + ghosts.size());
  p.origin.resize(first + ghosts.size());
  p.image.resize(first + ghosts.size());
  for (std::size_t k = 0; k < ghosts.size(); ++k) {
    p.origin[first + k] = ghosts[k].origin;
    p.image[first + k] = ghosts[k].image;
  }
  refresh_ghosts(p);
}

// A vector field u of the real particles seen at particle b (real or ghost): the velocity a
// ghost would have if its origin moved with u.
template <int D>
Vec<D> seen_at(const std::vector<Vec<D>>& u, std::size_t b, std::size_t n_real,
               const std::vector<std::uint32_t>& origin, const std::vector<GhostImage<D>>& image) {
  if (b < n_real) return u[b];
  const std::size_t k = b - n_real;
  return image[k].flip.cwiseProduct(u[origin[k]]);
}

}  // namespace ignis::sph
