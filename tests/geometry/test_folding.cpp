// Fold patterns (geometry/folding.hpp, papers/folding.md): lens section, Z-fold, log-spiral curve
// fold, torus polygon Z-fold, reflector + canopy. The test meshes are built here (structured), so
// these tests do not depend on the gmsh component meshes. Run with --log_level=message to see the
// measured strains.
#include "geometry/folding.hpp"

#include <Eigen/Geometry>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using geometry::Mesh;
using geometry::Vec3;

namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

bool throws_with(const std::function<void()>& f, const std::string& text) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    const bool ok = std::string(e.what()).find(text) != std::string::npos;
    if (!ok) BOOST_TEST_MESSAGE("message was: " << e.what());
    return ok;
  }
  return false;
}

// Structured closed tube: ns sectors (node j at azimuth 2 pi j / ns), nz + 1 wall rings at
// z = i L / nz, end caps and optional bulkheads (centre node + one ring at r/2) at the wall rings
// listed in `bulkhead_rings`. Returns the mesh; wall node (i, j) is i * ns + j.
Mesh make_tube(double r, double L, int ns, int nz, const std::vector<int>& bulkhead_rings = {}) {
  Mesh m;
  for (int i = 0; i <= nz; ++i)
    for (int j = 0; j < ns; ++j) {
      const double a = 2.0 * kPi * j / ns;
      m.positions.push_back(Vec3(r * std::cos(a), r * std::sin(a), L * i / nz));
    }
  auto W = [ns](int i, int j) { return i * ns + ((j % ns) + ns) % ns; };
  for (int i = 0; i < nz; ++i)
    for (int j = 0; j < ns; ++j) {
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({W(i, j), W(i, j + 1), W(i + 1, j + 1)});
        m.triangles.push_back({W(i, j), W(i + 1, j + 1), W(i + 1, j)});
      } else {
        m.triangles.push_back({W(i, j), W(i, j + 1), W(i + 1, j)});
        m.triangles.push_back({W(i, j + 1), W(i + 1, j + 1), W(i + 1, j)});
      }
    }
  std::vector<int> discs = {0, nz};
  discs.insert(discs.end(), bulkhead_rings.begin(), bulkhead_rings.end());
  for (int ring : discs) {
    const double z = L * ring / nz;
    const int c = m.num_nodes();
    m.positions.push_back(Vec3(0, 0, z));
    const int in0 = m.num_nodes();
    for (int j = 0; j < ns; ++j) {
      const double a = 2.0 * kPi * j / ns;
      m.positions.push_back(Vec3(0.5 * r * std::cos(a), 0.5 * r * std::sin(a), z));
    }
    for (int j = 0; j < ns; ++j) {
      const int a = in0 + j, b = in0 + (j + 1) % ns;
      m.triangles.push_back({c, b, a});
      m.triangles.push_back({a, b, W(ring, j + 1)});
      m.triangles.push_back({a, W(ring, j + 1), W(ring, j)});
    }
  }
  return m;
}

// Structured torus: nt toroidal x np poloidal nodes.
Mesh make_torus(double R, double r, int nt, int np) {
  Mesh m;
  for (int i = 0; i < nt; ++i)
    for (int j = 0; j < np; ++j) {
      const double psi = 2.0 * kPi * i / nt, chi = 2.0 * kPi * j / np;
      const double w = R + r * std::cos(chi);
      m.positions.push_back(Vec3(w * std::cos(psi), w * std::sin(psi), r * std::sin(chi)));
    }
  auto N = [nt, np](int i, int j) { return ((i + nt) % nt) * np + (j + np) % np; };
  for (int i = 0; i < nt; ++i)
    for (int j = 0; j < np; ++j) {
      m.triangles.push_back({N(i, j), N(i + 1, j), N(i + 1, j + 1)});
      m.triangles.push_back({N(i, j), N(i + 1, j + 1), N(i, j + 1)});
    }
  return m;
}

