// Strength of Kapton HN: von Mises plasticity with isotropic power-law hardening fitted to
// DuPont's published tensile data (report: "a parametric strength model where the assumed
// tensile stress-strain curve is given by Fig. 1 of Dupont (2021)").
//
// Source: DuPont, "DuPont(TM) Kapton(R) Summary of Properties", EI-10142 (2021), Table 1 and
// Fig. 1 (Kapton HN, 25 um film, 23 C, ASTM D-882): tensile modulus 2.5 GPa, Poisson's ratio
// 0.34, yield point at 3 % 69 MPa, stress to produce 5 % elongation 90 MPa, ultimate tensile
// strength 231 MPa at the ultimate elongation 72 %.
//
// Engineering, not true, stress and strain (a choice; docs/strength.md gives the reasons):
// the published curve is engineering, the report says it uses that curve, and the fit and
// the cap Y_max = 231 MPa are taken from it as published. Converting to true values
// (sigma (1 + eps), ln(1 + eps)) would raise the first two stresses by 3 % and 5 % but the
// ultimate by 72 %, to 0.397 GPa, on an assumed (unmeasured) area reduction. Everything
// here, data, fit and cap, is engineering; fit_hardening accepts converted data unchanged.
//
// The curve is quasi-static (ASTM D-882, strain rate ~1e-2 /s) and tensile; the strength of
// Kapton in the shock regime (compressive, 10 GPa, strain rates many orders of magnitude
// higher) is not measured by it. The report uses it anyway; at 10 GPa shock pressures a
// flow stress of 0.05-0.23 GPa is a minor correction.
//
// Units: stresses and moduli in GPa, strains dimensionless.
#pragma once

#include <array>

namespace ignis::materials {

// One point of a uniaxial tensile curve: engineering strain and engineering stress (GPa).
struct TensilePoint {
  double strain = 0;
  double stress = 0;
};

// DuPont (2021), EI-10142, Table 1, Kapton HN 25 um at 23 C.
struct KaptonTensileData {
  double E = 2.5;    // tensile modulus, GPa (370,000 psi)
  double nu = 0.34;  // Poisson's ratio
  // Strictly increasing in strain, stress and plastic strain; the last is the ultimate.
  std::array<TensilePoint, 3> points{{
      {0.03, 0.069},  // yield point at 3 %: 69 MPa (10,000 psi)
      {0.05, 0.090},  // stress to produce 5 % elongation: 90 MPa (13,000 psi)
      {0.72, 0.231},  // ultimate elongation 72 %, ultimate tensile strength 231 MPa (33,500 psi)
  }};
};

// Flow stress Y(eps_p) = Y0 + B eps_p^n (GPa), eps_p the equivalent plastic strain.
struct Hardening {
  double Y0 = 0;  // initial yield stress, GPa
  double B = 0;   // hardening coefficient, GPa
  double n = 1;   // hardening exponent, 0 < n
};

struct KaptonStrength {
  double G = 0;  // shear modulus, GPa
  Hardening hardening;
  double Y_max = 0;  // cap of the flow stress: the ultimate strength, GPa
};

// Plastic strain of a point of a uniaxial curve: eps - sigma / E.
double plastic_strain(double strain, double stress, double E);

// G = E / (2 (1 + nu)); throws std::invalid_argument unless E > 0 and -1 < nu < 0.5.
double shear_modulus(double E, double nu);

// Y0, B, n of the power law through the three points (eps_p_i, sigma_i), with
// eps_p_i = plastic_strain(strain_i, stress_i, E). n is the root of
//   (e2^n - e1^n) / (e3^n - e1^n) = (s2 - s1) / (s3 - s1),
// found by bisection on a strictly monotone function of n in (0, 50]; then
// B = (s3 - s1) / (e3^n - e1^n), Y0 = s1 - B e1^n. Throws std::invalid_argument, naming
// the point, for data that no such law with n > 0, B > 0 fits: non-finite values, E <= 0,
// stress <= 0, strain at or below stress / E (no plastic strain), stress or plastic strain
// not increasing from one point to the next, or a middle point outside the reachable range.
Hardening fit_hardening(const KaptonTensileData& data);

// The fit to the default KaptonTensileData, G from its E and nu, Y_max its ultimate stress.
KaptonStrength kapton_strength();

// min(Y0 + B eps_p^n, Y_max): the flow curve is not measured beyond the last point, and it
// is capped there. eps_p < 0 (round-off) is taken as 0; NaN propagates.
double flow_stress(const Hardening& h, double Y_max, double eps_p);

}  // namespace ignis::materials
