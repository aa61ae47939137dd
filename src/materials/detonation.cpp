// Chapman-Jouguet state of the products; see detonation.hpp.
//
// With v = 1/rho and S(v) = (P_H(v) - P0)/(v0 - v) = rho0^2 D^2 along the Hugoniot,
// dS/dv = (dP_H/dv + S)/(v0 - v). So D is stationary exactly where the Hugoniot's slope
// equals the Rayleigh line's, -S, and the sign of g = dP_H/dv + S is the sign of dD/dv.
// g is computed analytically for P = G + K e, so the minimum of D is the root of a smooth
// function with a sign change, found by bisection: robust, and to any tolerance (a golden
// section on D itself stops near sqrt(eps) relative in rho, where D is flat).
#include "src/materials/detonation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "src/materials/hugoniot.hpp"

namespace ignis::materials {

namespace {

struct Shock {
  const Jwl& products;
  double rho0, e0, P0;

  ShockState at(double rho) const {
    const PressureFn P = [this](double r, double e) { return state(products, r, e).P; };
    return hugoniot_at_density(P, rho0, e0, P0, rho);
  }

  // Differentiating P = G + K e along e = e0 + (P + P0)(v0 - v)/2:
  //   dP_H/dv (1 - K (v0 - v)/2) = -rho^2 (G' + K' e) - K (P + P0)/2   (' = d/drho).
  double slope_mismatch(double rho) const {
    const ShockState s = at(rho);
    const EosTerms t = terms(products, rho);
    const double dv = 1.0 / rho0 - 1.0 / rho;
    const double dP_dv = (-rho * rho * (t.dG_drho + t.dK_drho * s.e) - 0.5 * t.K * (s.P + P0)) /
                         (1.0 - 0.5 * t.K * dv);
    return dP_dv + (s.P - P0) / dv;
  }
};

// Bracket the CJ point in eta = 1 - rho0/rho: g > 0 next to rho0 (D -> infinity there, the
// products' P at rho0 being far above P0) and g < 0 past the minimum. The scan stops at the
// first density the EOS or the Hugoniot rejects (the compression limit, eta ~ 0.6-0.8).
struct Bracket {
  double lo, hi;
};

Bracket bracket_cj(const Shock& shock) {
  constexpr double step = 0.005;
  double lo = 0.0;
  for (double eta = step; eta < 1.0; eta += step) {
    double g;
    try {
      g = shock.slope_mismatch(shock.rho0 / (1.0 - eta));
    } catch (const std::domain_error&) {
      break;
    }
    if (!std::isfinite(g)) break;
    if (g <= 0.0) return {lo, eta};
    lo = eta;
  }
  throw std::runtime_error(
      "chapman_jouguet: no minimum of D on the products' Hugoniot from rho0 = " +
      std::to_string(shock.rho0) + " g/cm^3 up to eta = " + std::to_string(lo));
}

}  // namespace

CjState chapman_jouguet(const Jwl& products, double rho0, double e0, double P0) {
  const Shock shock{products, rho0, e0, P0};
  Bracket b = bracket_cj(shock);
  // drho/rho = deta/(1 - eta): an eta interval below 1e-11 (1 - eta) gives rho to 1e-11.
  // b.lo = 0 (rho0 itself) is never evaluated: the midpoint always lies inside.
  while (b.hi - b.lo > 1e-11 * (1.0 - b.hi)) {
    const double mid = 0.5 * (b.lo + b.hi);
    (shock.slope_mismatch(rho0 / (1.0 - mid)) > 0.0 ? b.lo : b.hi) = mid;
  }
  const ShockState s = shock.at(rho0 / (1.0 - 0.5 * (b.lo + b.hi)));
  const PressureSound ps = state(products, s.rho, s.e);
  return {s.rho, s.P, s.e, s.up, s.Us, std::sqrt(ps.c2)};
}

CjState chapman_jouguet(const HnsEos& h, double e0) {
  const double rho0 = h.unreacted.rho0;
  return chapman_jouguet(h.reacted, rho0, e0, mixture_pressure(h, rho0, e0, 0.0));
}

}  // namespace ignis::materials
