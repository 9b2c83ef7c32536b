// The follower pressure load is p dV/dx (work-consistent with the enclosed volume) and has no
// net force or moment on a closed surface.

#include "geometry/shapes.hpp"
#include "springmass/pressure.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

using namespace springmass;

BOOST_AUTO_TEST_SUITE(pressure)

BOOST_AUTO_TEST_CASE(pressure_force_is_p_times_volume_gradient) {
  const geometry::Mesh mesh = geometry::make_capped_cylinder(0.012, 0.05, 0.004);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> ud(-1, 1);
  std::vector<double> x = test_support::flat(mesh.positions);
  for (double& v : x) v += 5e-4 * ud(gen);  // a deformed closed surface
  const double p = 3.5e4;
  std::vector<double> f(x.size(), 0.0);
  add_pressure_forces(mesh.triangles, p, x.data(), f.data());
  double err = 0, ref = 0;
  geometry::Vec3 net = geometry::Vec3::Zero();
  for (std::size_t d = 0; d < x.size(); ++d) {
    std::vector<double> xp = x, xm = x;
    xp[d] += 1e-7;
    xm[d] -= 1e-7;
    const double grad = p * (enclosed_volume(mesh.triangles, xp.data()) -
                             enclosed_volume(mesh.triangles, xm.data())) / 2e-7;
    err = std::max(err, std::abs(f[d] - grad));
    ref = std::max(ref, std::abs(grad));
    net[d % 3] += f[d];
  }
  BOOST_TEST(err <= 1e-6 * ref);
  BOOST_TEST(net.norm() <= 1e-12 * ref * mesh.num_nodes());
}

BOOST_AUTO_TEST_SUITE_END()
