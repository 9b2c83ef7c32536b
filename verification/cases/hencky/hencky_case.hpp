#pragma once
// Shared by the `hencky` and `timestep_stability` cases: one spring-mass run of the Hencky disc.

#include "apps/scene.hpp"
#include "verification/case.hpp"

#include <string>
#include <vector>

namespace verification {

struct HenckyLevel {
  double edge_length = 0;
  int nodes = 0, triangles = 0;
  long steps = 0;
  double wall_time = 0;
  std::string status;
  double centre_deflection = 0;         // [m]
  std::vector<double> radius, deflection;  // per node [m]
};

HenckyLevel run_hencky_level(const CaseContext& ctx, const inflate_app::Scene& base, double edge_length,
                             const std::string& subdir, bool vtu);

}  // namespace verification
