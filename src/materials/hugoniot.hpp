// Shock (Rankine-Hugoniot) states of the EOS of eos.hpp, independent of any discretisation.
#pragma once
#include <functional>

namespace ignis::materials {

// A material's pressure as a function of (rho, e).
using PressureFn = std::function<double(double rho, double e)>;

struct ShockState {
  double rho = 0, e = 0, P = 0;
  double up = 0;  // particle velocity jump across the shock (mm/us)
  double Us = 0;  // shock speed relative to the unshocked material (mm/us)
};

// The state on the principal Hugoniot of (rho0, e0, P0) at compressed density rho:
// e - e0 = (P + P0)/2 (1/rho0 - 1/rho), solved for P with P(rho, e) (Newton on P).
ShockState hugoniot_at_density(const PressureFn& P, double rho0, double e0, double P0,
                               double rho);

// The state on that Hugoniot with particle-velocity jump up (root in rho).
ShockState hugoniot_at_up(const PressureFn& P, double rho0, double e0, double P0, double up);

// Symmetric-planar impact of a flyer moving at v_flyer onto a target at rest: the common
// interface pressure and velocity where P_target(u) = P_flyer(v_flyer - u).
struct ImpactState {
  ShockState flyer;   // shock state in the flyer (up = v_flyer - u_interface)
  ShockState target;  // shock state in the target (up = u_interface)
  double u_interface = 0;
};
ImpactState impedance_match(const PressureFn& P_flyer, double rho0_flyer, double e0_flyer,
                            const PressureFn& P_target, double rho0_target, double e0_target,
                            double v_flyer);

}  // namespace ignis::materials
