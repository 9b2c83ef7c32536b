#include "geometry/antenna.hpp"

#include "geometry/components.hpp"
#include "geometry/folding.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace geometry {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double x) {
  std::ostringstream s;
  s.precision(8);
  s << x;
  return s.str();
}

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw std::invalid_argument("antenna." + key + ": " + what);
}

void require_positive(double v, const std::string& key) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(key, num(v) + " must be finite and > 0");
}

std::vector<int> range(int a, int b) {
  std::vector<int> v(b - a);
  std::iota(v.begin(), v.end(), a);
  return v;
}

std::vector<int> shifted(const std::vector<int>& v, int off) {
  std::vector<int> out;
  out.reserve(v.size());
  for (int i : v) out.push_back(i + off);
  return out;
}

// Appends `part` (nodes at `positions`) to `mesh`; returns its index range.
ComponentRange append(Mesh& mesh, const Mesh& part, const std::vector<Vec3>& positions) {
  ComponentRange c;
  c.node_begin = mesh.num_nodes();
  c.triangle_begin = mesh.num_triangles();
  mesh.positions.insert(mesh.positions.end(), positions.begin(), positions.end());
  for (const auto& t : part.triangles)
    mesh.triangles.push_back({t[0] + c.node_begin, t[1] + c.node_begin, t[2] + c.node_begin});
  c.node_end = mesh.num_nodes();
  c.triangle_end = mesh.num_triangles();
  return c;
}

Compartment shifted(const Compartment& c, int off) {
  Compartment out;
  out.triangles = shifted(c.triangles, off);
  out.sign = c.sign;
  return out;
}

std::vector<int> sorted_unique(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// Strut tube in its local frame: make_open_tube_structured, + cap fans if closed.
Mesh strut_mesh(const AntennaParams& p) {
  Mesh m = make_open_tube_structured(p.strut_radius, p.strut_length, p.strut_parts + 1,
                                     p.strut_sectors);
  if (p.closed_struts) {
    const int s = p.strut_sectors, last = p.strut_parts * s;
    const int c0 = m.num_nodes();
    m.positions.emplace_back(0.0, 0.0, 0.0);
    const int c1 = m.num_nodes();
    m.positions.emplace_back(0.0, 0.0, p.strut_length);
    const int t0 = m.num_triangles();
    for (int i = 0; i < s; ++i) {
      const int a = i, b = (i + 1) % s;
      m.triangles.push_back({c0, b, a});                // normal -z
      m.triangles.push_back({c1, last + a, last + b});  // normal +z
    }
    m.element_groups["caps"] = range(t0, m.num_triangles());
    m.compartments["c0"] = make_compartment(m, range(0, m.num_triangles()));
    m.node_groups["start_rim"].push_back(c0);  // the cap centre is fixed with the start ring
    m.node_groups["start_rim"] = sorted_unique(m.node_groups["start_rim"]);
  }
  return m;
}

}  // namespace

double torus_axis_radius_from_diameters(double outer_diameter, double inner_diameter) {
  return 0.25 * (outer_diameter + inner_diameter);
}
double torus_minor_radius_from_diameters(double outer_diameter, double inner_diameter) {
  return 0.25 * (outer_diameter - inner_diameter);
}

