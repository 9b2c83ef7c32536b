#include "apps/scene.hpp"

#include "apps/json_section.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace inflate_app {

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
    sc.mesh.shape = m.text("shape", "", true);
    if (sc.mesh.shape != "disc" && sc.mesh.shape != "capped_cylinder" && sc.mesh.shape != "sphere")
      m.fail("shape", "\"" + sc.mesh.shape + "\" is not a shape (disc, capped_cylinder, sphere)");
    sc.mesh.radius = m.required_number("radius");
    require_positive(m, "radius", sc.mesh.radius);
    if (sc.mesh.shape == "capped_cylinder") {
      sc.mesh.length = m.required_number("length");
      require_positive(m, "length", sc.mesh.length);
      sc.mesh.structured = m.boolean("structured", false);
    }
    sc.mesh.edge_length = m.required_number("edge_length");
    require_positive(m, "edge_length", sc.mesh.edge_length);
    if (sc.mesh.edge_length > sc.mesh.radius)
      m.fail("edge_length", "must not exceed the radius (" + std::to_string(sc.mesh.radius) + " m)");
    m.finish();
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
