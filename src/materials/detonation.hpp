// The Chapman-Jouguet state of the HNS-IV products, independent of any discretisation.
#pragma once

#include "src/materials/eos.hpp"

namespace ignis::materials {

// A steady detonation into explosive at rest (rho0, e0, P0): the products' state behind it
// and the detonation speed. Units: g/cm^3, GPa, kJ/g, mm/us.
struct CjState {
  double rho = 0, P = 0, e = 0;
  double u = 0;  // particle velocity behind the front (lab frame, explosive at rest)
  double D = 0;  // detonation speed
  double c = 0;  // products' sound speed at the CJ state
};

// Along the products' Hugoniot from (rho0, e0, P0), e - e0 = (P + P0)/2 (1/rho0 - 1/rho)
// with P = P_products(rho, e), the speed of a steady front to density rho is
// D(rho) = (1/rho0) sqrt((P - P0)/(1/rho0 - 1/rho)); the CJ state is its minimum, where the
// Rayleigh line touches the Hugoniot. rho is found to 1e-10 relative. e0 is the same
// variable in both components (the chemical energy is in the products' G), so e0 and P0
// are the unreacted state's. Throws std::runtime_error if no minimum is bracketed.
CjState chapman_jouguet(const Jwl& products, double rho0, double e0, double P0);

// The same for the mixture EOS: products h.reacted, rho0 = h.unreacted.rho0 and
// P0 = the unreacted pressure at (rho0, e0).
CjState chapman_jouguet(const HnsEos& h, double e0);

}  // namespace ignis::materials
