#pragma once
// Verification cases: data plus a criterion (README "Verification cases"). Each case writes
// DIR/<id>/result.json {"case", "passed", "criteria": [{name, value, limit, passed}], "figures"}.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace verification {

struct CaseContext {
  std::string id;
  std::string out_dir;     // DIR/<id>, created by the runner
  std::string case_dir;    // verification/cases/<id> (scenes, README)
  bool full = false;       // full resolution (inflate verify --full) instead of CI resolution
  bool quiet = false;
  // One part of a case that runs in parts (inflate verify CASE --part NAME; the ctest entries
  // verify_<id>_<part> of cases/<id>/ctest_parts.txt): run and judge that part only. Empty: the
  // whole case, reusing the parts already finished by this build (finished_run).
  std::string part;
  // Data folder of another case (cases may share scenes).
  std::string source_case_dir(const std::string& other) const;
};

struct Criterion {
  std::string name;
  double value = 0;
  double limit = 0;
  bool upper = true;  // passed if value <= limit (upper) or value >= limit (lower)
  bool passed = false;
};

struct CaseResult {
  std::string id;
  std::vector<Criterion> criteria;
  std::vector<std::string> figures;
  nlohmann::json data = nlohmann::json::object();  // measured numbers (tables) for the report
  bool passed() const;
  // value <= limit
  void at_most(const std::string& name, double value, double limit);
  // value >= limit
  void at_least(const std::string& name, double value, double limit);
};

using CaseFunction = CaseResult (*)(const CaseContext&);

struct CaseInfo {
  std::string id;
  std::string summary;
  CaseFunction run;
};

// Every case, in alphabetical order of the ids (= the folder names): the list `inflate verify
// --list` prints and `inflate verify` runs. It is assembled in cases.cpp from the registrations
// below.
const std::vector<CaseInfo>& all_cases();

}  // namespace verification

// Registers the case of verification/cases/<id>/case.cpp; write it once, inside namespace
// verification, in that file:
//   INFLATE_REGISTER_CASE(hencky, "clamped disc under pressure vs ...", hencky_case)
// id is the bare folder name (it becomes the string "hencky"). This is the only place a case is
// declared: the list of cases (cases.cpp) and the ctests verify_<id> (CMakeLists.txt) are both
// derived from the folders verification/cases/*/case.cpp.
//
// Why a function and not a static registrar object: `verification` is a static library, and the
// linker leaves out every object file nothing refers to, so a self-registering static object in
// a case.cpp would silently vanish (and the order of such registrations would be unspecified).
// Instead the macro defines verification::inflate_registered_case_<id>(), and CMake generates
// from the folder names the list that calls each of them (registered_cases.inc, included by
// cases.cpp). So every case object is referenced, the order is the folder order, and the
// linker checks the registry: a case.cpp without a registration, one registering an id other
// than its folder name, or one outside namespace verification is an undefined reference to
// verification::inflate_registered_case_<folder>; two registrations of one id are a duplicate
// symbol.
#define INFLATE_REGISTER_CASE(id, summary, function) \
  ::verification::CaseInfo inflate_registered_case_##id() { return {#id, summary, function}; }

namespace verification {

// Runs the named cases (all if empty) into dir; writes result.json per case and dir/report.md
// (with a part: result_<part>.json, no report). Returns 0 if every criterion passed, 1
// otherwise; throws std::invalid_argument for unknown ids.
int run_cases(const std::vector<std::string>& ids, const std::string& dir, bool full, bool quiet,
              const std::string& part = "");

// True if dir holds a finished run of `scene` by this build: summary.json complete, dir/scene.json
// equal to scene, and summary.json younger than the running executable (a rebuilt program reruns).
bool finished_run(const std::string& dir, const nlohmann::json& scene);

// Writes rows as CSV with a header line.
void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows);

// The named columns of a CSV file with a header line (history.csv, steps.csv), as numbers, in
// the order asked. Throws std::runtime_error naming the file and the first missing column or a
// field that is not a number.
std::vector<std::vector<double>> read_csv_columns(const std::string& path, const std::vector<std::string>& names);

// Runs verification/plots/<script> with the Debian python3 and matplotlib; returns true and
// records the figure if the PNG was written.
bool make_figure(CaseResult& result, const CaseContext& ctx, const std::string& script,
                 const std::vector<std::string>& args, const std::string& png_name);

// Root of the source tree (scenes, plot scripts): $INFLATE_SOURCE_DIR or the configured path.
std::string source_dir();

// Observed order of convergence between consecutive levels and the least-squares slope of
// log(error) against log(h).
std::vector<double> observed_orders(const std::vector<double>& h, const std::vector<double>& err);
double fitted_order(const std::vector<double>& h, const std::vector<double>& err);
// Order p of err = C h^p (1 + D h): least squares of log err on (1, log h, h); needs >= 4 levels.
// For high-order methods whose asymptotic range lies below round-off, the next-order term D h is
// fitted instead of ignored.
double fitted_order_with_correction(const std::vector<double>& h, const std::vector<double>& err);

}  // namespace verification
