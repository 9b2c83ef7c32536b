#include "apps/scene.hpp"

#include "apps/gas_scene.hpp"
#include "apps/json_section.hpp"
#include "errors/parameter_error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

MeshSpec parse_mesh_section(Section& m) {
  MeshSpec spec;
  spec.shape = m.text("shape", "", true);
  static const std::set<std::string> shapes = {"disc", "capped_cylinder", "sphere", "tube", "torus", "reflector", "file"};
  if (!shapes.count(spec.shape))
    m.fail("shape", "\"" + spec.shape + "\" is not a shape (disc, capped_cylinder, sphere, tube, torus, reflector, file)");
  if (spec.shape == "file") {
    // A triangle mesh of the user's (.msh, read by geometry::read_msh): physical surfaces are
    // element groups, physical curves node groups. The path is relative to the scene's folder.
    const std::string name = m.text("file", "", true);
    if (name.empty()) m.fail("file", "must name a .msh file");
    fs::path path(name);
    if (path.is_relative()) path = fs::path(m.file()).parent_path() / path;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) m.fail("file", "\"" + path.string() + "\" is not a readable file");
    spec.file = fs::absolute(path).lexically_normal().string();
    m.finish();
    return spec;
  }
  spec.preset = m.text("preset", "");
  if (!spec.preset.empty() && spec.preset != "paper") m.fail("preset", "\"" + spec.preset + "\" is not a preset (paper)");
  const bool paper = spec.preset == "paper";
  if (paper && spec.shape != "tube" && spec.shape != "torus" && spec.shape != "reflector")
    m.fail("preset", "the paper preset exists for tube, torus and reflector");
  if (spec.shape == "torus") {
    spec.major_radius = m.required_number("major_radius");
    require_positive(m, "major_radius", spec.major_radius);
    spec.minor_radius = m.required_number("minor_radius");
    require_positive(m, "minor_radius", spec.minor_radius);
    if (!(spec.minor_radius < spec.major_radius)) m.fail("minor_radius", "must be below major_radius");
  } else if (spec.shape == "reflector") {
    spec.aperture_diameter = m.required_number("aperture_diameter");
    require_positive(m, "aperture_diameter", spec.aperture_diameter);
    spec.focal_length = m.required_number("focal_length");
    require_positive(m, "focal_length", spec.focal_length);
    spec.canopy_focal_length = m.number("canopy_focal_length", std::numeric_limits<double>::infinity());
    require_positive(m, "canopy_focal_length", spec.canopy_focal_length);
  } else {
    spec.radius = m.required_number("radius");
    require_positive(m, "radius", spec.radius);
  }
  if (spec.shape == "capped_cylinder" || spec.shape == "tube") {
    spec.length = m.required_number("length");
    require_positive(m, "length", spec.length);
    spec.structured = m.boolean("structured", spec.shape == "tube");
  }
  if (spec.shape == "tube" || spec.shape == "torus") {
    // The mesh builders refuse more compartments than the length holds; 10^6 bounds the count
    // before that check.
    spec.compartments = static_cast<int>(m.integer("compartments", 1, 1, 1000000));
  }
  if (spec.shape == "tube" && !paper) {
    const std::string closures = m.text("closures", "membrane");
    if (closures != "membrane" && closures != "lids") m.fail("closures", "must be \"membrane\" or \"lids\"");
    spec.lids = closures == "lids";
  }
  if (!paper) {
    spec.edge_length = m.required_number("edge_length");
    require_positive(m, "edge_length", spec.edge_length);
    const double size = spec.shape == "torus"       ? spec.minor_radius
                        : spec.shape == "reflector" ? 0.5 * spec.aperture_diameter
                                                    : spec.radius;
    if (spec.edge_length > size) m.fail("edge_length", "must not exceed the radius (" + std::to_string(size) + " m)");
  }
  m.finish();
  return spec;
}

double PressureSpec::at(double t) const {
  if (t < start_time) return 0.0;
  const double ramp = ramp_time > 0 ? std::min(1.0, (t - start_time) / ramp_time) : 1.0;
  return gauge * ramp;
}

