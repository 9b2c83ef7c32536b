// Case `cable_vibration`: the first three transverse frequencies of a pre-tensioned Kevlar cable
// (the default cable material, mechanics/cable.hpp) between two anchors, excited by a short push
// on its left half and left to vibrate undamped through `inflate run` (scene of this folder: two
// cables of N/2 segments meeting at a free `point`, so the push reaches the even modes too). The
// transverse displacements are projected on the lumped chain's modes sin(k pi j / N), and each
// modal amplitude's zero crossings give its frequency. Compared with
//   - the lumped chain, f_k = 2 sqrt(T / (m h)) sin(k pi / 2N) / 2 pi (papers/cables.md §5), the
//     exact frequencies of the discrete model: the difference is central differences' own
//     (omega dt)^2 / 24 plus the crossing-time resolution dt / T_record;
//   - the taut string, f_k = k / (2 l) sqrt(T / mu): the relative difference must be the chain's
//     sin(theta)/theta - 1, theta = k pi / 2N, i.e. order 2 in N, and the Richardson value of the
//     two finest levels must meet the string's.

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "verification/case.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace verification {

namespace {

namespace ia = inflate_app;

// Frequency [Hz] from the zero crossings (linear interpolation) of q(t) after t_start; 0 if fewer
// than 3 crossings.
double crossing_frequency(const std::vector<double>& t, const std::vector<double>& q, double t_start) {
  std::vector<double> c;
  for (std::size_t i = 0; i + 1 < q.size(); ++i) {
    if (t[i] < t_start) continue;
    if ((q[i] < 0) != (q[i + 1] < 0)) c.push_back(t[i] + (t[i + 1] - t[i]) * q[i] / (q[i] - q[i + 1]));
  }
  if (c.size() < 3) return 0;
  return 0.5 * static_cast<double>(c.size() - 1) / (c.back() - c.front());
}

struct Level {
  int segments = 0;
  double dt = 0, record = 0, tension = 0, wall = 0, balance = 0;
  std::vector<double> measured, chain, string, tolerance;  // per mode [Hz], tolerance relative
};

}  // namespace

