// Exact Riemann solver; see riemann.hpp. Notation follows Toro ch. 4 (f_K, A_K, B_K).
#include "src/verification/riemann.hpp"

#include <cmath>
#include <initializer_list>
#include <stdexcept>

namespace ignis::verification {

namespace {

double sound_speed(const GasState& s, double gamma) { return std::sqrt(gamma * s.P / s.rho); }

struct PressureBranch {
  double f, df;
};

// Toro's f_K(p) and f_K'(p): the velocity change across the K wave for star pressure p,
// a shock (Rankine-Hugoniot) above p_K and an isentropic rarefaction below it.
PressureBranch pressure_branch(double p, const GasState& s, double a, double gamma) {
  if (p > s.P) {
    const double A = 2.0 / ((gamma + 1.0) * s.rho);
    const double B = (gamma - 1.0) / (gamma + 1.0) * s.P;
    const double q = std::sqrt(A / (p + B));
    return {(p - s.P) * q, q * (1.0 - 0.5 * (p - s.P) / (p + B))};
  }
  const double z = (gamma - 1.0) / (2.0 * gamma);
  const double ratio = p / s.P;
  return {2.0 * a / (gamma - 1.0) * (std::pow(ratio, z) - 1.0),
          std::pow(ratio, -(gamma + 1.0) / (2.0 * gamma)) / (s.rho * a)};
}

void check(const RiemannProblem& rp) {
  // Written as !(x > 0) so that NaN inputs are rejected too.
  if (!(rp.gamma > 1.0)) throw std::invalid_argument("Riemann problem: gamma must exceed 1");
  for (const GasState* s : {&rp.left, &rp.right}) {
    if (!(s->rho > 0.0) || !(s->P > 0.0) || !std::isfinite(s->u) || !std::isfinite(s->rho) ||
        !std::isfinite(s->P))
      throw std::invalid_argument("Riemann problem: rho and P must be positive and finite");
  }
}

}  // namespace

StarState star_state(const RiemannProblem& rp) {
  check(rp);
  const double g = rp.gamma;
  const GasState& L = rp.left;
  const GasState& R = rp.right;
  const double aL = sound_speed(L, g), aR = sound_speed(R, g);
  const double du = R.u - L.u;

  // Two rarefactions reaching zero pressure is exactly this condition; the star region
  // would then be vacuum, which the two-wave pressure function cannot represent.
  const double no_vacuum = aL + aR - 0.5 * (g - 1.0) * du;
  if (!(no_vacuum > 0.0)) throw std::invalid_argument("Riemann problem: the data generate vacuum");

  // Two-rarefaction guess: exact when both waves are rarefactions and, unlike the
  // linearised guesses, positive whenever there is no vacuum.
  const double z = (g - 1.0) / (2.0 * g);
  double p = std::pow(no_vacuum / (aL / std::pow(L.P, z) + aR / std::pow(R.P, z)), 1.0 / z);

  // f is increasing and concave, so Newton from below never overshoots p*; from above it
  // lands below p* (possibly below zero, hence the halving) and then converges monotonically.
  // Convergence is quadratic, so the step that meets 1e-12 leaves p at round-off.
  for (int it = 0; it < 200; ++it) {
    const PressureBranch fl = pressure_branch(p, L, aL, g);
    const PressureBranch fr = pressure_branch(p, R, aR, g);
    double next = p - (fl.f + fr.f + du) / (fl.df + fr.df);
    if (!(next > 0.0)) next = 0.5 * p;
    const bool converged = std::abs(next - p) <= 1e-12 * 0.5 * (next + p);
    p = next;
    if (converged) {
      const double fL = pressure_branch(p, L, aL, g).f;
      const double fR = pressure_branch(p, R, aR, g).f;
      return {p, 0.5 * (L.u + R.u) + 0.5 * (fR - fL)};
    }
  }
  throw std::runtime_error("Riemann problem: Newton iteration on p* did not converge");
}

GasState sample(const RiemannProblem& rp, double xi) {
  const StarState star = star_state(rp);
  const double g = rp.gamma;
  const double g6 = (g - 1.0) / (g + 1.0);

  // Work in a frame where the sampled wave is the left one: mirroring x -> -x swaps the
  // sides and negates every velocity, so one code path serves both waves.
  const bool left_side = xi <= star.u;
  const double sign = left_side ? 1.0 : -1.0;
  const GasState K0 = left_side ? rp.left : rp.right;
  const GasState K{K0.rho, sign * K0.u, K0.P};
  const double s = sign * xi;
  const double ustar = sign * star.u;
  const double aK = sound_speed(K, g);
  const double ratio = star.P / K.P;

  GasState out;
  if (star.P > K.P) {
    const double shock =
        K.u - aK * std::sqrt((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g));
    if (s <= shock)
      out = K;
    else
      out = {K.rho * (ratio + g6) / (g6 * ratio + 1.0), ustar, star.P};
  } else {
    const double head = K.u - aK;
    const double tail = ustar - aK * std::pow(ratio, (g - 1.0) / (2.0 * g));
    if (s <= head) {
      out = K;
    } else if (s >= tail) {
      out = {K.rho * std::pow(ratio, 1.0 / g), ustar, star.P};
    } else {
      // Inside the fan the left-facing characteristic through the origin has u - c = s,
      // and the right-facing Riemann invariant u + 2c/(g-1) carries over from K.
      const double c = 2.0 / (g + 1.0) * (aK + 0.5 * (g - 1.0) * (K.u - s));
      const double cr = c / aK;
      out = {K.rho * std::pow(cr, 2.0 / (g - 1.0)),
             2.0 / (g + 1.0) * (aK + 0.5 * (g - 1.0) * K.u + s),
             K.P * std::pow(cr, 2.0 * g / (g - 1.0))};
    }
  }
  out.u *= sign;
  return out;
}

}  // namespace ignis::verification
