#pragma once
// Folded-tube deployments shared by the cases `zfold_tube` and `curvefold_tube` (issue #5): runs a
// gas-driven scene through `inflate run`'s driver, checks every written state for intersecting
// triangle pairs (exact CGAL test), then inflates the reference (unfolded) tube under the final
// gauge pressure to steady state — the "inflated reference" the deployed tube must match in
// length and volume — and draws the snapshots and the chamber pressures.

#include "verification/case.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace verification::deployment {

struct Outcome {
  bool complete = false;          // the deployment ran to its end time (not diverged)
  std::string status;             // driver status: finished, steady, diverged
  double time_reached = 0;        // [s]
  double wall_seconds = 0;        // deployment run
  double energy_balance_error_rel = 0;
  double min_gap_over_thickness = 1;  // smallest contact gap / h* over every step (1: no contact)
  int states = 0;                 // written states checked for intersections
  long intersecting_pairs = 0;    // summed over the states
  int states_with_intersections = 0;
  double length = 0;              // deployed end-to-end length: |centroid(end_rim) - centroid(start_rim)| [m]
  double length_reference = 0;    // the same on the inflated reference [m]
  double volume = 0;              // deployed enclosed volume (outer surface) [m^3]
  double volume_reference = 0;    // inflated reference [m^3]
  double reference_pressure = 0;  // gauge pressure of the reference inflation [Pa]
  std::vector<double> fold_angles_deg;  // included angle at each interior ring, final state [deg]
  std::vector<double> final_gauge_pressures;  // per compartment [Pa]
};

// scene: the deployment scene (JSON, a tube with a gas section); rings_z: reference axial
// positions [m] of the fold lines (interior rings) at which the included angle is measured.
// Writes ctx.out_dir/deployment (the run), ctx.out_dir/reference_inflated, snapshots.png and
// pressures.png; records the figures in r.
Outcome run(const CaseContext& ctx, const nlohmann::json& scene, const std::vector<double>& rings_z, CaseResult& r);

// The criteria of issue #5 on an outcome, plus the numbers in r.data.
void judge(const Outcome& o, CaseResult& r);

}  // namespace verification::deployment
