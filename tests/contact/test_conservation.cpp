// Properties of the assembled contact force on configurations with many active pairs:
// momentum (sum of forces = 0), angular momentum (torque), force = -grad(penalty energy) by
// central finite differences, non-negative dissipation.
#include "contact/contact_model.hpp"
#include "contact_test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using contact::ContactModel;
using contact::ContactParams;
using geometry::Mesh;
using geometry::Vec3;

BOOST_AUTO_TEST_SUITE(contact_conservation)

BOOST_AUTO_TEST_CASE(total_force_vanishes_and_torque_is_small) {
  const double l = 0.05, h = 0.3 * l;
  for (double mu : {0.0, 0.5}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const Mesh m = contact_test::two_overlapping_sheets(8, l, h, seed);
      const std::vector<double> x = contact_test::flat(m.positions);
      std::mt19937 gen(100 + seed);
      std::uniform_real_distribution<double> u(-1, 1);
      std::vector<double> v(x.size()), mass(m.num_nodes());
      for (double& q : v) q = 0.2 * u(gen);
      for (double& q : mass) q = 1e-3 * (1.5 + u(gen));
      ContactParams p;
      p.thickness = h;
      p.stiffness = 3e3;
      p.damping_ratio = 0.8;
      p.friction = mu;
      ContactModel model(m, p);
      model.set_masses(mass);
      std::vector<double> f(x.size(), 0.0);
      model.add_forces(x.data(), v.data(), f.data());
      Vec3 sum = Vec3::Zero(), torque = Vec3::Zero();
      double fmax = 0, torque_scale = 0;
      for (int i = 0; i < m.num_nodes(); ++i) {
        const Vec3 fi(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
        const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        sum += fi;
        torque += xi.cross(fi);
        fmax = std::max(fmax, fi.norm());
        torque_scale = std::max(torque_scale, xi.norm() * fi.norm());
      }
      BOOST_TEST_CONTEXT("mu " << mu << " seed " << seed) {
        BOOST_TEST(model.stats().point_triangle_pairs > 20);
        BOOST_TEST(model.stats().edge_edge_pairs > 20);
        BOOST_TEST(fmax > 0.0);
        BOOST_TEST(sum.norm() <= 1e-12 * fmax);
        BOOST_TEST(model.stats().dissipated_power >= 0.0);
        // normal forces: zero torque exactly (x_A - A' is parallel to n); friction: torque of
        // order |d| mu F per pair
        // order |d| mu F per pair: the torque of a pair is (sum alpha_i x_i) x (F n + f_T) =
        // |d| n x f_T, so |torque| <= h* mu sum F
        double force_sum = 0;
        for (const auto& a : model.active_pairs()) force_sum += a.normal_force;
        const double rel = torque.norm() / torque_scale;
        if (mu == 0) BOOST_TEST(rel <= 1e-12);
        else BOOST_TEST(torque.norm() <= h * mu * force_sum);
        if (seed == 1)
          std::printf("[contact] mu %.1f: %d pt + %d ee pairs, |sum f|/max|f_i| = %.2e, "
                      "|torque|/max|x_i||f_i| = %.2e\n",
                      mu, model.stats().point_triangle_pairs, model.stats().edge_edge_pairs, sum.norm() / fmax, rel);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(force_is_minus_gradient_of_penalty_energy) {
  const double l = 0.05, h = 0.3 * l, k = 3e3;
  const Mesh m = contact_test::two_overlapping_sheets(5, l, h, 7);
  std::vector<double> x = contact_test::flat(m.positions);
  ContactParams p;
  p.thickness = h;
  p.stiffness = k;
  p.damping_ratio = 0;
  ContactModel model(m, p);
  std::vector<double> f(x.size(), 0.0), scratch(x.size());
  model.add_forces(x.data(), nullptr, f.data());
  const auto pairs0 = model.active_pairs();
  const int npt = model.stats().point_triangle_pairs, nee = model.stats().edge_edge_pairs;
  BOOST_TEST(npt >= 5);
  BOOST_TEST(nee >= 5);
  auto energy = [&](const std::vector<double>& y, bool* same_pairs) {
    model.add_forces(y.data(), nullptr, scratch.data());
    const auto& a = model.active_pairs();
    bool same = a.size() == pairs0.size();
    for (std::size_t i = 0; same && i < a.size(); ++i)
      same = a[i].kind == pairs0[i].kind && a[i].first == pairs0[i].first && a[i].second == pairs0[i].second;
    if (!same) *same_pairs = false;
    return model.stats().penalty_energy;
  };
  const double eps = 1e-8;  // [m]; energy ~ k h^2 ~ 1 J, round-off ~ 1e-16 / eps relative
  double fmax = 0, err = 0;
  bool same = true;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double x0 = x[i];
    x[i] = x0 + eps;
    const double ep = energy(x, &same);
    x[i] = x0 - eps;
    const double em = energy(x, &same);
    x[i] = x0;
    const double fd = -(ep - em) / (2 * eps);
    err = std::max(err, std::abs(fd - f[i]));
    fmax = std::max(fmax, std::abs(f[i]));
  }
  std::printf("[contact] gradient check: %d pt + %d ee pairs, max|f - f_fd| / max|f| = %.2e\n", npt, nee, err / fmax);
  BOOST_TEST(same);  // no pair switched on or off within +-eps
  BOOST_TEST(err <= 1e-6 * fmax);
}

BOOST_AUTO_TEST_SUITE_END()
