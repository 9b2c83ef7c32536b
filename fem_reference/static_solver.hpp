#pragma once
// Static Newton solver of the FE reference for pressurised equilibrium (issue #6):
//   R(x) = F_int(x) + F_p(x) = 0 on the free dofs,  K = -dR/dx = K_int + K_p
// with the consistent StVK / tension-field tangent (MembraneFE::element_tangents, Eq FE-4) and the
// follower-pressure tangent (PressureLoad, Eq FE-6), assembled into a deal.II SparseMatrix and
// solved with SparseDirectUMFPACK (K_p is not symmetric). Globalisation: backtracking line search
// on |R| and adaptive load stepping (the increment halves after a failed step, doubles after a
// success). Public header without deal.II (pimpl).
//
// Flat start. A flat membrane under pressure has K = 0 out of plane at zero displacement (no
// stress, no out-of-plane stiffness): Newton cannot start there. prestressed_start() solves the
// linear membrane problem of an isotropic tension N0: (g_a . g_b) V N0/t blocks, i.e. the
// geometric stiffness of S = (N0/t) I, against the pressure load at the reference, which gives a
// smooth dome of the right scale when N0 ~ (E t p^2 L^2)^{1/3} (the membrane scaling, L the radius
// of a disc of the loaded area). Newton then iterates on the full nonlinear problem; the
// prestress exists only in the starting guess (papers/fem_reference.md §4).

#include "fem_reference/membrane_fe.hpp"
#include "fem_reference/pressure_load.hpp"

#include <memory>
#include <string>
#include <vector>

namespace fem_reference {

struct NewtonOptions {
  double tolerance = 1e-10;  // converged when |R| <= tolerance |F_p| (free dofs) [-]
  int max_iterations = 40;   // per load step
  int max_load_steps = 60;   // accepted + rejected load steps
  int max_line_search = 30;  // halvings of the Newton step
  // Tension field: fraction of the elastic D added to the tangent of wrinkled and slack elements
  // (MembraneFE::element_tangents); 0 = the exact tangent. The residual is not changed.
  double slack_tangent_fraction = 0;
};

struct NewtonReport {
  bool converged = false;
  int load_steps = 0;                   // attempted load steps
  int iterations = 0;                   // Newton iterations (linear solves) in total
  double residual = 0;                  // final |R| / |F_p|
  double wall_time = 0;                 // [s]
  std::vector<double> residual_history; // |R| / |F_p| before each iteration of the last load step
  std::string message;
};

class StaticSolver {
 public:
  // model, load: referenced, must outlive the solver.
  StaticSolver(const MembraneFE& model, const PressureLoad& load);
  ~StaticSolver();
  StaticSolver(const StaticSolver&) = delete;
  StaticSolver& operator=(const StaticSolver&) = delete;

  void fix_dof(int node, int component);  // zero displacement increment on that dof

  // Newton with line search and load stepping for gauge pressure p [Pa]; x: #nodes*3 [m], the
  // start in, the equilibrium out (the last converged state if not converged).
  NewtonReport solve(double p_gauge, std::vector<double>& x, const NewtonOptions& options = {});

  // Start for a flat (or stress-free) membrane: X + w with (K_sigma0) w = F_p(X), K_sigma0 the
  // geometric stiffness of the isotropic tension N0 [N/m]; N0 <= 0 picks (E t p^2 L^2)^{1/3}.
  std::vector<double> prestressed_start(double p_gauge, const std::vector<double>& X, double N0 = 0) const;

  // |R| / |F_p| on the free dofs at x.
  double relative_residual(double p_gauge, const std::vector<double>& x) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fem_reference
