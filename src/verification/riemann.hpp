// The exact solution of the Riemann problem for the 1D Euler equations of an ideal
// (gamma-law) gas, after Toro, "Riemann Solvers and Numerical Methods for Fluid
// Dynamics", ch. 4. A reference for shock-tube tests, not a flux for a scheme.
#pragma once

namespace ignis::verification {

struct GasState {
  double rho, u, P;
};

// Initial discontinuity at x0, t = 0: `left` for x < x0, `right` for x > x0.
struct RiemannProblem {
  GasState left, right;
  double gamma;
};

// Pressure and velocity of the star region between the two nonlinear waves.
struct StarState {
  double P, u;
};

// Newton iteration on Toro's pressure function, converged to 1e-12 relative in P.
// Throws std::invalid_argument for non-positive rho or P, gamma <= 1, or data that would
// generate vacuum (2 (aL + aR) / (gamma - 1) <= uR - uL), which this solver leaves out.
StarState star_state(const RiemannProblem&);

// The self-similar solution at xi = (x - x0) / t. At xi = u* exactly (the contact) it
// returns the left star state. Throws as star_state does.
GasState sample(const RiemannProblem&, double xi);

}  // namespace ignis::verification