// Structured lenticular bag: reflector z = rho^2/(4f) (centre + nr rings, ring nr = rim) and a
// canopy at z_ref + side * h0 (1 - (rho/R)^2) sharing the rim, nodes at the same (rho, psi).
struct Bag {
  Mesh mesh;
  std::vector<int> reflector_nodes, canopy_nodes;
  std::vector<int> reflector_triangles, canopy_triangles;
};
Bag make_bag(double D, double f, int nr, int ns, double h0, double side) {
  Bag b;
  Mesh& m = b.mesh;
  const double R = 0.5 * D;
  auto zref = [f](double rho) { return rho * rho / (4.0 * f); };
  // reflector: centre 0, ring i (1..nr) node 1 + (i-1) ns + j
  m.positions.push_back(Vec3(0, 0, 0));
  for (int i = 1; i <= nr; ++i)
    for (int j = 0; j < ns; ++j) {
      const double rho = R * i / nr, a = 2.0 * kPi * j / ns;
      m.positions.push_back(Vec3(rho * std::cos(a), rho * std::sin(a), zref(rho)));
    }
  const int nref = m.num_nodes();
  auto Rn = [ns](int i, int j) { return i == 0 ? 0 : 1 + (i - 1) * ns + ((j % ns) + ns) % ns; };
  // canopy: centre, rings 1..nr-1; ring nr = the reflector rim
  const int cc = m.num_nodes();
  m.positions.push_back(Vec3(0, 0, side * h0));
  for (int i = 1; i < nr; ++i)
    for (int j = 0; j < ns; ++j) {
      const double rho = R * i / nr, a = 2.0 * kPi * j / ns;
      m.positions.push_back(Vec3(rho * std::cos(a), rho * std::sin(a),
                                 zref(rho) + side * h0 * (1.0 - rho * rho / (R * R))));
    }
  auto Cn = [&](int i, int j) {
    if (i == nr) return Rn(nr, j);
    return i == 0 ? cc : cc + 1 + (i - 1) * ns + ((j % ns) + ns) % ns;
  };
  for (int n = 0; n < nref; ++n) b.reflector_nodes.push_back(n);
  for (int n = nref; n < m.num_nodes(); ++n) b.canopy_nodes.push_back(n);
  for (int pass = 0; pass < 2; ++pass) {
    auto X = [&](int i, int j) { return pass == 0 ? Rn(i, j) : Cn(i, j); };
    auto& tris = pass == 0 ? b.reflector_triangles : b.canopy_triangles;
    for (int i = 0; i < nr; ++i)
      for (int j = 0; j < ns; ++j) {
        if (i == 0) {
          tris.push_back(m.num_triangles());
          m.triangles.push_back({X(0, 0), X(1, j), X(1, j + 1)});
          continue;
        }
        tris.push_back(m.num_triangles());
        m.triangles.push_back({X(i, j), X(i + 1, j), X(i + 1, j + 1)});
        tris.push_back(m.num_triangles());
        m.triangles.push_back({X(i, j), X(i + 1, j + 1), X(i, j + 1)});
      }
  }
  return b;
}

// Closest distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double den = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

// Smallest distance between a vertex of `vertices` and a triangle of `triangles` that neither
// contains the vertex nor has a node edge-adjacent to it (brute force).
double min_nonadjacent_distance(const Mesh& m, const std::vector<Vec3>& x,
                                const std::vector<int>& vertices, const std::vector<int>& triangles) {
  std::vector<std::set<int>> nb(m.num_nodes());
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      nb[t[k]].insert(t[(k + 1) % 3]);
      nb[t[(k + 1) % 3]].insert(t[k]);
    }
  double dmin = std::numeric_limits<double>::infinity();
  for (int v : vertices)
    for (int ti : triangles) {
      const auto& t = m.triangles[ti];
      bool skip = false;
      for (int k = 0; k < 3; ++k)
        if (t[k] == v || nb[v].count(t[k])) skip = true;
      if (skip) continue;
      dmin = std::min(dmin, point_triangle_distance(x[v], x[t[0]], x[t[1]], x[t[2]]));
    }
  return dmin;
}

double included_angle(const Vec3& d1, const Vec3& d2) {
  return std::atan2(d1.cross(d2).norm(), d1.dot(d2));
}

