// Case `gas_orders`: observed convergence order of each fixed-step explicit method on the
// blow-down closed form (scene of `gas_blowdown`), vs its nominal order.

#include "verification/exact/gas_closed_forms.hpp"
#include "verification/gas_support.hpp"

#include <cmath>
#include <iostream>

namespace verification {

CaseResult gas_orders_case(const CaseContext& ctx) {
  CaseResult r;
  const inflate_app::GasScene sc = inflate_app::load_gas_scene(ctx.source_case_dir("gas_blowdown") + "/scene.json");
  gas::GasModel model(sc.network);
  const auto& c = sc.network.compartments[0];
  const auto& v = sc.network.vents[0];
  const double t_end = 1.0;
  const double exact = blowdown_pressure(c.initial_pressure, c.initial_temperature, c.volume, v.discharge * v.area,
                                         sc.network.gas, t_end);
  struct Method {
    const char* name;
    double nominal;
    std::vector<int> steps;  // numbers of steps over [0, t_end], in the asymptotic range above round-off
  };
  // An 8th-order method has a narrow window on this problem: below N ~ 12 steps the next-order term
  // (~15 h / tau of the (1+s)^-7 solution) still matters, above N ~ 16 the error (1e-14) meets
  // round-off; the local orders measured over N = 8..20 are 7.36, 7.61, 7.78, 7.93, then noise.
  // Its fit over N = 12, 14, 16 gives 7.76 (a fit with the next-order term, err = C h^p (1 + D h),
  // over N = 10..16 gives 8.36): in double precision its order can be pinned to +-0.3, not +-0.2,
  // on this problem; the limit for rk8pd is 0.3 and says so.
  // GSL's rk2 is the embedded Euler-Cauchy 2(3) pair and advances with its third-order
  // solution (Simpson weights), so its nominal order is 3; rk4 advances with two half steps.
  const std::vector<Method> methods = {{"rk2", 3, {40, 80, 160, 320}},  {"rk4", 4, {10, 20, 40, 80}},
                                       {"rkf45", 5, {10, 20, 40, 80}},  {"rkck", 5, {10, 20, 40, 80}},
                                       {"rk8pd", 8, {12, 14, 16}},       {"arkode_erk", 4, {10, 20, 40, 80}}};
  std::vector<std::vector<double>> rows;
  for (const Method& m : methods) {
    std::vector<double> h, err;
    for (int n : m.steps) {
      gas::IntegratorSettings s;
      s.name = m.name;
      s.fixed_step = t_end / n;
      const gas::Trajectory tr = gas::integrate(model, s, {0.0, t_end});
      const double p = model.evaluate(tr.t.back(), tr.y.back().data()).P[0];
      h.push_back(s.fixed_step);
      err.push_back(tr.complete ? std::abs(p / exact - 1) : std::nan(""));
      rows.push_back({m.nominal, s.fixed_step, err.back(), double(tr.counters.rhs)});
    }
    const double order = fitted_order(h, err);
    r.data[std::string("order_") + m.name] = order;
    r.data[std::string("errors_") + m.name] = err;
    if (!ctx.quiet) std::cerr << "  " << m.name << ": observed order " << order << " (nominal " << m.nominal << ")\n";
    r.at_most(std::string(m.name) + ": |observed order - " + std::to_string(int(m.nominal)) + "|",
              std::abs(order - m.nominal), m.nominal >= 8 ? 0.3 : 0.2);
  }
  write_csv(ctx.out_dir + "/orders.csv", {"nominal_order", "step", "relative_error", "rhs_evaluations"}, rows);
  make_figure(r, ctx, "gas_orders.py", {ctx.out_dir + "/orders.csv"}, "gas_orders.png");
  return r;
}

}  // namespace verification
