#include "verification/case.hpp"
#include "process/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace verification {

namespace fs = std::filesystem;

bool CaseResult::passed() const {
  if (criteria.empty()) return false;  // a case that measured nothing has not passed
  for (const auto& c : criteria)
    if (!c.passed) return false;
  return true;
}

void CaseResult::at_most(const std::string& name, double value, double limit) {
  criteria.push_back({name, value, limit, true, std::isfinite(value) && value <= limit});
}

void CaseResult::at_least(const std::string& name, double value, double limit) {
  criteria.push_back({name, value, limit, false, std::isfinite(value) && value >= limit});
}

std::string CaseContext::source_case_dir(const std::string& other) const {
  return source_dir() + "/verification/cases/" + other;
}

std::string source_dir() {
  if (const char* env = std::getenv("INFLATE_SOURCE_DIR")) return env;
  return INFLATE_SOURCE_DIR;
}

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows) {
  std::ofstream out(path);
  for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << header[i];
  out << "\n" << std::setprecision(12);
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) out << (i ? "," : "") << r[i];
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::vector<std::vector<double>> read_csv_columns(const std::string& path, const std::vector<std::string>& names) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(item);
    return out;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  std::vector<std::size_t> col;
  for (const std::string& name : names) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) throw std::runtime_error(path + ": no column " + name);
    col.push_back(static_cast<std::size_t>(it - head.begin()));
  }
  std::vector<std::vector<double>> out(names.size());
  for (long row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    for (std::size_t k = 0; k < col.size(); ++k) {
      std::size_t used = 0;
      double value = NAN;
      try {
        if (col[k] < f.size()) value = std::stod(f[col[k]], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0) throw std::runtime_error(path + ": line " + std::to_string(row) + ", column " + names[k] + ": not a number");
      out[k].push_back(value);
    }
  }
  return out;
}

bool make_figure(CaseResult& result, const CaseContext& ctx, const std::string& script,
                 const std::vector<std::string>& args, const std::string& png_name) {
  // By argv (process/run.hpp): the paths never pass through a shell.
  std::vector<std::string> argv = {INFLATE_PYTHON, source_dir() + "/verification/plots/" + script};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string png = ctx.out_dir + "/" + png_name;
  argv.push_back(png);
  process::Options opt;
  opt.environment = {"MPLBACKEND=Agg"};
  opt.stderr_path = png + ".log";
  const int rc = process::run(argv, opt);
  if (rc == 0 && fs::exists(png)) {
    result.figures.push_back(png_name);
    fs::remove(ctx.out_dir + "/" + png_name + ".log");
    return true;
  }
  std::cerr << "[inflate verify] figure " << png_name << " was not drawn (see " << png << ".log)\n";
  return false;
}

std::vector<double> observed_orders(const std::vector<double>& h, const std::vector<double>& err) {
  std::vector<double> p;
  for (std::size_t i = 1; i < h.size(); ++i) p.push_back(std::log(err[i - 1] / err[i]) / std::log(h[i - 1] / h[i]));
  return p;
}