// Edge strain summary restricted to edges selected by pred(i, j).
template <class Pred>
geometry::EdgeStrainStats strains_where(const Mesh& ref, const std::vector<Vec3>& x, Pred pred) {
  const auto e = geometry::unique_edges(ref);
  const auto s = geometry::edge_strains(ref, x);
  std::vector<double> sel;
  for (std::size_t k = 0; k < e.size(); ++k)
    if (pred(e[k][0], e[k][1])) sel.push_back(s[k]);
  return geometry::summarize_strains(sel);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(folding)

// ------------------------------------------------------------------------------------- lens

BOOST_AUTO_TEST_CASE(lens_keeps_circumference_and_lies_on_arcs) {
  const double r = 0.012;
  for (double R2 : {r, 1.5 * r, 3.0 * r, 10.0 * r, 1e3 * r, std::numeric_limits<double>::infinity()}) {
    const geometry::Lens lens = geometry::make_lens(r, {R2, 0.0});
    const double th = lens.centre_angle();
    // two arcs of length R2 theta each = 2 pi R1 (exact for finite R2; flat: width pi r twice)
    if (std::isfinite(R2)) BOOST_TEST(2.0 * R2 * th == 2.0 * kPi * r, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(std::abs(lens.point(0.0).x() - lens.half_width()) < 1e-15);
    BOOST_TEST(std::abs(lens.point(0.0).y()) < 1e-15);
    BOOST_TEST(std::abs(lens.point(kPi).x() + lens.half_width()) < 1e-15);
    BOOST_TEST(std::abs(lens.point(kPi).y()) < 1e-15);
    double maxdev_radius = 0.0, maxdev_arclength = 0.0, polyline = 0.0;
    const int n = 20000;
    for (int i = 1; i <= n; ++i) {
      const double phi = -kPi + 2.0 * kPi * i / n;  // (-pi, pi]
      const Eigen::Vector2d q = lens.point(phi);
      polyline += (q - lens.point(-kPi + 2.0 * kPi * (i - 1) / n)).norm();
      const double sgn = phi < 0 ? -1.0 : 1.0;
      if (std::isfinite(R2) && R2 < 1e2 * r) {
        // upper arc centre (0, -R2 cos(theta/2)) (mirrored for the lower arc)
        const Eigen::Vector2d c(0.0, -sgn * R2 * std::cos(0.5 * th));
        maxdev_radius = std::max(maxdev_radius, std::abs((q - c).norm() - R2) / R2);
        const double alpha = std::atan2(sgn * (q.y() - c.y()), q.x());  // angle seen from the centre
        const double s = R2 * (alpha - (0.5 * kPi - 0.5 * th));         // arc length from the + tip
        maxdev_arclength = std::max(maxdev_arclength, std::abs(s - r * std::abs(phi)) / r);
      } else if (!std::isfinite(R2)) {
        maxdev_radius = std::max(maxdev_radius, std::abs(q.y()) / r);
        maxdev_arclength = std::max(maxdev_arclength, std::abs(q.x() - r * (0.5 * kPi - std::abs(phi))) / r);
      }
    }
    BOOST_TEST_MESSAGE("lens R2/R1 = " << R2 / r << ": thickness " << lens.thickness() << " m, half width "
                                       << lens.half_width() << " m");
    BOOST_TEST(maxdev_radius < 1e-12);
    BOOST_TEST(maxdev_arclength < 1e-12);
    BOOST_TEST(polyline == 2.0 * kPi * r, boost::test_tools::tolerance(1e-7));  // chord error only
  }
  // R2 = R1 is the identity
  const geometry::Lens circle = geometry::make_lens(r, {r, 0.0});
  BOOST_TEST(circle.is_circle());
  BOOST_TEST((circle.point(0.7) - Eigen::Vector2d(r * std::cos(0.7), r * std::sin(0.7))).norm() < 1e-18);
}

BOOST_AUTO_TEST_CASE(lens_from_gap) {
  const double r = 0.012;
  for (double gap : {1e-4, 5e-4, 3e-3, 0.02}) {
    const geometry::Lens lens = geometry::make_lens(r, {std::numeric_limits<double>::infinity(), gap});
    BOOST_TEST(lens.thickness() == gap, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(geometry::lens_thickness(r, geometry::lens_radius_for_thickness(r, gap)) == gap,
               boost::test_tools::tolerance(1e-12));
    BOOST_TEST(2.0 * lens.arc_radius() * (1.0 - std::cos(0.5 * lens.centre_angle())) == gap,
               boost::test_tools::tolerance(1e-9));
  }
  // a given R2 that is already thicker than the gap is kept
  const geometry::Lens thick = geometry::make_lens(r, {2.0 * r, 1e-4});
  BOOST_TEST(thick.arc_radius() == 2.0 * r, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(throws_with([&] { geometry::make_lens(r, {0.5 * r, 0.0}, "zfold.section"); },
                         "zfold.section.lens_radius"));
  BOOST_TEST(throws_with([&] { geometry::make_lens(r, {std::numeric_limits<double>::infinity(), 0.03}); },
                         "section.layer_gap"));
}

// ----------------------------------------------------------------------------------- Z-fold

BOOST_AUTO_TEST_CASE(zfold_identity_when_straight_and_unflattened) {
  const Mesh tube = make_tube(0.012, 0.3, 16, 60, {30});
  geometry::ZFoldParams p;
  p.length = 0.3;
  p.links = 3;
  p.fold_angles_deg = {180.0};
  p.section.lens_radius = p.radius;  // zero flattening
  const geometry::ZFold fold(p);
  double dmax = 0.0;
  for (const auto& x : tube.positions) dmax = std::max(dmax, (fold.map(x) - x).norm());
  BOOST_TEST(dmax < 1e-15);
}

BOOST_AUTO_TEST_CASE(zfold_paper_one_fold_tube_40deg) {
  const double r = 0.012, L = 0.2, gap = 5e-4;
  const Mesh tube = make_tube(r, L, 16, 100, {50});  // bulkhead at the fold line z = L/2
  geometry::ZFoldParams p;  // defaults: r = 12 mm, L = 200 mm, 2 links, 40 deg
  p.section.layer_gap = gap;
  const geometry::ZFold fold(p);
  const auto x = fold.apply(tube.positions);
  const double zk = fold.fold_positions().at(0), w = fold.zone_half_length();
  const double half = 0.5 * fold.bend_length(0), h = fold.lens().thickness();
  BOOST_TEST_MESSAGE("zfold 40 deg: lens thickness " << h << " m, bend radius " << fold.bend_radius()
                                                     << " m, bend length " << 2 * half << " m, zone half-length "
                                                     << w << " m");
  BOOST_TEST(h == gap, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(fold.bend_radius() == std::max(0.5 * h + gap, h / (2 * p.max_bend_strain)),
             boost::test_tools::tolerance(1e-14));

  // (a) rigid outside the fold zone: link 0 is the identity, link 1 keeps all pairwise distances
  std::vector<int> link0, link1;
  for (int i = 0; i < tube.num_nodes(); ++i) {
    const double z = tube.positions[i].z();
    if (z < zk - w) link0.push_back(i);
    if (z > zk + w) link1.push_back(i);
  }
  BOOST_TEST(link0.size() > 100u);
  BOOST_TEST(link1.size() > 100u);
  double d0 = 0.0, d1 = 0.0;
  for (int i : link0) d0 = std::max(d0, (x[i] - tube.positions[i]).norm());
  for (std::size_t a = 0; a < link1.size(); ++a)
    for (std::size_t b = a + 1; b < link1.size(); ++b) {
      const int i = link1[a], j = link1[b];
      d1 = std::max(d1, std::abs((x[i] - x[j]).norm() - (tube.positions[i] - tube.positions[j]).norm()));
    }
  BOOST_TEST(d0 < 1e-15);
  BOOST_TEST(d1 < 1e-12);

  // (b) edge strains: outside the fold zone (both nodes outside) < 1 % (in fact 0), report inside
  auto outside = [&](int i, int j) {
    return !fold.in_fold_zone(tube.positions[i].z()) && !fold.in_fold_zone(tube.positions[j].z());
  };
  const auto out = strains_where(tube, x, outside);
  const auto wall_in = strains_where(tube, x, [&](int i, int j) {
    return !outside(i, j) && std::hypot(tube.positions[i].x(), tube.positions[i].y()) > 0.99 * r &&
           std::hypot(tube.positions[j].x(), tube.positions[j].y()) > 0.99 * r;
  });
  const auto bend = strains_where(tube, x, [&](int i, int j) {
    return std::abs(tube.positions[i].z() - zk) <= half && std::abs(tube.positions[j].z() - zk) <= half &&
           std::hypot(tube.positions[i].x(), tube.positions[i].y()) > 0.99 * r &&
           std::hypot(tube.positions[j].x(), tube.positions[j].y()) > 0.99 * r;
  });
  const auto all = strains_where(tube, x, [](int, int) { return true; });
  BOOST_TEST_MESSAGE("zfold 40 deg edge strain: outside zone max " << out.max_abs << " (" << out.edges
                     << " edges); wall in zone max tension " << wall_in.max_tension << ", max compression "
                     << wall_in.max_compression << ", mean |e| " << wall_in.mean_abs << "; bend wall max |e| "
                     << bend.max_abs << "; all edges incl. caps/bulkhead max tension " << all.max_tension
                     << ", max compression " << all.max_compression);
  BOOST_TEST(out.edges > 500);
  BOOST_TEST(out.max_abs < 1e-12);
  BOOST_TEST(wall_in.max_abs < 0.06);
  BOOST_TEST(bend.max_abs <= p.max_bend_strain * (1 + 1e-9) + 0.01);  // bend + lens chord

  // folded axis length = L; axis = map of the axis nodes
  double len = 0.0;
  const int n = 200000;
  for (int i = 1; i <= n; ++i) len += (fold.axis_point(L * i / n) - fold.axis_point(L * (i - 1) / n)).norm();
  BOOST_TEST(len == L, boost::test_tools::tolerance(1e-9));
  for (double z : {0.0, 0.05, zk, 0.13, L})
    BOOST_TEST((fold.map(Vec3(0, 0, z)) - fold.axis_point(z)).norm() < 1e-15);

  // included angle between the two link axes (from mapped axis points of the rigid parts)
  const Vec3 da = fold.map(Vec3(0, 0, 0.0)) - fold.map(Vec3(0, 0, 0.01));
  const Vec3 db = fold.map(Vec3(0, 0, L)) - fold.map(Vec3(0, 0, L - 0.01));
  BOOST_TEST(std::abs(included_angle(da, db) - deg(40.0)) < 1e-9);

  // (c) no interpenetration: link 0 material stays on its side of the bisector plane by >= gap/2
  // cos(theta/2) (bend material: on its side), link 1 material on the other side
  const Vec3 m = (db.normalized() - da.normalized()).normalized();  // toward link 1
  const Vec3 C = fold.axis_point(zk);
  const double need = 0.5 * gap * std::cos(deg(20.0));
  double worst0 = 1e9, worst1 = 1e9, worst_bend = 1e9;
  for (int i = 0; i < tube.num_nodes(); ++i) {
    const double z = tube.positions[i].z(), sd = (x[i] - C).dot(m);
    if (z < zk - half) worst0 = std::min(worst0, -sd);
    else if (z > zk + half) worst1 = std::min(worst1, sd);
    else if (z < zk) worst_bend = std::min(worst_bend, -sd);
    else if (z > zk) worst_bend = std::min(worst_bend, sd);
  }
  BOOST_TEST_MESSAGE("zfold 40 deg clearance to the bisector: link0 " << worst0 << " m, link1 " << worst1
                                                                      << " m, bend " << worst_bend << " m (need "
                                                                      << need << ")");
  BOOST_TEST(worst0 >= need * (1 - 1e-9));
  BOOST_TEST(worst1 >= need * (1 - 1e-9));
  BOOST_TEST(worst_bend >= -1e-15);

  // the bulkhead at the fold line lies flat inside the folded section (plane of the bend middle)
  const Vec3 T = fold.axis_tangent(zk);
  const Vec3 N = T.cross(fold.hinge_direction());
  double off_plane = 0.0, v_max = 0.0;
  for (int i = 0; i < tube.num_nodes(); ++i)
    if (std::abs(tube.positions[i].z() - zk) < 1e-12) {
      off_plane = std::max(off_plane, std::abs((x[i] - C).dot(T)));
      v_max = std::max(v_max, std::abs((x[i] - C).dot(N)));
    }
  BOOST_TEST(off_plane < 1e-15);
  BOOST_TEST(v_max <= 0.5 * h * (1 + 1e-12));
}

BOOST_AUTO_TEST_CASE(zfold_three_links_alternate) {
  const double r = 0.012, L = 0.6;
  const Mesh tube = make_tube(r, L, 16, 150);
  geometry::ZFoldParams p;
  p.length = L;
  p.links = 3;
  p.fold_angles_deg = {40.0, 60.0};
  p.section.layer_gap = 5e-4;
  const geometry::ZFold fold(p);
  const auto x = fold.apply(tube.positions);
  auto P = [&](double z) { return fold.map(Vec3(0, 0, z)); };
  const double z1 = L / 3, z2 = 2 * L / 3;
  // link directions away from each hinge
  const Vec3 a0 = P(0.0) - P(0.01), a1 = P(z1 + 0.09) - P(z1 + 0.08);
  const Vec3 b1 = P(z2 - 0.09) - P(z2 - 0.08), b2 = P(L) - P(L - 0.01);
  BOOST_TEST(std::abs(included_angle(a0, a1) - deg(40.0)) < 1e-9);
  BOOST_TEST(std::abs(included_angle(b1, b2) - deg(60.0)) < 1e-9);
  // Z pattern: the two folds turn in opposite senses about the hinge axis
  const Vec3 e = fold.hinge_direction();
  const double t1 = (-a0).cross(a1).dot(e), t2 = (-b1).cross(b2).dot(e);
  BOOST_TEST(t1 * t2 < 0.0);
  // link 1 (between the zones) rigid
  std::vector<int> mid;
  for (int i = 0; i < tube.num_nodes(); ++i)
    if (!fold.in_fold_zone(tube.positions[i].z()) && tube.positions[i].z() > z1 && tube.positions[i].z() < z2)
      mid.push_back(i);
  BOOST_TEST(mid.size() > 50u);
  double d = 0.0;
  for (std::size_t a = 0; a < mid.size(); ++a)
    for (std::size_t b = a + 1; b < mid.size(); ++b)
      d = std::max(d, std::abs((x[mid[a]] - x[mid[b]]).norm() -
                               (tube.positions[mid[a]] - tube.positions[mid[b]]).norm()));
  BOOST_TEST(d < 1e-12);
  double len = 0.0;
  for (int i = 1; i <= 200000; ++i) len += (fold.axis_point(L * i / 200000) - fold.axis_point(L * (i - 1) / 200000)).norm();
  BOOST_TEST(len == L, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(zfold_invalid_input_names_the_key) {
  geometry::ZFoldParams p;
  p.links = 3;
  p.length = 0.6;
  p.fold_angles_deg = {40.0, 200.0};
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); },
                         "zfold.fold_angles_deg[1]: 200 deg is out of range (0, 180]"));
  p.fold_angles_deg = {40.0, 40.0, 40.0};
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); }, "zfold.fold_angles_deg: 3 values given"));
  p.fold_angles_deg = {40.0};
  p.fold_positions = {0.3, 0.2};
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); }, "zfold.fold_positions[1]"));
  p.fold_positions = {};
  p.radius = -1.0;
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); }, "zfold.radius"));
  p.radius = 0.012;
  p.section.lens_radius = 0.005;
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); }, "zfold.section.lens_radius"));
  p.section.lens_radius = std::numeric_limits<double>::infinity();
  p.section.layer_gap = 5e-4;
  p.flatten_half_length = 0.02;  // too short a transition at 40 deg: the circular parts collide
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); }, "zfold.flatten_half_length"));
  p.flatten_half_length = 0.0;
  p.bend_radius = 1e-4;  // below half the thickness plus half the gap
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); }, "zfold.bend_radius"));
  p.bend_radius = -1.0;
  p.fold_angles_deg = {5.0};  // accordion: links 0 and 2 (circular sections) would intersect
  BOOST_TEST(throws_with([&] { geometry::ZFold f(p); }, "zfold."));
}