Antenna make_antenna(const AntennaParams& p) {
  require_positive(p.aperture_diameter, "aperture_diameter");
  require_positive(p.focal_length, "focal_length");
  require_positive(p.torus_axis_radius, "torus_axis_radius");
  require_positive(p.torus_minor_radius, "torus_minor_radius");
  require_positive(p.strut_length, "strut_length");
  require_positive(p.strut_radius, "strut_radius");
  require_positive(p.hub_radius, "hub_radius");
  if (!(p.strut_torus_gap >= 0.0) || !std::isfinite(p.strut_torus_gap))
    fail("strut_torus_gap", num(p.strut_torus_gap) + " m must be finite and >= 0");
  if (p.strut_parts < 1) fail("strut_parts", std::to_string(p.strut_parts) + " must be >= 1");
  const double R = p.torus_axis_radius, r = p.torus_minor_radius, a = 0.5 * p.aperture_diameter;
  if (!(a < R - r))
    fail("torus_axis_radius",
         num(R) + " m: the aperture radius D/2 = " + num(a) + " m does not fit inside the torus "
         "(inner radius R - r = " + num(R - r) + " m); the paper's reported diameters imply R = " +
             num(torus_axis_radius_from_diameters(paper_torus_outer_diameter,
                                                  paper_torus_inner_diameter)) + " m");
  const double reach = p.strut_length + r + p.strut_torus_gap;
  if (!(reach > R - p.hub_radius))
    fail("strut_length", num(p.strut_length) + " m cannot reach the torus from the hub");

  Antenna ant;
  ant.params = p;
  Mesh& mesh = ant.mesh;
  const double h = p.aperture_diameter * p.aperture_diameter / (16.0 * p.focal_length);
  ant.rim_height = h;

  // --- lens (reflector + canopy)
  const Mesh lens = make_reflector_structured(p.aperture_diameter, p.focal_length,
                                              p.canopy_focal_length, p.reflector_rings,
                                              p.reflector_sectors);
  const ComponentRange cl = append(mesh, lens, lens.positions);
  ant.components["lens"] = cl;
  mesh.element_groups["reflector"] = lens.element_groups.at("reflector");
  mesh.element_groups["canopy"] = lens.element_groups.at("canopy");
  mesh.element_groups["lens"] = range(cl.triangle_begin, cl.triangle_end);
  mesh.compartments["lens"] = lens.compartments.at("c0");
  mesh.node_groups["reflector_rim"] = lens.node_groups.at("rim");
  mesh.node_groups["reflector_centre"] = lens.node_groups.at("reflector_centre");
  mesh.node_groups["canopy_centre"] = lens.node_groups.at("canopy_centre");

  // --- torus, axis circle in the rim plane z = h
  const Mesh torus = make_torus_structured(R, r, p.torus_n_major, p.torus_n_minor);
  std::vector<Vec3> tp = torus.positions;
  for (auto& x : tp) x.z() += h;
  const ComponentRange ct = append(mesh, torus, tp);
  ant.components["torus"] = ct;
  mesh.element_groups["torus"] = range(ct.triangle_begin, ct.triangle_end);
  mesh.compartments["torus"] = shifted(torus.compartments.at("c0"), ct.triangle_begin);

  // --- cables: rim node at azimuth psi <-> innermost torus node of the ring at the same azimuth
  {
    const auto& rim = lens.node_groups.at("rim");
    std::vector<int> cr, ctn;
    for (int v : rim) {
      const Vec3& x = lens.positions[v];
      int best = -1;
      double dbest = 1e300;
      for (int i = 0; i < torus.num_nodes(); ++i) {
        const double d = (tp[i] - Vec3(x.x(), x.y(), h)).norm();
        if (d < dbest) dbest = d, best = i;
      }
      ant.cable_pairs.push_back({cl.node_begin + v, ct.node_begin + best});
      cr.push_back(cl.node_begin + v);
      ctn.push_back(ct.node_begin + best);
    }
    mesh.node_groups["cable_reflector"] = sorted_unique(cr);
    mesh.node_groups["cable_torus"] = sorted_unique(ctn);
  }

  // --- struts
  const double dist_xy = R - p.hub_radius;
  const double z_apex = h + std::sqrt(reach * reach - dist_xy * dist_xy);
  ant.apex = Vec3(0.0, 0.0, z_apex);
  const Mesh strut = strut_mesh(p);
  std::vector<int> apex_nodes, all_struts;
  for (int k = 0; k < 3; ++k) {
    const double phi = p.strut_phase_deg * kPi / 180.0 + 2.0 * kPi * k / 3.0;
    const Vec3 er(std::cos(phi), std::sin(phi), 0.0), et(-std::sin(phi), std::cos(phi), 0.0);
    const Vec3 S = p.hub_radius * er + Vec3(0.0, 0.0, z_apex);
    const Vec3 P = R * er + Vec3(0.0, 0.0, h);
    const Vec3 d = (P - S).normalized();
    StrutFrame f;
    f.origin = S;
    f.axes.col(2) = d;
    f.axes.col(1) = et;
    f.axes.col(0) = et.cross(d);
    ant.strut_frames.push_back(f);
    ant.strut_start.push_back(S);
    ant.strut_end.push_back(S + p.strut_length * d);
    std::vector<Vec3> x;
    for (const auto& y : strut.positions) x.push_back(f.to_world(y));
    const ComponentRange cs = append(mesh, strut, x);
    const std::string name = "strut_" + std::to_string(k);
    ant.components[name] = cs;
    mesh.element_groups[name] = range(cs.triangle_begin, cs.triangle_end);
    const auto start = shifted(strut.node_groups.at("start_rim"), cs.node_begin);
    mesh.node_groups[name + "_start"] = start;
    mesh.node_groups[name + "_end"] = shifted(strut.node_groups.at("end_rim"), cs.node_begin);
    apex_nodes.insert(apex_nodes.end(), start.begin(), start.end());
    if (p.closed_struts) mesh.compartments[name] = shifted(strut.compartments.at("c0"), cs.triangle_begin);
    const auto tri = range(cs.triangle_begin, cs.triangle_end);
    all_struts.insert(all_struts.end(), tri.begin(), tri.end());
  }
  mesh.node_groups["apex"] = sorted_unique(apex_nodes);
  mesh.element_groups["struts"] = all_struts;
  return ant;
}

// ------------------------------------------------------------------------------------ stowing