CaseResult cable_vibration_case(const CaseContext& ctx) {
  CaseResult r;
  const ia::Scene base = ia::load_scene(ctx.case_dir + "/scene.json");
  const int modes = 3;
  std::vector<int> counts = {8, 16, 32, 64};
  if (ctx.full) counts.insert(counts.end(), {128, 256});
  const double push_end = base.body_forces.at(0).end_time;
  std::vector<Level> levels;
  for (int n : counts) {
    nlohmann::json cables = base.source.at("cables");
    cables[0]["segments"] = n / 2;
    cables[1]["segments"] = n / 2;
    const ia::Model m = ia::assemble_model(ia::patched(base, {{"cables", cables}}));
    // the chain from the left anchor to the right one
    std::vector<int> chain = m.cable_info.at(0).nodes;
    chain.insert(chain.end(), m.cable_info.at(1).nodes.begin() + 1, m.cable_info.at(1).nodes.end());
    std::vector<double> t;
    std::vector<std::vector<double>> q(modes);
    ia::RunOptions opt;
    opt.quiet = true;
    opt.on_step = [&](const ia::StepContext& c) {
      t.push_back(c.view.time);
      for (int k = 1; k <= modes; ++k) {
        double s = 0;
        for (int j = 1; j < n; ++j) s += c.view.x[3 * chain[j] + 1] * std::sin(k * M_PI * j / n);
        q[k - 1].push_back(s);
      }
      return true;
    };
    const ia::RunResult res = ia::run_solver(m, "springmass", ctx.out_dir + "/segments_" + std::to_string(n), opt);
    Level L;
    L.segments = n;
    L.dt = res.summary.value("dt", 0.0);
    L.wall = res.summary.value("wall_time_s", 0.0);
    L.balance = res.summary.value("energy_balance_error_rel", 1.0);
    L.record = t.back() - push_end;
    // tension and masses of the model: T = EA eps0 on every (straight) segment, node mass rho A L_seg
    const mechanics::CableSegment& seg = m.cables.segments().front();
    const double l = 1.0 / n;  // current segment length: the span over n [m]
    L.tension = mechanics::segment_tension(seg, l);
    const double node_mass = seg.mass_per_length * seg.rest_length;
    const double mu = seg.mass_per_length * seg.rest_length / l;  // mass per current length
    for (int k = 1; k <= modes; ++k) {
      const double omega_chain = 2 * std::sqrt(L.tension / (node_mass * l)) * std::sin(k * M_PI / (2.0 * n));
      L.measured.push_back(crossing_frequency(t, q[k - 1], push_end));
      L.chain.push_back(omega_chain / (2 * M_PI));
      L.string.push_back(k / 2.0 * std::sqrt(L.tension / mu));  // span 1 m
      L.tolerance.push_back(std::pow(omega_chain * L.dt, 2) / 24 + L.dt / L.record);
    }
    if (!ctx.quiet) {
      std::cerr << "  " << n << " segments (" << res.summary.value("steps", 0L) << " steps, T = " << L.tension << " N):";
      for (int k = 0; k < modes; ++k)
        std::cerr << " f" << k + 1 << " " << L.measured[k] << " Hz (chain " << L.chain[k] << ", string " << L.string[k] << ")";
      std::cerr << "\n";
    }
    levels.push_back(L);
  }

  std::vector<std::vector<double>> rows;
  nlohmann::json table = nlohmann::json::array();
  double worst_chain = 0, worst_chain_over_tol = 0, worst_prediction = 0;
  for (const Level& L : levels) {
    std::vector<double> row = {double(L.segments), 1.0 / L.segments};
    nlohmann::json j = {{"segments", L.segments}, {"dt_s", L.dt}, {"tension_N", L.tension}, {"record_s", L.record},
                        {"energy_balance_error_rel", L.balance}, {"wall_s", L.wall}};
    for (int k = 0; k < modes; ++k) {
      const double e_chain = L.measured[k] / L.chain[k] - 1, e_string = L.measured[k] / L.string[k] - 1;
      const double theta = (k + 1) * M_PI / (2.0 * L.segments);
      const double predicted = std::sin(theta) / theta - 1;
      worst_chain = std::max(worst_chain, std::abs(e_chain));
      worst_chain_over_tol = std::max(worst_chain_over_tol, std::abs(e_chain) / L.tolerance[k]);
      worst_prediction = std::max(worst_prediction, std::abs(e_string - predicted) / L.tolerance[k]);
      row.insert(row.end(), {L.measured[k], L.chain[k], L.string[k], std::abs(e_chain), std::abs(e_string)});
      const std::string f = "f" + std::to_string(k + 1);
      j[f + "_measured_Hz"] = L.measured[k];
      j[f + "_chain_Hz"] = L.chain[k];
      j[f + "_string_Hz"] = L.string[k];
      j[f + "_error_vs_chain"] = e_chain;
      j[f + "_error_vs_string"] = e_string;
      j[f + "_chain_prediction_vs_string"] = predicted;
      j[f + "_tolerance"] = L.tolerance[k];
    }
    rows.push_back(row);
    table.push_back(j);
  }
  r.data["levels"] = table;
  std::vector<std::string> header = {"segments", "h_over_span"};
  for (int k = 1; k <= modes; ++k)
    for (const char* c : {"measured", "chain", "string", "error_chain", "error_string"})
      header.push_back("f" + std::to_string(k) + "_" + c);
  const std::string csv = ctx.out_dir + "/frequencies.csv";
  write_csv(csv, header, rows);

  // order of the continuum error in N, per mode; Richardson from the two finest levels
  std::vector<double> h;
  for (const Level& L : levels) h.push_back(1.0 / L.segments);
  const Level &a = levels[levels.size() - 2], &b = levels.back();
  double worst_richardson = 0;
  for (int k = 0; k < modes; ++k) {
    std::vector<double> e;
    for (const Level& L : levels) e.push_back(std::abs(L.measured[k] / L.string[k] - 1));
    const double p = fitted_order(h, e);
    r.data["fitted_order_f" + std::to_string(k + 1)] = p;
    r.at_least("fitted order of |f" + std::to_string(k + 1) + " / f_string - 1| in 1/N", p, 1.9);
    r.at_most("fitted order of |f" + std::to_string(k + 1) + " / f_string - 1| in 1/N", p, 2.1);
    const double richardson = (4 * b.measured[k] - a.measured[k]) / 3;
    worst_richardson = std::max(worst_richardson, std::abs(richardson / b.string[k] - 1));
  }
  r.data["richardson_worst_error_vs_string"] = worst_richardson;
  if (!ctx.quiet)
    std::cerr << "  worst |f/f_chain - 1| " << worst_chain << " (" << worst_chain_over_tol << " x its tolerance); Richardson vs string "
              << worst_richardson << "\n";
  r.at_most("max |f_measured / f_chain - 1| / ((omega dt)^2/24 + dt/T_record)", worst_chain_over_tol, 1.0);
  r.at_most("max |(f_measured / f_string - 1) - (sin(theta)/theta - 1)| / tolerance", worst_prediction, 1.0);
  // The Richardson value's remaining error: with e(theta) = -theta^2/6 + theta^4/120 and
  // theta_a = 2 theta_b, (4 e_b - e_a)/3 = -4 theta_b^4 / 120 (theta_b of mode 3 at the finer level),
  // allowed 1.5 x, plus the measurement tolerance of both levels.
  const double theta = modes * M_PI / (2.0 * b.segments);
  r.at_most("max |f_Richardson / f_string - 1| over the modes", worst_richardson,
            1.5 * 4 * std::pow(theta, 4) / 120 + 2 * std::max(a.tolerance.back(), b.tolerance.back()));
  double worst_balance = 0;
  for (const Level& L : levels) worst_balance = std::max(worst_balance, L.balance);
  r.at_most("max energy-balance error (relative), undamped runs", worst_balance, 1e-6);
  make_figure(r, ctx, "series_loglog.py",
              {"Pre-tensioned cable: frequencies vs the taut string", "segment length / span", "|f / f_string - 1|",
               "--slope", "2", csv, "h_over_span", "f1_error_string", "mode 1", csv, "h_over_span", "f2_error_string",
               "mode 2", csv, "h_over_span", "f3_error_string", "mode 3", csv, "h_over_span", "f3_error_chain",
               "mode 3 vs lumped chain"},
              "cable_vibration_frequencies.png");
  return r;
}

INFLATE_REGISTER_CASE(cable_vibration, "pre-tensioned cable: first three frequencies vs the lumped chain and the taut string", cable_vibration_case)

}  // namespace verification