// ------------------------------------------------------------------------------- curve fold

BOOST_AUTO_TEST_CASE(curve_fold_log_spiral) {
  const double r = 0.012, L = 1.0;
  geometry::CurveFoldParams p;
  p.radius = r;
  p.length = L;
  p.a = 0.05;
  p.b = 0.03;
  p.section.layer_gap = 5e-4;
  const geometry::CurveFold fold(p);
  BOOST_TEST_MESSAGE("curve fold: theta_max " << fold.theta_max() << " rad (" << fold.theta_max() / (2 * kPi)
                                              << " turns), min turn spacing " << fold.min_turn_spacing() << " m");
  // inlet fixed at the origin with tangent +z, at the outer end
  BOOST_TEST(fold.axis_point(0.0).norm() < 1e-14);
  const Vec3 t0 = (fold.axis_point(1e-7) - fold.axis_point(0.0)) / 1e-7;
  BOOST_TEST((t0 - Vec3::UnitZ()).norm() < 1e-6);
  BOOST_TEST((fold.axis_point(0.0) - fold.centre()).norm() > (fold.axis_point(L) - fold.centre()).norm());
  // arc length of the folded axis (mapped axis nodes) = L
  double len = 0.0;
  const int n = 200000;
  Vec3 prev = fold.map(Vec3(0, 0, 0));
  for (int i = 1; i <= n; ++i) {
    const Vec3 q = fold.map(Vec3(0, 0, L * i / n));
    len += (q - prev).norm();
    prev = q;
  }
  BOOST_TEST(len == L, boost::test_tools::tolerance(1e-6));
  // axis points lie on rho = b e^{a theta}, with the spiral arc length from theta = 0 equal to L - z
  const double a = p.a, b = p.b;
  double dev_rho = 0.0, dev_angle = 0.0, dev_s = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double z = L * i / 1000;
    const Vec3 d = fold.map(Vec3(0, 0, z)) - fold.centre();
    const double rho = d.norm(), ang = std::atan2(d.dot(fold.plane_y()), d.dot(fold.plane_x()));
    const double th = std::log(rho / b) / a;  // theta from the radius
    dev_angle = std::max(dev_angle, std::abs(std::remainder(ang - th, 2 * kPi)));
    dev_s = std::max(dev_s, std::abs(b * std::sqrt(1 + a * a) / a * std::expm1(a * th) - (L - z)) / L);
    dev_rho = std::max(dev_rho, std::abs(d.dot(fold.hinge_direction())));  // in the spiral plane
  }
  BOOST_TEST(dev_angle < 1e-9);
  BOOST_TEST(dev_s < 1e-12);
  BOOST_TEST(dev_rho < 1e-15);
  // tube strains (tape bent around the spiral + lens chords)
  const Mesh tube = make_tube(r, L, 16, 250);
  const auto x = fold.apply(tube.positions);
  const auto wall = strains_where(tube, x, [&](int i, int j) {
    return std::hypot(tube.positions[i].x(), tube.positions[i].y()) > 0.99 * r &&
           std::hypot(tube.positions[j].x(), tube.positions[j].y()) > 0.99 * r;
  });
  BOOST_TEST_MESSAGE("curve fold wall edge strain: max tension " << wall.max_tension << ", max compression "
                                                                 << wall.max_compression << ", mean |e| "
                                                                 << wall.mean_abs);
  BOOST_TEST(wall.max_abs < 0.05);
  // successive turns: every wall node is farther than the layer gap from the axis of the next turn
  // (coarse check: radial distance between turns at the same polar angle)
  BOOST_TEST(fold.min_turn_spacing() >= fold.lens().thickness() + p.section.layer_gap);
}

