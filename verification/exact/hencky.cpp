#include "verification/exact/hencky.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace verification {

namespace {

// y = (S, S', I) with I(rho) = int_0^rho s / S ds.
int hencky_rhs(double rho, const double y[], double dydrho[], void*) {
  const double S = y[0], Sp = y[1];
  dydrho[0] = Sp;
  dydrho[1] = -1.0 / (8.0 * S * S) - 3.0 * Sp / rho;
  dydrho[2] = rho / S;
  return GSL_SUCCESS;
}

struct Shot {
  double residual;  // S'(1) + (1 - nu) S(1)
  std::vector<double> rho, S, I;
};

Shot shoot(double s0, double nu, int samples) {
  // Regular start off the axis from the series S = s0 + S''(0) rho^2 / 2, S''(0) = -1/(32 s0^2).
  const double rho0 = 1e-6;
  const double s2 = -1.0 / (32.0 * s0 * s0);
  double y[3] = {s0 + 0.5 * s2 * rho0 * rho0, s2 * rho0, rho0 * rho0 / (2 * s0)};
  gsl_odeiv2_system sys = {hencky_rhs, nullptr, 3, nullptr};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-8, 1e-14, 1e-14);
  Shot shot;
  double rho = rho0;
  for (int i = 0; i <= samples; ++i) {
    const double target = std::max(rho0, double(i) / samples);
    if (target > rho) {
      const int status = gsl_odeiv2_driver_apply(d, &rho, target, y);
      if (status != GSL_SUCCESS || !(y[0] > 0)) {
        gsl_odeiv2_driver_free(d);
        shot.residual = std::nan("");
        return shot;
      }
    }
    shot.rho.push_back(i == 0 ? 0.0 : rho);
    shot.S.push_back(i == 0 ? s0 : y[0]);
    shot.I.push_back(i == 0 ? 0.0 : y[2]);
  }
  gsl_odeiv2_driver_free(d);
  shot.residual = y[1] + (1 - nu) * y[0];
  return shot;
}

struct Params {
  double nu;
};

double residual_fn(double s0, void* p) { return shoot(s0, static_cast<Params*>(p)->nu, 8).residual; }

}  // namespace

HenckySolution solve_hencky(double nu) {
  Params params{nu};
  gsl_function F{residual_fn, &params};
  // Bracket the root: the residual is positive for small s0 (strongly curved) and negative for
  // large s0; scan a geometric grid.
  double lo = 0.05, hi = lo;
  double flo = residual_fn(lo, &params), fhi = flo;
  for (hi = lo * 1.25; hi < 20; hi *= 1.25) {
    fhi = residual_fn(hi, &params);
    if (std::isfinite(flo) && std::isfinite(fhi) && flo * fhi < 0) break;
    lo = hi;
    flo = fhi;
  }
  if (!(flo * fhi < 0)) throw std::runtime_error("Hencky shooting: no bracket for S(0)");
  gsl_root_fsolver* solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(solver, &F, lo, hi);
  double s0 = 0;
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(solver);
    s0 = gsl_root_fsolver_root(solver);
    const double a = gsl_root_fsolver_x_lower(solver), b = gsl_root_fsolver_x_upper(solver);
    if (gsl_root_test_interval(a, b, 0, 1e-14) == GSL_SUCCESS) break;
  }
  gsl_root_fsolver_free(solver);
  const int samples = 2000;
  const Shot shot = shoot(s0, nu, samples);
  HenckySolution h;
  h.poisson_ratio = nu;
  h.s0 = s0;
  const double total = shot.I.back();
  h.coefficient = 0.5 * total;
  h.rho = shot.rho;
  h.stress = shot.S;
  for (double I : shot.I) h.shape.push_back(0.5 * (total - I));
  return h;
}

double HenckySolution::centre_deflection(double a, double p, double E, double t) const {
  return coefficient * a * std::cbrt(p * a / (E * t));
}

double HenckySolution::deflection(double r, double a, double p, double E, double t) const {
  const double x = std::clamp(r / a, 0.0, 1.0);
  auto it = std::lower_bound(rho.begin(), rho.end(), x);
  std::size_t j = std::clamp<std::size_t>(it - rho.begin(), 1, rho.size() - 1);
  const double f = (x - rho[j - 1]) / (rho[j] - rho[j - 1]);
  return ((1 - f) * shape[j - 1] + f * shape[j]) * a * std::cbrt(p * a / (E * t));
}

}  // namespace verification
