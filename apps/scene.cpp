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
  static const std::set<std::string> shapes = {"disc", "capped_cylinder", "sphere", "tube", "torus", "reflector", "file", "none"};
  if (!shapes.count(spec.shape))
    m.fail("shape", "\"" + spec.shape + "\" is not a shape (disc, capped_cylinder, sphere, tube, torus, reflector, file, none)");
  if (spec.shape == "none") {  // no membrane: a scene of cables alone (its nodes are the cables')
    m.finish();
    return spec;
  }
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

namespace {
// [{group, components}] under `key` (boundary.fixed, stages[k].fix).
std::vector<FixedSpec> parse_fixed_list(Section& m, const std::string& key) {
  std::vector<FixedSpec> fixed;
  for_each_object(m, key, "{group, components}", [&](Section& f, std::size_t) {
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
  return fixed;
}

// Three finite numbers.
std::array<double, 3> finite_vector(Section& s, const std::string& key, std::array<double, 3> fallback) {
  if (!s.has(key)) {
    s.numbers(key, {});  // marks it read
    return fallback;
  }
  const std::vector<double> a = s.numbers(key, {}, 3);
  for (double c : a)
    if (!std::isfinite(c)) s.fail(key, "must be finite");
  return {a[0], a[1], a[2]};
}
}  // namespace

std::vector<FixedSpec> parse_boundary_section(Section& m) {
  std::vector<FixedSpec> fixed = parse_fixed_list(m, "fixed");
  m.finish();
  return fixed;
}

std::vector<SelectionSpec> parse_selections(Section& top) {
  std::vector<SelectionSpec> out;
  for_each_object(top, "selections", "{name, groups, box}", [&](Section& s, std::size_t) {
    SelectionSpec sel;
    sel.name = s.text("name", "", true);
    if (sel.name.empty()) s.fail("name", "must not be empty");
    for (const SelectionSpec& other : out)
      if (other.name == sel.name) s.fail("name", "\"" + sel.name + "\" names two selections");
    sel.groups = s.strings("groups");
    if (s.has("box")) {
      Section b = s.section("box");
      sel.box_min = finite_vector(b, "min", sel.box_min);
      sel.box_max = finite_vector(b, "max", sel.box_max);
      for (int c = 0; c < 3; ++c)
        if (!(sel.box_min[c] <= sel.box_max[c])) b.fail("max", "must be >= min in every component");
      b.finish();
    }
    out.push_back(std::move(sel));
  });
  return out;
}

std::vector<StageSpec> parse_stages(Section& top) {
  std::vector<StageSpec> stages;
  for_each_object(top, "stages", "{name, fix, nodal_forces, ramp_time, duration, until_steady, stop_if_unsteady}",
                  [&](Section& s, std::size_t i) {
    StageSpec st;
    st.name = s.text("name", "stage_" + std::to_string(i));
    st.fix = parse_fixed_list(s, "fix");
    st.sets_forces = s.has("nodal_forces");
    for_each_object(s, "nodal_forces", "{groups, force}", [&](Section& f, std::size_t) {
      NodalForceSpec nf;
      nf.groups = f.strings("groups");
      if (nf.groups.empty()) f.fail("groups", "is required (the node or element groups loaded)");
      if (!f.has("force")) f.fail("force", "is required (an array of 3 numbers [N], the total over the groups' nodes)");
      nf.force = finite_vector(f, "force", nf.force);
      st.forces.push_back(std::move(nf));
    });
    st.ramp_time = s.number("ramp_time", 0);
    require_finite_non_negative(s, "ramp_time", st.ramp_time);
    st.until_steady = s.has("until_steady");
    if (st.until_steady) {
      if (s.has("duration")) s.fail("duration", "a stage holds either for a duration or until_steady, not both");
      Section h = s.section("until_steady");
      st.hold.max_time = h.required_number("max_time");
      require_positive(h, "max_time", st.hold.max_time);
      st.hold.window = h.required_number("window");
      require_positive(h, "window", st.hold.window);
      if (!(st.hold.window <= st.hold.max_time)) h.fail("window", "must not exceed max_time");
      st.hold.groups = h.strings("groups");
      if (st.hold.groups.empty()) h.fail("groups", "is required (the watched node or element groups)");
      st.hold.tolerance = h.required_number("tolerance");
      require_positive(h, "tolerance", st.hold.tolerance);
      st.hold.residual = h.number("residual", 0);
      require_non_negative(h, "residual", st.hold.residual);
      st.hold.max_displacement = h.number("max_displacement", st.hold.max_displacement);
      require_positive(h, "max_displacement", st.hold.max_displacement);
      h.finish();
    } else {
      st.duration = s.number("duration", 0);
      require_finite_non_negative(s, "duration", st.duration);
    }
    st.stop_if_unsteady = s.boolean("stop_if_unsteady", true);
    if (!std::isfinite(st.longest())) s.fail("", "its longest duration must be finite");
    for (const StageSpec& other : stages)
      if (other.name == st.name) s.fail("name", "\"" + st.name + "\" names two stages");
    stages.push_back(std::move(st));
  });
  if (top.has("stages") && stages.empty()) top.fail("stages", "must list at least one stage");
  return stages;
}

// contact.separation when the scene gives none: the filter's gap xi = 0.1 h* (floor 0.05 h*).
constexpr double kSceneSeparation = 0.1;

contact::ContactParams parse_contact_section(Section& m) {
  contact::ContactParams c;
  c.thickness = m.required_number("thickness");
  c.stiffness = m.number("stiffness", 0);
  c.damping_ratio = m.number("damping_ratio", 0.5);
  c.friction = m.number("friction", 0);
  c.friction_velocity = m.number("friction_velocity", c.friction_velocity);
  c.inside_tolerance = m.number("inside_tolerance", c.inside_tolerance);
  c.exclude_rings = static_cast<int>(m.integer("exclude_rings", 0, 0, 1000));  // rings of a few elements
  // the grid (and its cell size) gave way to a tree of the triangles on 2026-12-22
  if (m.has("cell_factor")) m.fail("cell_factor", "is no longer a key: the broad phase has no grid cells (contact/README.md §5)");
  // The velocity filter is on in every scene with contact (contact/README.md §7: no layer passes
  // through another by construction); 0 turns it off (the penalty alone).
  c.separation = m.number("separation", kSceneSeparation);
  // Verlet skin: exact (candidates rebuilt when a node has moved skin/2); default (-1) set by
  // the model from the mesh: max(0.5 h*, mean edge / 2).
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

namespace {
CableEndSpec parse_cable_end(Section& e) {
  CableEndSpec end;
  int given = 0;
  for (const char* k : {"node", "group", "near", "point", "anchor"}) given += e.has(k);
  if (given != 1) e.fail("", "must give exactly one of node, group, near, point, anchor");
  auto xyz = [&](const std::string& key) {
    const std::vector<double> p = e.numbers(key, {}, 3);
    for (double c : p)
      if (!std::isfinite(c)) e.fail(key, "must be finite");
    return std::array<double, 3>{p[0], p[1], p[2]};
  };
  if (e.has("node")) {
    end.kind = CableEndSpec::Kind::node;
    end.node = static_cast<int>(e.integer("node", 0, 0, 1000000000, true));
  } else if (e.has("group")) {
    end.kind = CableEndSpec::Kind::group;
    end.group = e.text("group", "", true);
  } else if (e.has("near")) {
    end.kind = CableEndSpec::Kind::near;
    end.point = xyz("near");
  } else if (e.has("point")) {
    end.kind = CableEndSpec::Kind::point;
    end.point = xyz("point");
  } else {
    end.kind = CableEndSpec::Kind::anchor;
    end.point = xyz("anchor");
  }
  e.finish();
  return end;
}
}  // namespace

std::vector<CableSpec> parse_cables(Section& top) {
  std::vector<CableSpec> cables;
  std::set<std::string> names;
  for_each_object(top, "cables", "{from, to, segments, diameter, youngs_modulus, density, length | prestrain, name}",
                  [&](Section& c, std::size_t i) {
    CableSpec cs;
    cs.name = c.text("name", "cable_" + std::to_string(i));
    if (cs.name.empty() || !names.insert(cs.name).second) c.fail("name", "\"" + cs.name + "\" is empty or given twice");
    {
      Section e = c.section("from", true);
      cs.from = parse_cable_end(e);
    }
    {
      Section e = c.section("to", true);
      cs.to = parse_cable_end(e);
    }
    cs.segments = static_cast<int>(c.integer("segments", 1, 1, 1000000));
    cs.material.diameter = c.number("diameter", cs.material.diameter);
    cs.material.youngs_modulus = c.number("youngs_modulus", cs.material.youngs_modulus);
    cs.material.density = c.number("density", cs.material.density);
    try {
      mechanics::validate(cs.material);
    } catch (const errors::ParameterError& e) {
      rethrow_in(c, e);
    }
    if (c.has("length") && c.has("prestrain")) c.fail("length", "give either length or prestrain, not both");
    cs.length = c.number("length", 0);
    if (c.has("length") && !(std::isfinite(cs.length) && cs.length > 0)) c.fail("length", "must be finite and > 0");
    cs.prestrain = c.number("prestrain", 0);
    if (!(cs.prestrain > -0.9 && cs.prestrain < 1)) c.fail("prestrain", "must be in (-0.9, 1), got " + std::to_string(cs.prestrain));
    cables.push_back(cs);
  });
  return cables;
}

TimeSpec parse_time_section(Section& m, double damping_alpha, double stages_end) {
  TimeSpec t;
  if (stages_end > 0 && m.has("end"))
    m.fail("end", "a staged run lasts as long as its stages: remove time.end (or shorten the stages)");
  t.end = m.number("end", stages_end, !(stages_end > 0));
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
  if (t.steady_tolerance > 0 && stages_end > 0)
    m.fail("steady_tolerance", "a staged run ends its stages by their own until_steady rules");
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
  o.checkpoint_interval_s = m.number("checkpoint_interval_s", 600);
  require_finite_non_negative(m, "checkpoint_interval_s", o.checkpoint_interval_s);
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
  if (sc.mesh.shape != "none") sc.parts = parse_parts(top);  // no membrane: no material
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
  sc.selections = parse_selections(top);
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
  sc.cables = parse_cables(top);
  if (sc.mesh.shape == "none" && sc.cables.empty()) top.fail("cables", "mesh.shape \"none\" needs cables (there is nothing else to run)");
  {
    Section m = top.section("damping");
    sc.damping_alpha = m.number("alpha", 0);
    require_non_negative(m, "alpha", sc.damping_alpha);
    if (m.has("kinetic")) {
      Section k = m.section("kinetic");
      sc.kinetic_damping.on = true;
      sc.kinetic_damping.groups = k.strings("groups");
      sc.kinetic_damping.falling_steps = static_cast<int>(k.integer("falling_steps", 3, 1, 1000000));
      k.finish();
    }
    m.finish();
  }
  sc.stages = parse_stages(top);
  {
    double stages_end = 0;
    for (const StageSpec& st : sc.stages) stages_end += st.longest();
    if (!sc.stages.empty() && !(stages_end > 0)) top.fail("stages", "take no time: give one a duration, ramp_time or until_steady");
    Section m = top.section("time", !sc.stages.empty() ? false : true);
    sc.time = parse_time_section(m, sc.damping_alpha, stages_end);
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
