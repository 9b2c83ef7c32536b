#include "apps/scene.hpp"

#include "apps/gas_scene.hpp"
#include "apps/json_section.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace inflate_app {

MeshSpec parse_mesh_section(Section& m) {
  MeshSpec spec;
  spec.shape = m.text("shape", "", true);
  static const std::set<std::string> shapes = {"disc", "capped_cylinder", "sphere", "tube", "torus", "reflector"};
  if (!shapes.count(spec.shape))
    m.fail("shape", "\"" + spec.shape + "\" is not a shape (disc, capped_cylinder, sphere, tube, torus, reflector)");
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
    const double c = m.number("compartments", 1);
    if (!(c >= 1 && c == std::floor(c))) m.fail("compartments", "must be a whole number >= 1");
    spec.compartments = static_cast<int>(c);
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

Scene parse_scene(const std::string& text, const std::string& file) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw SceneError(file, "", std::string("not valid JSON: ") + e.what());
  }
  Scene sc;
  sc.file = file;
  Section top(root, "", sc.file);
  sc.name = top.text("name", "scene");

  {
    Section m = top.section("mesh", true);
    sc.mesh = parse_mesh_section(m);
  }
  if (top.has("fold")) {
    sc.fold = top.raw("fold");
    if (!sc.fold.is_object()) top.fail("fold", "must be an object");
  }
  {
    Section m = top.section("material", true);
    auto& mat = sc.membrane.material;
    mat.youngs_modulus = m.required_number("youngs_modulus");
    mat.poisson_ratio = m.required_number("poisson_ratio");
    mat.density = m.required_number("density");
    mat.thickness = m.required_number("thickness");
    try {
      springmass::validate(mat);
    } catch (const std::invalid_argument& e) {
      throw SceneError(file, "material." + std::string(e.what()).substr(0, std::string(e.what()).find(':')),
                       std::string(e.what()).substr(std::string(e.what()).find(':') + 2));
    }
    m.finish();
  }
  {
    Section m = top.section("membrane");
    try {
      sc.membrane.strain = springmass::parse_strain_measure(m.text("strain", "green"));
    } catch (const std::invalid_argument& e) {
      m.fail("strain", e.what());
    }
    try {
      sc.membrane.wrinkling = springmass::parse_wrinkling(m.text("wrinkling", "none"));
    } catch (const std::invalid_argument& e) {
      m.fail("wrinkling", e.what());
    }
    m.finish();
  }
  {
    Section m = top.section("pressure");
    sc.pressure.gauge = m.number("gauge", 0);
    sc.pressure.ramp_time = m.number("ramp_time", 0);
    require_non_negative(m, "ramp_time", sc.pressure.ramp_time);
    sc.pressure.groups = m.strings("groups");
    m.finish();
  }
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
    if (m.has("fixed")) {
      const json& arr = m.raw("fixed");
      if (!arr.is_array()) m.fail("fixed", "must be an array of {group, components}");
      for (std::size_t i = 0; i < arr.size(); ++i) {
        Section f(arr[i], m.join("fixed[" + std::to_string(i) + "]"), sc.file);
        FixedSpec fs;
        fs.group = f.text("group", "", true);
        const std::string comp = f.text("components", "xyz");
        fs.components = {false, false, false};
        if (comp.empty()) f.fail("components", "must name at least one of x, y, z");
        for (char c : comp) {
          if (c < 'x' || c > 'z') f.fail("components", "\"" + comp + "\" may only contain x, y, z");
          fs.components[c - 'x'] = true;
        }
        f.finish();
        sc.fixed.push_back(fs);
      }
    }
    m.finish();
  }
  if (top.has("contact")) {
    Section m = top.section("contact");
    auto& c = sc.contact;
    c.thickness = m.required_number("thickness");
    c.stiffness = m.number("stiffness", 0);
    c.damping_ratio = m.number("damping_ratio", 0.5);
    c.friction = m.number("friction", 0);
    c.friction_velocity = m.number("friction_velocity", c.friction_velocity);
    c.inside_tolerance = m.number("inside_tolerance", c.inside_tolerance);
    const double rings = m.number("exclude_rings", 0);
    if (rings != std::floor(rings)) m.fail("exclude_rings", "must be a whole number");
    c.exclude_rings = static_cast<int>(rings);
    c.cell_factor = m.number("cell_factor", c.cell_factor);
    // Verlet skin: exact (candidates rebuilt when a node has moved skin/2); default (-1) set by
    // prepare_run from the mesh: max(0.5 h*, mean edge / 4).
    c.skin = m.number("skin", -1.0);
    if (c.skin != -1.0) require_non_negative(m, "skin", c.skin);
    const double skin = c.skin;
    c.skin = std::max(c.skin, 0.0);  // validated as given (or 0), restored below
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      const auto colon = what.find(": ");
      m.fail(what.substr(std::string("contact.").size(), colon - std::string("contact.").size()), what.substr(colon + 2));
    }
    c.skin = skin;
    m.finish();
    sc.has_contact = true;
  }
  if (top.has("drives")) {
    Section d = top.section("drives");
    if (d.has("hinges")) {
      const json& arr = d.raw("hinges");
      if (!arr.is_array()) d.fail("hinges", "must be an array of {fold_z, link_length, downstream, ...}");
      for (std::size_t i = 0; i < arr.size(); ++i) {
        Section h(arr[i], d.join("hinges[" + std::to_string(i) + "]"), sc.file);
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
        if (hs.drive && !top.has("gas")) h.fail("downstream", "a driven hinge needs the gas section's pressures");
        h.finish();
        sc.hinges.push_back(hs);
      }
    }
    d.finish();
  }
  if (top.has("point_masses")) {
    const json& arr = top.raw("point_masses");
    if (!arr.is_array()) top.fail("point_masses", "must be an array of {group, mass}");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      Section h(arr[i], "point_masses[" + std::to_string(i) + "]", sc.file);
      PointMassSpec pm;
      pm.group = h.text("group", "", true);
      pm.mass = h.required_number("mass");
      require_positive(h, "mass", pm.mass);
      h.finish();
      sc.point_masses.push_back(pm);
    }
  }
  {
    Section m = top.section("damping");
    sc.damping_alpha = m.number("alpha", 0);
    require_non_negative(m, "alpha", sc.damping_alpha);
    m.finish();
  }
  {
    Section m = top.section("time", true);
    sc.time.end = m.required_number("end");
    require_positive(m, "end", sc.time.end);
    sc.time.dt = m.number("dt", 0);
    require_non_negative(m, "dt", sc.time.dt);
    sc.time.dt_safety = m.number("dt_safety", 0.9);
    if (!(sc.time.dt_safety > 0 && sc.time.dt_safety <= 1))
      m.fail("dt_safety", "must be in (0, 1], got " + std::to_string(sc.time.dt_safety));
    sc.time.allow_unstable_dt = m.boolean("allow_unstable_dt", false);
    sc.time.steady_tolerance = m.number("steady_tolerance", 0);
    require_non_negative(m, "steady_tolerance", sc.time.steady_tolerance);
    if (sc.time.steady_tolerance > 0 && !(sc.damping_alpha > 0))
      m.fail("steady_tolerance", "needs damping.alpha > 0 (the steady state of an undamped run is never reached)");
    m.finish();
  }
  {
    Section m = top.section("output");
    sc.output.interval = m.number("interval", 0);
    require_non_negative(m, "interval", sc.output.interval);
    sc.output.history_interval = m.number("history_interval", 0);
    require_non_negative(m, "history_interval", sc.output.history_interval);
    sc.output.vtu = m.boolean("vtu", true);
    sc.output.dxf = m.boolean("dxf", false);
    m.finish();
    if (sc.output.interval == 0) sc.output.interval = sc.time.end / 10;
    if (sc.output.history_interval == 0) sc.output.history_interval = sc.output.interval / 10;
  }
  {
    Section m = top.section("solver");
    sc.energy_error_limit = m.number("energy_error_limit", 0.1);
    require_positive(m, "energy_error_limit", sc.energy_error_limit);
    m.finish();
  }
  top.finish();
  return sc;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, "", "cannot be read (no such file or no permission)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path);
}

}  // namespace inflate_app