StowedAntenna stow_antenna(const Antenna& ant, const AntennaStowParams& s) {
  const AntennaParams& p = ant.params;
  const Mesh& mesh = ant.mesh;
  StowedAntenna out;
  out.positions = mesh.positions;
  auto& x = out.positions;

  // --- struts: ZFold in each strut's local frame (link 0, with the apex ring, does not move)
  ZFoldParams zp;
  zp.radius = p.strut_radius;
  zp.length = p.strut_length;
  zp.links = p.strut_parts;
  zp.fold_angles_deg = {s.strut_fold_angle_deg};
  zp.section.layer_gap = s.strut_layer_gap;
  zp.bend_radius = s.strut_bend_radius;
  zp.tip_azimuth_deg = 0.0;  // lens tips on the local x axis (mesh nodes at azimuth 0 and 180)
  zp.first_direction = s.strut_first_direction;
  const ZFold zfold(zp);
  double strut_zmin = 1e300, strut_zmax = -1e300;
  for (int k = 0; k < 3; ++k) {
    const ComponentRange& c = ant.components.at("strut_" + std::to_string(k));
    const StrutFrame& f = ant.strut_frames[k];
    for (int i = c.node_begin; i < c.node_end; ++i) {
      x[i] = f.to_world(zfold.map(f.to_local(mesh.positions[i])));
      strut_zmin = std::min(strut_zmin, x[i].z());
      strut_zmax = std::max(strut_zmax, x[i].z());
    }
  }

  // --- lens: ReflectorFold in the reference frame, then moved below the strut stacks
  {
    ReflectorFoldParams rp;
    rp.aperture_diameter = p.aperture_diameter;
    rp.focal_length = p.focal_length;
    rp.gores = s.reflector_gores;
    rp.radius_ratio = s.reflector_radius_ratio;
    rp.phase_deg = s.reflector_phase_deg;
    rp.parallel_folds = s.reflector_parallel_folds;
    rp.canopy_gap = s.canopy_gap;
    const ReflectorFold rf(rp);
    const ComponentRange& c = ant.components.at("lens");
    const std::vector<Vec3> ref(mesh.positions.begin() + c.node_begin,
                                mesh.positions.begin() + c.node_end);
    const std::vector<Vec3> folded = rf.apply(ref);
    double zmax = -1e300;
    for (const auto& y : folded) zmax = std::max(zmax, y.z());
    out.reflector_shift_z = strut_zmin - s.reflector_clearance - zmax;
    for (std::size_t i = 0; i < folded.size(); ++i)
      x[c.node_begin + i] = folded[i] + Vec3(0.0, 0.0, out.reflector_shift_z);
  }

  // --- torus: TorusFold about its own centre, then centred vertically on the package
  {
    TorusFoldParams tp;
    tp.axis_radius = p.torus_axis_radius;
    tp.tube_radius = p.torus_minor_radius;
    tp.links = s.torus_links;
    tp.fold_angle_deg = s.torus_fold_angle_deg;
    tp.flatten = s.torus_flatten;
    tp.section.layer_gap = s.torus_layer_gap;
    const TorusFold tf(tp);
    const ComponentRange& c = ant.components.at("torus");
    std::vector<Vec3> ref(mesh.positions.begin() + c.node_begin, mesh.positions.begin() + c.node_end);
    for (auto& y : ref) y.z() -= ant.rim_height;
    const std::vector<Vec3> folded = tf.apply(ref);
    double zmin = 1e300, zmax = -1e300;
    for (const auto& y : folded) zmin = std::min(zmin, y.z()), zmax = std::max(zmax, y.z());
    double bottom = 1e300;
    for (int i = 0; i < mesh.num_nodes(); ++i)
      if (i < c.node_begin || i >= c.node_end) bottom = std::min(bottom, x[i].z());
    const double centre = 0.5 * (bottom + strut_zmax);
    out.torus_shift_z = centre - 0.5 * (zmin + zmax);
    for (std::size_t i = 0; i < folded.size(); ++i)
      x[c.node_begin + i] = folded[i] + Vec3(0.0, 0.0, out.torus_shift_z);
  }

  // --- envelope
  out.envelope_bottom = 1e300;
  out.envelope_top = -1e300;
  for (const auto& [name, c] : ant.components) {
    std::array<double, 3> e = {0.0, 1e300, -1e300};
    for (int i = c.node_begin; i < c.node_end; ++i) {
      e[0] = std::max(e[0], std::hypot(x[i].x(), x[i].y()));
      e[1] = std::min(e[1], x[i].z());
      e[2] = std::max(e[2], x[i].z());
    }
    out.component_envelope[name] = e;
    out.envelope_radius = std::max(out.envelope_radius, e[0]);
    out.envelope_bottom = std::min(out.envelope_bottom, e[1]);
    out.envelope_top = std::max(out.envelope_top, e[2]);
  }
  return out;
}

}  // namespace geometry
