#pragma once
// The scene's hinges (drives.hinges, papers/physics.md §4) for every solver: one mechanics::HingeDrive per
// fold line and the gas compartment whose gauge pressure drives it (-1: only measured).

#include "apps/model.hpp"
#include "mechanics/hinge_drive.hpp"

#include <ostream>
#include <vector>

namespace inflate_app {

class GasCoupling;

struct HingeSet {
  std::vector<mechanics::HingeDrive> drives;
  std::vector<int> compartment;
  bool empty() const { return drives.empty(); }
  // Per step (extra forces): driven hinges add their couple M(theta, p_downstream) to f, measured
  // ones update their axis and angle. gas may be null when no hinge is driven.
  void add_forces(const double* x, const GasCoupling* gas, double* f);
  // history.csv: ",fold_angle_deg_k,hinge_moment_k" per hinge; the values at x (angle [deg], the
  // moment of the last add_forces [N m]).
  void write_header(std::ostream& out) const;
  void write_columns(std::ostream& out, const double* x) const;
  // Checkpoint: each drive's axis and last angle and moment.
  template <class A>
  void state(A& a) {
    a.section("hinges");
    std::uint64_t n = drives.size();
    a.io(n);
    if (n != drives.size()) a.fail(std::to_string(n) + " hinges where the scene has " + std::to_string(drives.size()));
    for (auto& d : drives) d.state(a);
  }
};

// Built on the model's tube, oriented at positions x0 (#nodes*3 [m]); node_masses (#nodes [kg], with
// the point masses: a rigid tip fitting turns with its link) weight the couple of hinges with
// "couple": "links". The moment law takes E and t of the part the fold line's ring lies in.
HingeSet build_hinges(const Model& model, const double* x0, const std::vector<double>& node_masses);

}  // namespace inflate_app
