// The registry of verification cases (ids are fixed: others call them by name).
#include "verification/case.hpp"

namespace verification {

CaseResult hencky_case(const CaseContext&);
CaseResult capped_cylinder_case(const CaseContext&);
CaseResult timestep_stability_case(const CaseContext&);

const std::vector<CaseInfo>& all_cases() {
  static const std::vector<CaseInfo> cases = {
      {"hencky", "clamped disc under pressure vs Hencky's exact solution (mesh convergence)", hencky_case},
      {"capped_cylinder", "closed cylinder under pressure vs p r / t and p r / 2t", capped_cylinder_case},
      {"timestep_stability", "time-step sweep on the Hencky disc vs the stable bound", timestep_stability_case},
  };
  return cases;
}

}  // namespace verification
