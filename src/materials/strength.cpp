// Kapton strength: power-law hardening through three published tensile points; see
// strength.hpp and docs/strength.md.
//
// The fit. With e_i the plastic strains and s_i the stresses of the three points, any
// Y0 + B e^n through points 1 and 3 has B = (s3 - s1) / (e3^n - e1^n) and Y0 = s1 - B e1^n;
// it passes through point 2 when
//   g(n) = (e2^n - e1^n) / (e3^n - e1^n) = expm1(n a) / expm1(n b) = r,
// a = ln(e2/e1), b = ln(e3/e1), r = (s2 - s1) / (s3 - s1), 0 < a < b, 0 < r < 1.
// g falls strictly from a/b (n -> 0+) to 0 (n -> infinity), so there is exactly one root
// n > 0 when g(n_max) < r < a/b, and bisection finds it to round-off whatever the data.
// g depends on the plastic strains only through their ratios, and is evaluated in log
// form so that large n cannot overflow.
//
// Engineering stress and strain throughout (strength.hpp, docs/strength.md): the points
// go in as published, and the plastic strain is eps - sigma/E of the engineering values.
#include "src/materials/strength.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ignis::materials {

namespace {

constexpr double kMaxExponent = 50.0;

std::string describe(int i, const TensilePoint& p) {
  std::ostringstream s;
  s.precision(6);
  s << "point " << i + 1 << " (strain " << p.strain << ", stress " << p.stress << " GPa)";
  return s.str();
}

[[noreturn]] void reject(const std::string& what) {
  throw std::invalid_argument("fit_hardening: " + what);
}

// ln(expm1(x)) for x > 0, without overflow for large x.
double log_expm1(double x) { return x > 30.0 ? x + std::log1p(-std::exp(-x)) : std::log(std::expm1(x)); }

// ln g(n), g(n) = expm1(n a) / expm1(n b), n > 0.
double log_g(double n, double a, double b) { return log_expm1(n * a) - log_expm1(n * b); }

}  // namespace

double plastic_strain(double strain, double stress, double E) { return strain - stress / E; }

double shear_modulus(double E, double nu) {
  if (!(E > 0.0) || !std::isfinite(E))
    throw std::invalid_argument("shear_modulus: E must be positive and finite (got " + std::to_string(E) + ")");
  if (!(nu > -1.0 && nu < 0.5))
    throw std::invalid_argument("shear_modulus: Poisson's ratio must lie in (-1, 0.5) (got " + std::to_string(nu) +
                                ")");
  return E / (2.0 * (1.0 + nu));
}

Hardening fit_hardening(const KaptonTensileData& data) {
  if (!(data.E > 0.0) || !std::isfinite(data.E))
    reject("tensile modulus E must be positive and finite (got " + std::to_string(data.E) + " GPa)");
  const auto& p = data.points;
  double e[3], s[3];
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p[i].strain) || !std::isfinite(p[i].stress)) reject(describe(i, p[i]) + " is not finite");
    if (!(p[i].stress > 0.0)) reject(describe(i, p[i]) + ": stress must be positive");
    e[i] = plastic_strain(p[i].strain, p[i].stress, data.E);
    s[i] = p[i].stress;
    if (!(e[i] > 0.0)) {
      std::ostringstream m;
      m.precision(6);
      m << describe(i, p[i]) << ": strain is not above stress / E = " << p[i].stress / data.E
        << ", so the point has no plastic strain";
      reject(m.str());
    }
  }
  for (int i = 1; i < 3; ++i) {
    if (!(s[i] > s[i - 1]))
      reject(describe(i, p[i]) + ": stress does not increase from " + describe(i - 1, p[i - 1]));
    if (!(e[i] > e[i - 1]))
      reject(describe(i, p[i]) + ": plastic strain does not increase from " + describe(i - 1, p[i - 1]) +
             " (the curve between them is at least as steep as E)");
  }

  const double a = std::log(e[1] / e[0]);
  const double b = std::log(e[2] / e[0]);
  const double r = (s[1] - s[0]) / (s[2] - s[0]);
  const double log_r = std::log(r);
  if (!(r < a / b))
    reject(describe(1, p[1]) + " lies at or above every curve Y0 + B eps_p^n with n > 0 through " +
           describe(0, p[0]) + " and " + describe(2, p[2]) + " (the data need n <= 0)");
  if (!(log_g(kMaxExponent, a, b) < log_r))
    reject(describe(1, p[1]) + " lies so far below the chord of " + describe(0, p[0]) + " and " +
           describe(2, p[2]) + " that the hardening exponent would exceed " + std::to_string(kMaxExponent));

  // g(lo) > r >= g(hi) throughout; g(0+) = a/b > r.
  double lo = 0.0, hi = kMaxExponent;
  for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (log_g(mid, a, b) > log_r)
      lo = mid;
    else
      hi = mid;
  }
  Hardening h;
  h.n = 0.5 * (lo + hi);
  const double e1n = std::pow(e[0], h.n);
  h.B = (s[2] - s[0]) / (e1n * std::expm1(h.n * b));  // e3^n - e1^n = e1^n expm1(n b)
  h.Y0 = s[0] - h.B * e1n;
  return h;
}

KaptonStrength kapton_strength() {
  const KaptonTensileData data;
  KaptonStrength k;
  k.G = shear_modulus(data.E, data.nu);
  k.hardening = fit_hardening(data);
  k.Y_max = data.points.back().stress;
  return k;
}

double flow_stress(const Hardening& h, double Y_max, double eps_p) {
  const double ep = eps_p < 0.0 ? 0.0 : eps_p;  // NaN stays NaN
  const double Y = h.Y0 + h.B * std::pow(ep, h.n);
  return Y > Y_max ? Y_max : Y;  // NaN stays NaN
}

}  // namespace ignis::materials
