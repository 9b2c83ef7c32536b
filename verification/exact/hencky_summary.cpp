#include "verification/exact/hencky_summary.hpp"

#include "verification/exact/hencky.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>

namespace verification {

void annotate_hencky(nlohmann::json& summary, const inflate_app::Model& model, bool quiet) {
  const auto& sc = model.scene;
  bool rim_fixed = false;
  for (const auto& f : sc.fixed) rim_fixed = rim_fixed || (f.group == "rim" && f.components[2]);
  if (sc.mesh.shape != "disc" || !rim_fixed || sc.pressure.size() != 1 || sc.pressure[0].gauge == 0 ||
      !model.membrane.parts.empty())
    return;
  const auto& m = model.membrane.material;
  const double p = sc.pressure[0].gauge;
  HenckySolution exact;
  try {
    exact = solve_hencky(m.poisson_ratio);
  } catch (const std::exception& e) {
    // The shooting finds no Hencky solution for some valid materials (nu = -0.9): the run stands,
    // the comparison is marked unavailable with the reason.
    summary["hencky_centre_deflection"] = nullptr;
    summary["hencky_unavailable"] = e.what();
    if (!quiet) std::cerr << "[inflate run] Hencky's exact solution is unavailable: " << e.what() << "\n";
    return;
  }
  const double w = exact.centre_deflection(sc.mesh.radius, p, m.youngs_modulus, m.thickness);
  const double got = summary.value("displacement_centre_z", 0.0);
  summary["hencky_centre_deflection"] = w;
  summary["hencky_coefficient"] = exact.coefficient;
  summary["centre_deflection_relative_error"] = std::abs(got - w) / w;
  if (!quiet)
    std::cerr << std::setprecision(6) << "[inflate run] centre deflection " << got << " m; Hencky's exact solution " << w
              << " m (relative error " << std::abs(got - w) / w << ")\n";
}

}  // namespace verification