namespace {

// Calls fn(section, index) for each object of the array at key (absent: no call).
template <class Fn>
void for_each_object(Section& parent, const std::string& key, const std::string& what, Fn fn) {
  if (!parent.has(key)) return;
  const json& arr = parent.raw(key);
  if (!arr.is_array()) parent.fail(key, "must be an array of " + what);
  for (std::size_t i = 0; i < arr.size(); ++i) {
    Section item(arr[i], parent.join(key + "[" + std::to_string(i) + "]"), parent.file());
    fn(item, i);
    item.finish();
  }
}

// A parameter error of a lower layer (mechanics, contact, gas) as "FILE: SECTION.KEY: problem".
[[noreturn]] void rethrow_in(const Section& s, const errors::ParameterError& e) { s.fail(e.key(), e.problem()); }

}  // namespace

mechanics::Material parse_material_section(Section& m) {
  mechanics::Material mat;
  mat.youngs_modulus = m.required_number("youngs_modulus");
  mat.poisson_ratio = m.required_number("poisson_ratio");
  mat.density = m.required_number("density");
  mat.thickness = m.required_number("thickness");
  try {
    mechanics::validate(mat);
  } catch (const errors::ParameterError& e) {
    rethrow_in(m, e);
  }
  m.finish();
  return mat;
}

std::vector<PartSpec> parse_parts(Section& top) {
  std::vector<PartSpec> parts;
  if (top.has("material") && top.has("parts"))
    top.fail("parts", "give either \"material\" (one part) or \"parts\", not both");
  if (top.has("material")) {
    Section m = top.section("material");
    parts.push_back({"membrane", {}, parse_material_section(m)});
    return parts;
  }
  if (!top.has("parts")) top.fail("material", "is required (an object), or \"parts\"");
  for_each_object(top, "parts", "{groups, material, name}", [&](Section& p, std::size_t i) {
    PartSpec part;
    part.name = p.text("name", "part_" + std::to_string(i));
    part.groups = p.strings("groups");
    if (part.groups.empty()) p.fail("groups", "is required (the element groups of this part)");
    Section m = p.section("material", true);
    part.material = parse_material_section(m);
    for (const PartSpec& other : parts)
      if (other.name == part.name) p.fail("name", "\"" + part.name + "\" names two parts");
    parts.push_back(std::move(part));
  });
  if (parts.empty()) top.fail("parts", "must list at least one part");
  return parts;
}

MembraneSpec parse_membrane_section(Section& m) {
  MembraneSpec spec;
  try {
    spec.strain = mechanics::parse_strain_measure(m.text("strain", "green"));
  } catch (const std::invalid_argument& e) {
    m.fail("strain", e.what());
  }
  try {
    spec.wrinkling = mechanics::parse_wrinkling(m.text("wrinkling", "none"));
  } catch (const std::invalid_argument& e) {
    m.fail("wrinkling", e.what());
  }
  m.finish();
  return spec;
}

namespace {
PressureSpec parse_one_pressure(Section& m) {
  PressureSpec p;
  p.gauge = m.number("gauge", 0);
  p.ramp_time = m.number("ramp_time", 0);
  require_non_negative(m, "ramp_time", p.ramp_time);
  p.start_time = m.number("start_time", 0);
  require_non_negative(m, "start_time", p.start_time);
  p.groups = m.strings("groups");
  p.compartment = m.text("compartment", "");
  if (!p.compartment.empty() && !p.groups.empty()) m.fail("compartment", "give either groups or a compartment, not both");
  return p;
}
}  // namespace

std::vector<PressureSpec> parse_pressure(Section& top) {
  std::vector<PressureSpec> loads;
  if (!top.has("pressure")) return loads;
  if (top.raw("pressure").is_array()) {
    for_each_object(top, "pressure", "{gauge, ramp_time, start_time, groups | compartment}",
                    [&](Section& m, std::size_t) { loads.push_back(parse_one_pressure(m)); });
  } else {
    Section m = top.section("pressure");
    loads.push_back(parse_one_pressure(m));
    m.finish();
  }
  return loads;
}

std::vector<FixedSpec> parse_boundary_section(Section& m) {
  std::vector<FixedSpec> fixed;
  for_each_object(m, "fixed", "{group, components}", [&](Section& f, std::size_t) {
    FixedSpec fs;
    fs.group = f.text("group", "", true);
    const std::string comp = f.text("components", "xyz");
    fs.components = {false, false, false};
    if (comp.empty()) f.fail("components", "must name at least one of x, y, z");
    for (char c : comp) {
      if (c < 'x' || c > 'z') f.fail("components", "\"" + comp + "\" may only contain x, y, z");
      fs.components[c - 'x'] = true;
    }
    fixed.push_back(fs);
  });
  m.finish();
  return fixed;
}

