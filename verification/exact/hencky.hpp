#pragma once
// Hencky's solution for a clamped circular membrane under uniform pressure (Foeppl-von Karman
// membrane theory; derivation in papers/derivations.md §2). With rho = r/a and
// N_r = (E t p^2 a^2)^{1/3} S(rho), equilibrium and compatibility give
//   S^2 (S'' + 3 S'/rho) = -1/8,  S'(0) = 0,  S'(1) + (1 - nu) S(1) = 0   (u(a) = 0),
// and the deflection w(rho) = a (p a/(E t))^{1/3} (1/2) int_rho^1 s/S(s) ds.
// The coefficient is computed by shooting on S(0) (GSL rk8pd + Brent), never typed in.

#include <vector>

namespace verification {

struct HenckySolution {
  double poisson_ratio = 0;
  double s0 = 0;             // S(0): centre stress coefficient N_r(0) / (E t p^2 a^2)^{1/3}
  double coefficient = 0;    // w0 / (a (p a / (E t))^{1/3})
  std::vector<double> rho;   // profile abscissae r/a in [0, 1]
  std::vector<double> shape; // w(rho) / (a (p a/(E t))^{1/3})
  std::vector<double> stress;// S(rho)
  // Centre deflection [m] for radius a [m], gauge pressure p [Pa], E [Pa], t [m].
  double centre_deflection(double a, double p, double E, double t) const;
  // Deflection at r [m] (linear interpolation in the profile table).
  double deflection(double r, double a, double p, double E, double t) const;
};

// Solves to ~1e-12 relative; throws std::runtime_error if the shooting fails.
HenckySolution solve_hencky(double poisson_ratio);

}  // namespace verification