double fitted_order(const std::vector<double>& h, const std::vector<double>& err) {
  const std::size_t n = h.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::log(h[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double fitted_order_with_correction(const std::vector<double>& h, const std::vector<double>& err) {
  // Normal equations of the 3-parameter linear least-squares problem.
  double A[3][3] = {}, b[3] = {};
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double row[3] = {1.0, std::log(h[i]), h[i]}, y = std::log(err[i]);
    for (int r = 0; r < 3; ++r) {
      b[r] += row[r] * y;
      for (int c = 0; c < 3; ++c) A[r][c] += row[r] * row[c];
    }
  }
  // Cramer's rule for the second unknown.
  auto det = [](double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  double M[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M[r][c] = c == 1 ? b[r] : A[r][c];
  return det(M) / det(A);
}

namespace {

nlohmann::json to_json(const CaseResult& r) {
  nlohmann::json j;
  j["case"] = r.id;
  j["passed"] = r.passed();
  j["criteria"] = nlohmann::json::array();
  for (const auto& c : r.criteria)
    j["criteria"].push_back({{"name", c.name}, {"value", c.value}, {"limit", c.limit},
                             {"relation", c.upper ? "<=" : ">="}, {"passed", c.passed}});
  j["figures"] = r.figures;
  j["data"] = r.data;
  return j;
}

}  // namespace

bool finished_run(const std::string& dir, const nlohmann::json& scene) {
  std::error_code ec;
  const fs::path summary = fs::path(dir) / "summary.json", scene_file = fs::path(dir) / "scene.json";
  if (!fs::is_regular_file(summary, ec) || !fs::is_regular_file(scene_file, ec)) return false;
  const auto built = fs::last_write_time("/proc/self/exe", ec);
  if (ec || fs::last_write_time(summary, ec) < built || ec) return false;
  try {
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(summary));
    const nlohmann::json written = nlohmann::json::parse(std::ifstream(scene_file));
    return s.value("complete", false) && written == scene;
  } catch (const nlohmann::json::exception&) {
    return false;  // a run stopped while writing: rerun it
  }
}

int run_cases(const std::vector<std::string>& ids, const std::string& dir, bool full, bool quiet, const std::string& part) {
  std::vector<const CaseInfo*> selected;
  if (ids.empty()) {
    for (const auto& c : all_cases()) selected.push_back(&c);
  } else {
    for (const auto& id : ids) {
      const CaseInfo* found = nullptr;
      for (const auto& c : all_cases())
        if (c.id == id) found = &c;
      if (!found) {
        std::string names;
        for (const auto& c : all_cases()) names += " " + c.id;
        throw std::invalid_argument("unknown verification case \"" + id + "\" (cases:" + names + ")");
      }
      selected.push_back(found);
    }
  }
  fs::create_directories(dir);
  std::ostringstream report;
  report << "# Verification report\n\nResolution: " << (full ? "full" : "CI") << "\n\n"
         << "| case | passed | criterion | value | limit |\n|---|---|---|---|---|\n";
  bool all_passed = true;
  for (const CaseInfo* c : selected) {
    CaseContext ctx;
    ctx.id = c->id;
    ctx.out_dir = dir + "/" + c->id;
    ctx.case_dir = source_dir() + "/verification/cases/" + c->id;
    ctx.full = full;
    ctx.quiet = quiet;
    ctx.part = part;
    fs::create_directories(ctx.out_dir);
    if (!quiet) std::cerr << "[inflate verify] " << c->id << ": " << c->summary << "\n";
    const auto t0 = std::chrono::steady_clock::now();
    CaseResult r;
    try {
      r = c->run(ctx);
    } catch (const std::exception& e) {
      r.criteria.push_back({std::string("case ran without error: ") + e.what(), 1, 0, true, false});
    }
    r.id = c->id;
    r.data["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ofstream(ctx.out_dir + (part.empty() ? "/result.json" : "/result_" + part + ".json")) << std::setw(2) << to_json(r)
                                                                                               << "\n";
    all_passed = all_passed && r.passed();
    for (const auto& cr : r.criteria) {
      report << "| " << c->id << " | " << (cr.passed ? "yes" : "**NO**") << " | " << cr.name << " | "
             << std::setprecision(6) << cr.value << " | " << (cr.upper ? "<= " : ">= ") << cr.limit << " |\n";
    }
    std::cerr << "[inflate verify] " << c->id << ": " << (r.passed() ? "PASSED" : "FAILED") << "\n";
    for (const auto& cr : r.criteria)
      std::cerr << "    " << (cr.passed ? "ok  " : "FAIL") << " " << cr.name << " = " << std::setprecision(6)
                << cr.value << (cr.upper ? " <= " : " >= ") << cr.limit << "\n";
  }
  if (part.empty()) std::ofstream(dir + "/report.md") << report.str();
  return all_passed ? 0 : 1;
}

}  // namespace verification
