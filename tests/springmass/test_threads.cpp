// The membrane force and a whole step on threads: the same bytes for any thread count.
#include "geometry/renumber.hpp"
#include "geometry/shapes.hpp"
#include "mechanics/parallel.hpp"
#include "springmass/simulation.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>

BOOST_AUTO_TEST_SUITE(threads)

BOOST_AUTO_TEST_CASE(forces_and_steps_are_bit_identical_on_1_2_and_3_threads) {
  geometry::Mesh m = geometry::make_disc(1.0, 0.03);
  m = geometry::renumbered(m, geometry::hilbert_numbering(m));
  std::vector<geometry::Vec3> x0 = m.positions;
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] += 1e-3 * geometry::Vec3(std::sin(3.0 * i), std::cos(5.0 * i), std::sin(7.0 * i));
  mechanics::set_parallel_min(0);
  for (auto wrinkling : {mechanics::Wrinkling::none, mechanics::Wrinkling::tension_field}) {
    mechanics::MembraneModel mm;
    mm.material = {1e8, 0.3, 900, 1e-4};
    mm.wrinkling = wrinkling;
    std::vector<std::vector<double>> x_end;
    std::vector<double> energy;
    for (int threads : {1, 2, 3}) {
      mechanics::set_threads(threads);
      springmass::Simulation sim(m, x0, mm, 0.5 * springmass::stable_time_step(m, mm.material), 1.0);
      springmass::PressureRegion r;
      r.triangles = m.triangles;
      sim.add_pressure_region(r);
      sim.set_gauge_pressure(0, 100.0);
      for (int s = 0; s < 50; ++s) sim.step();
      const std::function<void(const mechanics::StepView&)> obs = [](const mechanics::StepView&) {};
      sim.step(&obs);
      x_end.push_back(sim.positions());
      energy.push_back(sim.energy().strain + sim.energy().kinetic + sim.energy().external_work);
    }
    for (std::size_t k = 1; k < x_end.size(); ++k) {
      BOOST_TEST(std::memcmp(x_end[0].data(), x_end[k].data(), 8 * x_end[0].size()) == 0);
      BOOST_TEST(std::memcmp(&energy[0], &energy[k], 8) == 0);
    }
  }
  mechanics::set_threads(0);
  mechanics::set_parallel_min(16384);
}

BOOST_AUTO_TEST_SUITE_END()
