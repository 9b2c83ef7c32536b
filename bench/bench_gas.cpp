// Gas-model benchmark: right-hand-side evaluations per second, and the time each integrator
// needs to reach a relative error of 1e-8 (the loosest tolerance of a sweep that gets there;
// median of five runs) on the two-chamber and the stiff case.
// Usage: bench_gas [SOURCE_DIR]

#include "apps/gas_scene.hpp"
#include "gas/integrators.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

double max_error(gas::GasModel& m, const gas::Trajectory& a, const gas::Trajectory& ref, double scale) {
  if (!a.complete) return INFINITY;
  double e = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    const auto pa = m.evaluate(a.t[i], a.y[i].data()).P, pr = m.evaluate(ref.t[i], ref.y[i].data()).P;
    for (std::size_t j = 0; j < pa.size(); ++j) e = std::max(e, std::abs(pa[j] - pr[j]) / scale);
  }
  return e;
}

void run(const std::string& label, const std::string& scene_path) {
  const inflate_app::GasScene sc = inflate_app::load_gas_scene(scene_path);
  gas::GasModel model(sc.network);
  std::vector<double> times;
  for (int i = 0; i <= 50; ++i) times.push_back(sc.end * i / 50.0);
  // RHS throughput
  std::vector<double> y = model.initial_state(), f(y.size());
  const int reps = 200000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) model.rhs(0.01 * (i % 7), y.data(), f.data());
  const double rhs_rate = reps / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<double> J(y.size() * y.size());
  const int jreps = 2000;
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < jreps; ++i) model.jacobian(0.0, y.data(), J.data(), nullptr);
  const double jac_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / jreps;
  std::printf("\n%s (%d compartments): %.3g RHS evaluations/s, %.3g us per exact (AD) Jacobian\n", label.c_str(),
              model.num_compartments(), rhs_rate, 1e6 * jac_time);
  const gas::Trajectory ref = gas::integrate(model, {"cvode_bdf", 1e-13, 1e-16, 0, 1e-9, 50000000}, times);
  const double scale = std::max(sc.network.supply.pressure, 1.0);
  std::printf("| integrator | rtol reaching 1e-8 | error | RHS | steps | time [ms] (median of 5) |\n|---|---|---|---|---|---|\n");
  for (const std::string& name : gas::integrator_names()) {
    bool done = false;
    for (double rtol = 1e-4; rtol >= 1e-12 && !done; rtol /= 10) {
      gas::IntegratorSettings s{name, rtol, rtol * 1e-3, 0, 1e-9, 2000000};
      gas::Trajectory tr = gas::integrate(model, s, times);
      const double e = max_error(model, tr, ref, scale);
      if (!tr.complete) {
        if (rtol > 1e-12) continue;  // a tighter tolerance may still get there
        std::printf("| %s | — | failed (%s) | | | |\n", name.c_str(), tr.failure.substr(0, 60).c_str());
        done = true;
        break;
      }
      if (e <= 1e-8) {
        std::vector<double> w;
        for (int r = 0; r < 5; ++r) w.push_back(gas::integrate(model, s, times).wall_time_s);
        std::sort(w.begin(), w.end());
        std::printf("| %s | %.0e | %.2e | %ld | %ld | %.3f |\n", name.c_str(), rtol, e, tr.counters.rhs, tr.counters.steps,
                    1e3 * w[2]);
        done = true;
      }
    }
    if (!done) std::printf("| %s | none down to 1e-12 | | | | |\n", name.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = argc > 1 ? argv[1] : INFLATE_SOURCE_DIR;
  run("two_chamber", src + "/verification/cases/gas_two_chamber/scene.json");
  run("stiff chain", src + "/verification/cases/gas_stiff/scene.json");
  return 0;
}
