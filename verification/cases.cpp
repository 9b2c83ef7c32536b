// The registry of verification cases (ids are fixed: others call them by name).
#include "verification/case.hpp"

namespace verification {

CaseResult hencky_case(const CaseContext&);
CaseResult capped_cylinder_case(const CaseContext&);
CaseResult timestep_stability_case(const CaseContext&);
CaseResult gas_blowdown_case(const CaseContext&);
CaseResult fold_volumes_case(const CaseContext&);
CaseResult contact_sheet_drop_case(const CaseContext&);
CaseResult contact_momentum_case(const CaseContext&);
CaseResult contact_no_intersection_case(const CaseContext&);
CaseResult contact_stability_map_case(const CaseContext&);
CaseResult fold_isometry_case(const CaseContext&);
CaseResult fold_no_intersection_case(const CaseContext&);
CaseResult fold_antenna_envelope_case(const CaseContext&);
CaseResult gas_filling_case(const CaseContext&);
CaseResult gas_conservation_case(const CaseContext&);
CaseResult gas_orders_case(const CaseContext&);
CaseResult gas_integrators_agree_case(const CaseContext&);
CaseResult gas_cost_accuracy_case(const CaseContext&);
CaseResult gas_stiff_case(const CaseContext&);
CaseResult gas_two_chamber_case(const CaseContext&);
CaseResult zfold_tube_case(const CaseContext&);
CaseResult curvefold_tube_case(const CaseContext&);
CaseResult one_fold_tube_case(const CaseContext&);
CaseResult hinge_law_case(const CaseContext&);
CaseResult cantilever_springmass_case(const CaseContext&);
CaseResult cantilever_fem_case(const CaseContext&);
CaseResult fem_cst_equivalence_case(const CaseContext&);
CaseResult fem_hencky_case(const CaseContext&);
CaseResult speed_accuracy_hencky_case(const CaseContext&);
CaseResult fem_capped_cylinder_case(const CaseContext&);
CaseResult fem_vs_springmass_tube_case(const CaseContext&);
CaseResult fem_mpi_case(const CaseContext&);

const std::vector<CaseInfo>& all_cases() {
  static const std::vector<CaseInfo> cases = {
      {"hencky", "clamped disc under pressure vs Hencky's exact solution (mesh convergence)", hencky_case},
      {"capped_cylinder", "closed cylinder under pressure vs p r / t and p r / 2t", capped_cylinder_case},
      {"timestep_stability", "time-step sweep on the Hencky disc vs the stable bound", timestep_stability_case},
      {"fold_volumes", "reference compartment volumes (tube, torus, lens) converge at 2nd order", fold_volumes_case},
      {"fold_isometry", "fold maps isometric outside fold zones, circumference kept (Eq 34-35); torus strain reported", fold_isometry_case},
      {"fold_no_intersection", "folded meshes: 0 intersecting pairs, non-adjacent distance >= h*", fold_no_intersection_case},
      {"fold_antenna_envelope", "stowed antenna inside the paper's cylinder r = 2 m, h = 2.6 m", fold_antenna_envelope_case},
      {"contact_sheet_drop", "sheet dropped on a fixed sheet: rests at h*, undamped energy, no intersection", contact_sheet_drop_case},
      {"contact_momentum", "two sheets thrown at each other: linear momentum conserved to round-off", contact_momentum_case},
      {"contact_no_intersection", "contact scenes: 0 intersecting triangle pairs in every written state", contact_no_intersection_case},
      {"contact_stability_map", "penalty stiffness x time step: stable below 0.25 m/dt^2, boundary above", contact_stability_map_case},
      {"gas_blowdown", "choked blow-down of a rigid tank vs the closed form", gas_blowdown_case},
      {"gas_filling", "adiabatic filling of an evacuated tank: T -> k T_s", gas_filling_case},
      {"gas_conservation", "closed network conserves mass and energy (every integrator)", gas_conservation_case},
      {"gas_orders", "observed order of the fixed-step explicit methods", gas_orders_case},
      {"gas_integrators_agree", "all integrators agree on the two-chamber case", gas_integrators_agree_case},
      {"gas_cost_accuracy", "error vs RHS evaluations and wall time, per integrator", gas_cost_accuracy_case},
      {"gas_stiff", "stiff chain: explicit methods vs BDF", gas_stiff_case},
      {"gas_two_chamber", "paper Fig 12 set-up: opening at 0.9 s, 35 kPa (calibrated inlet)", gas_two_chamber_case},
      {"zfold_tube", "4-link Z-folded tube inflated to straight: length, volume, no intersection", zfold_tube_case},
      {"curvefold_tube", "8-chamber curve-folded tube (Fig 14) deploys chamber by chamber: length, volume, no intersection", curvefold_tube_case},
      {"one_fold_tube", "paper Fig 12-13: opening at 0.9 s, 35 kPa, fold angle 40 -> 180 deg (pressure-driven spring-mass)", one_fold_tube_case},
      {"hinge_law", "exact wrinkling-cantilever curve Y*(T) (Eq 25-29) vs the fitted and the paper's Eq 30", hinge_law_case},
      {"cantilever_springmass", "pressurised wrinkling tube cantilever (spring-mass, tension field) vs the exact Y*(T)", cantilever_springmass_case},
      {"cantilever_fem", "the same wrinkling tube cantilever with the FE reference (explicit, tension field) vs the exact Y*(T)", cantilever_fem_case},
      {"fem_cst_equivalence", "FE membrane forces = spring-mass forces on the same meshes (Green, tension field, linear CST)", fem_cst_equivalence_case},
      {"fem_hencky", "FE static and explicit vs Hencky's exact solution and vs spring-mass (convergence)", fem_hencky_case},
      {"speed_accuracy_hencky", "error vs wall time: spring-mass explicit, FE explicit, FE static", speed_accuracy_hencky_case},
      {"fem_capped_cylinder", "FE static (Newton) closed cylinder under pressure vs p r / t and p r / 2t", fem_capped_cylinder_case},
      {"fem_vs_springmass_tube", "folded tube inflated with contact by both solvers: shapes node by node, volumes", fem_vs_springmass_tube_case},
      {"fem_mpi", "FE explicit solver on 2 MPI ranks (fully distributed triangulation) = the serial run to 1e-10", fem_mpi_case},
  };
  return cases;
}

}  // namespace verification
