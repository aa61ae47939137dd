// Shock states on the principal Hugoniot and planar impedance matching; see hugoniot.hpp.
//
// Errors: std::domain_error where no shock state exists for the given input (a density at
// or below rho0, a density the EOS rejects, a pressure that does not rise above P0);
// std::runtime_error where a solver finds no root or no bracket.
#include "src/materials/hugoniot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ignis::materials {

namespace {

// Brent's method on a bracket [a, b] with f(a), f(b) of opposite signs, to the interval
// 2 eps |x| + tol/2. Bracketing keeps it safe for any continuous f; the interpolation
// steps make it converge in a handful of evaluations for the smooth functions here.
template <class Fn>
double brent(Fn&& f, double a, double b, double fa, double fb, double tol) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 300; ++it) {
    if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2.0 * eps * std::abs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0.0) return b;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {  // secant
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {  // inverse quadratic interpolation
        const double qq = fa / fc, r = fb / fc;
        p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * xm * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : std::copysign(tol1, xm);
    fb = f(b);
  }
  throw std::runtime_error("Brent root finder did not converge in 300 iterations");
}

// Pressure behind a shock of strength up; up = 0 is the material at rest.
double shocked_pressure(const PressureFn& P, double rho0, double e0, double P0, double up) {
  return up == 0.0 ? P0 : hugoniot_at_up(P, rho0, e0, P0, up).P;
}

}  // namespace

ShockState hugoniot_at_density(const PressureFn& P, double rho0, double e0, double P0,
                               double rho) {
  if (!(rho > rho0))
    throw std::domain_error("hugoniot_at_density: density " + std::to_string(rho) +
                            " g/cm^3 is not above rho0 = " + std::to_string(rho0));
  const double dv = 1.0 / rho0 - 1.0 / rho;
  const auto energy = [&](double p) { return e0 + 0.5 * (p + P0) * dv; };
  const auto residual = [&](double p) { return P(rho, energy(p)) - p; };

  // Secant on P: exact after one step for P linear in e (all EOS of eos.hpp), and
  // superlinear for any smooth P(rho, e). Started from P0 and one fixed-point step.
  double x0 = P0, f0 = residual(x0);
  double x1 = x0 + f0, f1 = residual(x1);
  // Relative to the pressures in play, with a floor far below any pressure of interest.
  const auto tolerance = [&](double x) {
    return 1e-14 * std::max(std::abs(x), std::abs(P0)) + 1e-300;
  };
  bool converged = f1 == 0.0 || std::abs(f0) <= tolerance(x1);
  for (int it = 0; it < 100 && !converged; ++it) {
    if (f1 == f0 || !std::isfinite(f1))
      throw std::domain_error("hugoniot_at_density: no Hugoniot pressure at density " +
                              std::to_string(rho) + " g/cm^3 (beyond the compression limit?)");
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = residual(x1);
    converged = f1 == 0.0 || std::abs(x1 - x0) <= tolerance(x1);
  }
  if (!converged)
    throw std::runtime_error("hugoniot_at_density: secant on P did not converge at density " +
                             std::to_string(rho) + " g/cm^3");
  if (!std::isfinite(x1) || !(x1 > P0))
    throw std::domain_error("hugoniot_at_density: pressure does not rise above P0 at density " +
                            std::to_string(rho) + " g/cm^3");

  ShockState s;
  s.rho = rho;
  s.P = x1;
  s.e = energy(x1);
  s.up = std::sqrt((x1 - P0) * dv);
  s.Us = std::sqrt((x1 - P0) / dv) / rho0;
  return s;
}

ShockState hugoniot_at_up(const PressureFn& P, double rho0, double e0, double P0, double up) {
  if (!(up > 0.0))
    throw std::domain_error("hugoniot_at_up: a shock needs up > 0 (got " + std::to_string(up) +
                            ")");
  // Search in eta = 1 - rho0/rho in (0, 1), which maps all compressions onto a finite
  // interval. A trial density that the EOS rejects (domain_error, or a non-finite result)
  // shortens the step: the valid compressions form an interval starting at eta = 0.
  const auto at_eta = [&](double eta) {
    return hugoniot_at_density(P, rho0, e0, P0, rho0 / (1.0 - eta));
  };
  double lo = 0.0, g_lo = -up, hi = 0.0, g_hi = 0.0;
  double frac = 0.1;  // trial eta = lo + frac (1 - lo)
  bool bracketed = false;
  while (!bracketed) {
    if (frac < 1e-15)
      throw std::runtime_error("hugoniot_at_up: no Hugoniot state with up = " +
                               std::to_string(up) + " mm/us before the EOS fails near rho = " +
                               std::to_string(rho0 / (1.0 - lo)) + " g/cm^3");
    const double trial = lo + frac * (1.0 - lo);
    double g;
    try {
      g = at_eta(trial).up - up;
    } catch (const std::domain_error&) {
      frac *= 0.25;
      continue;
    }
    if (!std::isfinite(g)) {
      frac *= 0.25;
    } else if (g < 0.0) {
      lo = trial;
      g_lo = g;
      frac = std::min(0.5, 2.0 * frac);
    } else {
      hi = trial;
      g_hi = g;
      bracketed = true;
    }
  }
  const double eta =
      brent([&](double x) { return at_eta(x).up - up; }, lo, hi, g_lo, g_hi, 0.0);
  return at_eta(eta);
}

ImpactState impedance_match(const PressureFn& P_flyer, double rho0_flyer, double e0_flyer,
                            const PressureFn& P_target, double rho0_target, double e0_target,
                            double v_flyer) {
  if (!(v_flyer > 0.0))
    throw std::domain_error("impedance_match: flyer velocity must be positive (got " +
                            std::to_string(v_flyer) + ")");
  const double P0f = P_flyer(rho0_flyer, e0_flyer);
  const double P0t = P_target(rho0_target, e0_target);
  const auto target_P = [&](double u) {
    return shocked_pressure(P_target, rho0_target, e0_target, P0t, u);
  };
  const auto flyer_P = [&](double up) {
    return shocked_pressure(P_flyer, rho0_flyer, e0_flyer, P0f, up);
  };
  const auto mismatch = [&](double u) { return target_P(u) - flyer_P(v_flyer - u); };

  const double g0 = mismatch(0.0), gv = mismatch(v_flyer);
  if (!(g0 < 0.0 && gv > 0.0))
    throw std::runtime_error(
        "impedance_match: no interface velocity in (0, " + std::to_string(v_flyer) +
        ") mm/us with equal pressures: P_target(0) - P_flyer(v) = " + std::to_string(g0) +
        " GPa, P_target(v) - P_flyer(0) = " + std::to_string(gv) + " GPa");
  const double u = brent(mismatch, 0.0, v_flyer, g0, gv, 0.0);

  ImpactState s;
  s.u_interface = u;
  s.target = hugoniot_at_up(P_target, rho0_target, e0_target, P0t, u);
  s.flyer = hugoniot_at_up(P_flyer, rho0_flyer, e0_flyer, P0f, v_flyer - u);
  return s;
}

}  // namespace ignis::materials
