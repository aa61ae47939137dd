// Equations of state of the report (section 2.4, Appendix A) as pure functions of state.
//
// Every component is written P = G(rho) + K(rho) e, with e the specific internal energy
// (kJ/g = mm^2/us^2), rho in g/cm^3 and P in GPa. The two energy forms differ only in K:
//   literal  (report, Eqs. 2.37, 2.41): K = gamma0 rho (Mie-Grueneisen), omega mu rho (JWL);
//   standard (fitted form of the data): K = gamma0 rho0,                 omega rho.
// The products' chemical energy sits in G (omega mu E0), so e is the same variable in the
// unreacted and reacted components and goes negative in expanded products.
#pragma once

namespace ignis::materials {

enum class EnergyForm { standard, literal };

// One component at one density: P = G + K e, with the density derivatives needed for c^2.
struct EosTerms {
  double G = 0, dG_drho = 0;
  double K = 0, dK_drho = 0;
};

struct PressureSound {
  double P = 0;
  double c2 = 0;  // sound speed squared; negative where the EOS has no real sound speed
};

// Eq. 2.37 (Lemons & Lund 1999; Tarver & Chidester 2014 parameters for Kapton).
// The (1 - s eta)^-2 fit of the Hugoniot means nothing in tension; with `linear_expansion`
// (the usual hydrocode practice) the cold term is rho0 C0^2 (rho/rho0 - 1) for eta < 0,
// which keeps c^2 > 0 far into tension, where Eq. 2.37 turns over (c^2 < 0 near eta = -0.6
// once heated: the rear-surface particle of a 25 um flyer reaches it at low dissipation).
struct MieGruneisen {
  double rho0 = 1.414, C0 = 2.737, gamma0 = 0.76, s = 1.41;
  EnergyForm form = EnergyForm::standard;
  bool linear_expansion = true;
};

enum class LowDensityCorrection { none, power, exponential };

// Eq. 2.38/2.39, with the low-density correction of Appendix A.2 below mu_L:
//   power       (A.16, k = 1): G_L = G(mu_L) (mu_L/mu)^k, mu_L the root of Q (A.20);
//   exponential (A.25-A.27):   G_L = A_L exp(R_L mu), mu_L chosen (default 0.85).
struct Jwl {
  double rho0 = 1.6, A = 0, B = 0, R1 = 1, R2 = 1, omega = 0, E0 = 0;
  EnergyForm form = EnergyForm::standard;
  LowDensityCorrection correction = LowDensityCorrection::none;
  double k = 1.0;       // exponent of the power correction
  double mu_L = 0.0;    // where the correction starts (0: no correction)
  double A_L = 0.0, R_L = 0.0;  // constants of the exponential correction (A.26, A.27)
};

// The ideal (gamma-law) gas, P = (gamma - 1) rho e, for the verification problems (Sod,
// Sedov) whose exact solutions are known.
struct IdealGas {
  double gamma = 1.4;
};

// Table 2.1 and section 2.4 parameters.
MieGruneisen kapton(EnergyForm form);
Jwl hns4_unreacted(EnergyForm form);
Jwl hns4_reacted(EnergyForm form);

// The uncorrected JWL G(mu) (Eq. 2.39) and dG/dmu (Eq. A.6).
double jwl_G(const Jwl& j, double mu);
double jwl_dG_dmu(const Jwl& j, double mu);

// Q(mu_L) of Eq. A.20; its root by Newton-Raphson from mu_guess (throws if it fails).
double jwl_Q(const Jwl& j, double mu_L);
double solve_mu_L(const Jwl& j, double mu_guess = 0.85);

// Returns j with the chosen low-density correction set up (mu_L solved for `power`,
// A_L and R_L derived for `exponential` at the given mu_L).
Jwl with_power_correction(Jwl j, double k = 1.0);
Jwl with_exponential_correction(Jwl j, double mu_L = 0.85);

EosTerms terms(const IdealGas& g, double rho);
EosTerms terms(const MieGruneisen& m, double rho);
EosTerms terms(const Jwl& j, double rho);

// Pressure and c^2 of a single component.
PressureSound state(const IdealGas& g, double rho, double e);
PressureSound state(const MieGruneisen& m, double rho, double e);
PressureSound state(const Jwl& j, double rho, double e);

// Mixture of unreacted and reacted HNS at burn fraction F in pressure equilibrium at one
// density (Eqs. 2.42-2.47): e = (1-F) e_u + F e_r with both components at the same P.
// c^2 is dP/drho along de = P/rho^2 drho at fixed F, derived for P = G + K e (not Eq. 2.50).
struct HnsEos {
  Jwl unreacted;
  Jwl reacted;
};
HnsEos hns4(EnergyForm form, LowDensityCorrection correction);
PressureSound mixture_state(const HnsEos& h, double rho, double e, double F);
double mixture_pressure(const HnsEos& h, double rho, double e, double F);

// Both components' terms at one density: the burn integrator changes only F at fixed rho
// and e, so it evaluates these (the exponentials) once per particle and step.
struct MixtureTerms {
  EosTerms unreacted, reacted;
};
MixtureTerms mixture_terms(const HnsEos& h, double rho);
double mixture_pressure(const MixtureTerms& t, double e, double F);

// The specific energy at which a material at rest at rho has P = P_target.
double energy_at_pressure(const MieGruneisen& m, double rho, double P_target);
double energy_at_pressure(const Jwl& j, double rho, double P_target);

}  // namespace ignis::materials