contact::ContactParams parse_contact_section(Section& m) {
  contact::ContactParams c;
  c.thickness = m.required_number("thickness");
  c.stiffness = m.number("stiffness", 0);
  c.damping_ratio = m.number("damping_ratio", 0.5);
  c.friction = m.number("friction", 0);
  c.friction_velocity = m.number("friction_velocity", c.friction_velocity);
  c.inside_tolerance = m.number("inside_tolerance", c.inside_tolerance);
  c.exclude_rings = static_cast<int>(m.integer("exclude_rings", 0, 0, 1000));  // rings of a few elements
  c.cell_factor = m.number("cell_factor", c.cell_factor);
  c.separation = m.number("separation", c.separation);
  // Verlet skin: exact (candidates rebuilt when a node has moved skin/2); default (-1) set by
  // the model from the mesh: max(0.5 h*, mean edge / 4).
  c.skin = m.number("skin", -1.0);
  if (c.skin != -1.0) require_non_negative(m, "skin", c.skin);
  const double skin = c.skin;
  c.skin = std::max(c.skin, 0.0);  // validated as given (or 0), restored below
  try {
    c.validate();
  } catch (const errors::ParameterError& e) {
    rethrow_in(m, e);
  }
  c.skin = skin;
  m.finish();
  return c;
}

std::vector<HingeSpec> parse_drives_section(Section& d, bool has_gas) {
  std::vector<HingeSpec> hinges;
  for_each_object(d, "hinges", "{fold_z, link_length, downstream, ...}", [&](Section& h, std::size_t) {
    HingeSpec hs;
    hs.fold_z = h.required_number("fold_z");
    require_positive(h, "fold_z", hs.fold_z);
    hs.drive = h.boolean("drive", true);
    hs.link_length = h.number("link_length", 0, hs.drive);
    if (hs.drive) require_positive(h, "link_length", hs.link_length);
    hs.downstream = h.text("downstream", "", hs.drive);
    hs.exponent = h.number("exponent", hs.exponent);
    require_positive(h, "exponent", hs.exponent);
    hs.near_fraction = h.number("near_fraction", hs.near_fraction);
    hs.far_fraction = h.number("far_fraction", hs.far_fraction);
    if (!(hs.near_fraction > 0 && hs.near_fraction < hs.far_fraction && hs.far_fraction <= 1))
      h.fail("far_fraction", "need 0 < near_fraction < far_fraction <= 1");
    const std::string couple = h.text("couple", "rings");
    if (couple != "rings" && couple != "links") h.fail("couple", "must be \"rings\" or \"links\", not \"" + couple + "\"");
    hs.couple_on_links = couple == "links";
    if (hs.drive && !has_gas) h.fail("downstream", "a driven hinge needs the gas section's pressures");
    hinges.push_back(hs);
  });
  d.finish();
  return hinges;
}

std::vector<PointMassSpec> parse_point_masses(Section& top) {
  std::vector<PointMassSpec> masses;
  for_each_object(top, "point_masses", "{group, mass}", [&](Section& h, std::size_t) {
    PointMassSpec pm;
    pm.group = h.text("group", "", true);
    pm.mass = h.required_number("mass");
    require_positive(h, "mass", pm.mass);
    masses.push_back(pm);
  });
  return masses;
}

std::vector<BodyForceSpec> parse_body_forces(Section& top) {
  std::vector<BodyForceSpec> forces;
  auto acceleration = [](Section& s, const std::string& key) {
    const std::vector<double> a = s.numbers(key, {}, 3);
    for (double c : a)
      if (!std::isfinite(c)) s.fail(key, "must be finite");
    return std::array<double, 3>{a[0], a[1], a[2]};
  };
  if (top.has("gravity")) {
    BodyForceSpec g;
    g.name = "gravity";
    g.acceleration = acceleration(top, "gravity");
    forces.push_back(g);
  }
  for_each_object(top, "body_forces", "{acceleration, groups, start_time, end_time}", [&](Section& b, std::size_t i) {
    BodyForceSpec f;
    f.name = "body_forces[" + std::to_string(i) + "]";
    if (!b.has("acceleration")) b.fail("acceleration", "is required (an array of 3 numbers [m/s^2])");
    f.acceleration = acceleration(b, "acceleration");
    f.groups = b.strings("groups");
    f.start_time = b.number("start_time", 0);
    require_non_negative(b, "start_time", f.start_time);
    f.end_time = b.number("end_time", std::numeric_limits<double>::infinity());
    if (!(f.end_time > f.start_time)) b.fail("end_time", "must be after start_time");
    forces.push_back(f);
  });
  return forces;
}