BOOST_AUTO_TEST_CASE(curve_fold_invalid_a_names_the_key) {
  geometry::CurveFoldParams p;
  p.length = 1.0;
  p.b = 0.03;
  p.section.layer_gap = 5e-4;
  p.a = 0.005;  // turn spacing 0.96 mm < thickness 0.5 mm + gap 0.5 mm
  BOOST_TEST(throws_with([&] { geometry::CurveFold f(p); }, "curvefold.a: "));
  BOOST_TEST(throws_with([&] { geometry::CurveFold f(p); }, "the spiral's turns would overlap"));
  p.a = -0.1;
  BOOST_TEST(throws_with([&] { geometry::CurveFold f(p); }, "curvefold.a"));
  p.a = 0.05;
  p.b = 0.0;
  BOOST_TEST(throws_with([&] { geometry::CurveFold f(p); }, "curvefold.b"));
}

// ------------------------------------------------------------------------------- torus fold

BOOST_AUTO_TEST_CASE(torus_fold_points_eq39_40) {
  for (int n : {4, 6, 12, 24})
    for (double th : {0.0, 30.0, 60.0}) {
      geometry::TorusFoldParams p;
      p.links = n;
      p.fold_angle_deg = th;
      p.tube_radius = 0.05;
      const geometry::TorusFold fold(p);
      const double R = p.axis_radius, L = 2 * kPi * R / n;
      const double rc = L * std::cos(deg(th)) / (2 * std::sin(kPi / n)), Lxz = L * std::sin(deg(th));
      const auto P = fold.fold_points();
      BOOST_TEST(P.size() == static_cast<std::size_t>(n + 1));
      for (int k = 0; k <= n; ++k) {
        const double phi = 2 * kPi * k / n;
        const Vec3 expect(rc * std::cos(phi), rc * std::sin(phi), (k % 2 ? -0.5 : 0.5) * Lxz);
        BOOST_TEST((P[k] - expect).norm() < 1e-12);
      }
      BOOST_TEST((P[n] - P[0]).norm() < 1e-12);  // closes
      for (int k = 0; k < n; ++k) BOOST_TEST((P[k + 1] - P[k]).norm() == L, boost::test_tools::tolerance(1e-12));
    }
}