TimeSpec parse_time_section(Section& m, double damping_alpha) {
  TimeSpec t;
  t.end = m.required_number("end");
  require_positive(m, "end", t.end);
  t.dt = m.number("dt", 0);
  require_non_negative(m, "dt", t.dt);
  t.dt_safety = m.number("dt_safety", 0.9);
  if (!(t.dt_safety > 0 && t.dt_safety <= 1)) m.fail("dt_safety", "must be in (0, 1], got " + std::to_string(t.dt_safety));
  t.allow_unstable_dt = m.boolean("allow_unstable_dt", false);
  t.steady_tolerance = m.number("steady_tolerance", 0);
  require_non_negative(m, "steady_tolerance", t.steady_tolerance);
  if (t.steady_tolerance > 0 && !(damping_alpha > 0))
    m.fail("steady_tolerance", "needs damping.alpha > 0 (the steady state of an undamped run is never reached)");
  m.finish();
  return t;
}

OutputSpec parse_output_section(Section& m, double end_time) {
  OutputSpec o;
  o.interval = m.number("interval", 0);
  require_non_negative(m, "interval", o.interval);
  o.history_interval = m.number("history_interval", 0);
  require_non_negative(m, "history_interval", o.history_interval);
  o.vtu = m.boolean("vtu", true);
  o.dxf = m.boolean("dxf", false);
  m.finish();
  if (o.interval == 0) o.interval = end_time / 10;
  if (o.history_interval == 0) o.history_interval = o.interval / 10;
  return o;
}

// The table of contents of a scene: one section after the other (README "Scene files").
Scene parse_scene(const std::string& text, const std::string& file) {
  json root = parse_scene_json(text, file);
  Scene sc;
  sc.file = file;
  sc.source = root;
  Section top(root, "", sc.file);
  sc.name = top.text("name", "scene");
  {
    Section m = top.section("mesh", true);
    sc.mesh = parse_mesh_section(m);
  }
  // DIR/scene.json reruns from any folder: the mesh file as an absolute path.
  if (sc.mesh.shape == "file") sc.source["mesh"]["file"] = sc.mesh.file;
  if (top.has("fold")) {
    sc.fold = top.raw("fold");
    if (!sc.fold.is_object()) top.fail("fold", "must be an object");
  }
  sc.parts = parse_parts(top);
  {
    Section m = top.section("membrane");
    sc.membrane = parse_membrane_section(m);
  }
  sc.pressure = parse_pressure(top);
  if (top.has("gas")) {
    if (top.has("pressure")) top.fail("gas", "a run takes its pressures either from \"pressure\" or from \"gas\", not both");
    Section g = top.section("gas");
    sc.gas = parse_gas_section(g, true);
    sc.has_gas = true;
    Section i = top.section("integrator");
    sc.integrator = parse_integrator_section(i);
  }
  {
    Section m = top.section("boundary");
    sc.fixed = parse_boundary_section(m);
  }
  if (top.has("contact")) {
    Section m = top.section("contact");
    sc.contact = parse_contact_section(m);
    sc.has_contact = true;
  }
  if (top.has("drives")) {
    Section d = top.section("drives");
    sc.hinges = parse_drives_section(d, top.has("gas"));
  }
  sc.point_masses = parse_point_masses(top);
  sc.body_forces = parse_body_forces(top);
  {
    Section m = top.section("damping");
    sc.damping_alpha = m.number("alpha", 0);
    require_non_negative(m, "alpha", sc.damping_alpha);
    m.finish();
  }
  {
    Section m = top.section("time", true);
    sc.time = parse_time_section(m, sc.damping_alpha);
  }
  {
    Section m = top.section("output");
    sc.output = parse_output_section(m, sc.time.end);
  }
  {
    Section m = top.section("solver");
    sc.energy_error_limit = m.number("energy_error_limit", 0.1);
    require_positive(m, "energy_error_limit", sc.energy_error_limit);
    sc.node_order = m.text("node_order", "hilbert");
    if (sc.node_order != "hilbert" && sc.node_order != "input")
      m.fail("node_order", "must be \"hilbert\" or \"input\", got \"" + sc.node_order + "\"");
    m.finish();
  }
  top.finish();
  return sc;
}

Scene patched(const Scene& base, const json& patch) {
  json j = base.source;
  j.merge_patch(patch);
  return parse_scene(j.dump(), base.file);
}

Scene load_scene(const std::string& path) {
  return parse_scene(read_scene_file(path), path);
}

}  // namespace inflate_app