BOOST_AUTO_TEST_CASE(torus_fold_strain_R18_r01) {
  const double R = 1.8, r = 0.1;  // r not given in the paper: 0.1 m assumed
  const int n = 12, nt = 96, np = 16;
  const Mesh torus = make_torus(R, r, nt, np);
  for (double th : {0.0, 30.0, 60.0}) {
    for (bool flat : {false, true}) {
      geometry::TorusFoldParams p;
      p.axis_radius = R;
      p.tube_radius = r;
      p.links = n;
      p.fold_angle_deg = th;
      p.flatten = flat;
      p.section.layer_gap = 0.01;
      const geometry::TorusFold fold(p);
      const auto x = fold.apply(torus.positions);
      const auto s = strains_where(torus, x, [](int, int) { return true; });
      BOOST_TEST_MESSAGE("torus R=1.8 r=0.1 n=12 theta=" << th << (flat ? " lens(gap 10 mm)" : " circle")
                         << ": max |e| " << s.max_abs << " (tension " << s.max_tension << ", compression "
                         << s.max_compression << "), mean |e| " << s.mean_abs);
      // circle: the mitre stretches the outer side of every turn (grows with theta, reported only);
      // lens with tips on the hinges: small tension, large compression only in hoop chords across
      // the lens tips (slack in a tension-field membrane)
      if (!flat && th == 0.0) BOOST_TEST(s.max_abs < 0.08);
      if (flat) BOOST_TEST(s.max_tension < 0.10);
      // the axis circle maps onto the polygon with arc length kept (fraction along the link)
      const auto P = fold.fold_points();
      for (int k = 0; k < n; ++k)
        for (double f : {0.0, 0.25, 0.5, 0.9}) {
          const double psi = 2 * kPi * (k + f) / n;
          const Vec3 q = fold.map(Vec3(R * std::cos(psi), R * std::sin(psi), 0.0));
          BOOST_TEST((q - (P[k] + f * (P[k + 1] - P[k]))).norm() < 1e-12);
        }
      // continuous across the mitre planes
      for (int k = 0; k < n; ++k) {
        const double psi = 2 * kPi * k / n;
        for (double chi : {0.3, 2.0, 4.0}) {
          auto node = [&](double ps) {
            return Vec3((R + r * std::cos(chi)) * std::cos(ps), (R + r * std::cos(chi)) * std::sin(ps),
                        r * std::sin(chi));
          };
          BOOST_TEST((fold.map(node(psi - 1e-12)) - fold.map(node(psi + 1e-12))).norm() < 1e-9);
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(torus_invalid_links) {
  geometry::TorusFoldParams p;
  p.links = 7;
  BOOST_TEST(throws_with([&] { geometry::TorusFold f(p); }, "torusfold.links: 7 is odd"));
  p.links = 2;
  BOOST_TEST(throws_with([&] { geometry::TorusFold f(p); }, "torusfold.links: 2 is < 3"));
  p.links = 12;
  p.fold_angle_deg = 90.0;
  BOOST_TEST(throws_with([&] { geometry::TorusFold f(p); }, "torusfold.fold_angle_deg"));
  p.fold_angle_deg = 60.0;
  p.tube_radius = 2.0;
  BOOST_TEST(throws_with([&] { geometry::TorusFold f(p); }, "torusfold.tube_radius"));
}

// --------------------------------------------------------------------------- reflector fold

BOOST_AUTO_TEST_CASE(reflector_fold_canopy_and_envelope) {
  const double D = 6.0, f = 7.5;
  const Bag bag = make_bag(D, f, 8, 48, 0.3, +1.0);  // canopy above the reflector
  geometry::ReflectorFoldParams p;  // 24 gores, radius ratio 0.5, 3 parallel bands
  const geometry::ReflectorFold fold(p);
  const auto x = fold.apply(bag.mesh.positions);
  BOOST_TEST_MESSAGE("reflector: valley/mountain crease elevation " << fold.valley_elevation() * 180 / kPi
                     << " / " << fold.mountain_elevation() * 180 / kPi << " deg, band height " << fold.band_height()
                     << " m, envelope radius " << fold.envelope_radius() << " m");
  // canopy = folded reflector point of the same (rho, psi) + 1 mm in z (canopy above: order kept)
  BOOST_TEST(fold.canopy_side(bag.mesh.positions) == 1);
  double dev = 0.0;
  for (int i : bag.canopy_nodes) {
    const Vec3& q = bag.mesh.positions[i];
    BOOST_TEST(!fold.is_reflector_node(q));
    const Vec3 rp = fold.reflector_point(std::hypot(q.x(), q.y()), std::atan2(q.y(), q.x()));
    dev = std::max(dev, (x[i] - rp - Vec3(0, 0, 1e-3)).norm());
  }
  BOOST_TEST(dev < 1e-15);
  // the paper's literal "1 mm smaller z"
  geometry::ReflectorFoldParams pl = p;
  pl.canopy_side = -1;
  const auto xl = geometry::ReflectorFold(pl).apply(bag.mesh.positions);
  double devl = 0.0;
  for (int i : bag.canopy_nodes) {
    const Vec3& q = bag.mesh.positions[i];
    const Vec3 rp = fold.reflector_point(std::hypot(q.x(), q.y()), std::atan2(q.y(), q.x()));
    devl = std::max(devl, (xl[i] - rp + Vec3(0, 0, 1e-3)).norm());
  }
  BOOST_TEST(devl < 1e-15);
  // envelope radius < reference radius (= radius_ratio * D/2)
  double env = 0.0, zmin = 1e9, zmax = -1e9;
  for (const auto& q : x) {
    env = std::max(env, std::hypot(q.x(), q.y()));
    zmin = std::min(zmin, q.z());
    zmax = std::max(zmax, q.z());
  }
  BOOST_TEST_MESSAGE("reflector folded: envelope radius " << env << " m, height " << zmax - zmin << " m");
  BOOST_TEST(env <= 0.5 * D * p.radius_ratio * (1 + 1e-12));
  BOOST_TEST(env < 0.5 * D);
  // reflector strains: never tensile (development + isometric pleats and reflections)
  std::set<int> refl(bag.reflector_nodes.begin(), bag.reflector_nodes.end());
  const auto sr = strains_where(bag.mesh, x, [&](int i, int j) { return refl.count(i) && refl.count(j); });
  BOOST_TEST_MESSAGE("reflector edge strain: max tension " << sr.max_tension << ", max compression "
                                                           << sr.max_compression << ", mean |e| " << sr.mean_abs);
  BOOST_TEST(sr.max_tension < 1e-12);
  // folded layers do not cross: reflector alone, and reflector against canopy (brute force)
  double cos_min = 1.0;  // steepest folded reflector facet
  for (int t : bag.reflector_triangles) {
    const auto& tr = bag.mesh.triangles[t];
    const Vec3 nrm = (x[tr[1]] - x[tr[0]]).cross(x[tr[2]] - x[tr[0]]).normalized();
    cos_min = std::min(cos_min, std::abs(nrm.z()));
  }
  const double d_rr = min_nonadjacent_distance(bag.mesh, x, bag.reflector_nodes, bag.reflector_triangles);
  const double d_cr = std::min(
      min_nonadjacent_distance(bag.mesh, x, bag.canopy_nodes, bag.reflector_triangles),
      min_nonadjacent_distance(bag.mesh, x, bag.reflector_nodes, bag.canopy_triangles));
  BOOST_TEST_MESSAGE("reflector non-adjacent distances: reflector-reflector " << d_rr << " m, canopy-reflector "
                     << d_cr << " m (steepest facet |n_z| " << cos_min << ")");
  BOOST_TEST(d_rr > 5e-3);
  BOOST_TEST(d_cr >= 0.99e-3 * cos_min);
}

BOOST_AUTO_TEST_CASE(reflector_canopy_below_and_invalid) {
  const Bag bag = make_bag(6.0, 7.5, 4, 24, 0.3, -1.0);  // canopy below the reflector
  geometry::ReflectorFoldParams p;
  p.gores = 12;
  p.radius_ratio = 0.7;
  const geometry::ReflectorFold fold(p);
  BOOST_TEST(fold.canopy_side(bag.mesh.positions) == -1);
  const auto x = fold.apply(bag.mesh.positions);
  for (int i : bag.canopy_nodes) {
    const Vec3& q = bag.mesh.positions[i];
    const Vec3 rp = fold.reflector_point(std::hypot(q.x(), q.y()), std::atan2(q.y(), q.x()));
    BOOST_TEST((x[i] - rp + Vec3(0, 0, 1e-3)).norm() < 1e-15);
  }
  p.gores = 7;
  BOOST_TEST(throws_with([&] { geometry::ReflectorFold f(p); }, "reflectorfold.gores"));
  p.gores = 12;
  p.radius_ratio = 0.5;  // 12 gores cannot gather a parallel to half its radius (gamma_m -> 90 deg)
  BOOST_TEST(throws_with([&] { geometry::ReflectorFold f(p); }, "reflectorfold.radius_ratio"));
  p.gores = 24;
  p.radius_ratio = 1.2;
  BOOST_TEST(throws_with([&] { geometry::ReflectorFold f(p); }, "reflectorfold.radius_ratio"));
  p.radius_ratio = 0.02;
  p.gores = 4;
  BOOST_TEST(throws_with([&] { geometry::ReflectorFold f(p); }, "reflectorfold.radius_ratio"));
  p.radius_ratio = 0.5;
  p.gores = 24;
  std::vector<Vec3> outside = {Vec3(3.5, 0, 0.4)};
  BOOST_TEST(throws_with([&] { geometry::ReflectorFold(p).apply(outside); }, "reflectorfold.positions[0]"));
}

BOOST_AUTO_TEST_SUITE_END()
