#include "apps/gas_scene.hpp"

#include "apps/json_section.hpp"
#include "errors/parameter_error.hpp"

#include <fstream>
#include <map>
#include <sstream>

namespace inflate_app {

namespace {

int compartment_index(Section& s, const std::string& key, const std::string& name,
                      const std::map<std::string, int>& index, bool allow_supply = false) {
  if (allow_supply && name == "supply") return -1;
  auto it = index.find(name);
  if (it == index.end()) s.fail(key, "\"" + name + "\" is not a compartment");
  return it->second;
}

gas::VolumeMode parse_mode(Section& s, const std::string& v) {
  if (v == "rigid") return gas::VolumeMode::rigid;
  if (v == "prescribed") return gas::VolumeMode::prescribed;
  if (v == "closure") return gas::VolumeMode::closure;
  if (v == "structure") return gas::VolumeMode::structure;
  s.fail("volume_mode", "\"" + v + "\" is not a volume mode (rigid, prescribed, closure, structure)");
}

}  // namespace

gas::NetworkSpec parse_gas_section(Section& s, bool coupled) {
  gas::NetworkSpec n;
  try {
    n.gas = gas::gas_by_name(s.text("species", "nitrogen"));
  } catch (const std::invalid_argument& e) {
    s.fail("species", e.what());
  }
  n.gas.k = s.number("k", n.gas.k);
  n.gas.R = s.number("R", n.gas.R);
  n.ambient_pressure = s.number("ambient_pressure", 0);
  n.ambient_temperature = s.number("ambient_temperature", 300);

  if (!s.has("compartments")) s.fail("compartments", "is required (an array of compartments)");
  const json& comps = s.raw("compartments");
  if (!comps.is_array() || comps.empty()) s.fail("compartments", "must be a non-empty array");
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    Section c(comps[i], s.join("compartments[" + std::to_string(i) + "]"), s.file());
    const std::string name = c.text("name", "c" + std::to_string(i));
    if (index.count(name)) c.fail("name", "\"" + name + "\" is used twice");
    index[name] = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < comps.size(); ++i) {
    Section c(comps[i], s.join("compartments[" + std::to_string(i) + "]"), s.file());
    gas::CompartmentSpec cs;
    cs.name = c.text("name", "c" + std::to_string(i));
    cs.mode = parse_mode(c, c.text("volume_mode", coupled ? "structure" : "rigid"));
    if (coupled && cs.mode != gas::VolumeMode::structure)
      c.fail("volume_mode", "a compartment of a coupled run takes its volume from the mesh (structure)");
    cs.volume = c.number("volume", 0);
    cs.deployed_volume = c.number("deployed_volume", 0);
    cs.initial_pressure = c.number("initial_pressure", n.ambient_pressure);
    cs.initial_temperature = c.number("initial_temperature", n.ambient_temperature);
    if (cs.mode == gas::VolumeMode::prescribed) cs.volume_schedule = read_table(c, "volume_schedule");
    if (cs.mode == gas::VolumeMode::closure)
      cs.closure_upstream = compartment_index(c, "closure_upstream", c.text("closure_upstream", "supply"), index, true);
    c.finish();
    n.compartments.push_back(cs);
  }
  if (s.has("connections")) {
    const json& conns = s.raw("connections");
    if (!conns.is_array()) s.fail("connections", "must be an array");
    for (std::size_t i = 0; i < conns.size(); ++i) {
      Section c(conns[i], s.join("connections[" + std::to_string(i) + "]"), s.file());
      gas::ConnectionSpec k;
      k.a = compartment_index(c, "from", c.text("from", "", true), index);
      k.b = compartment_index(c, "to", c.text("to", "", true), index);
      k.area = c.required_number("area");
      k.discharge = c.number("discharge_coefficient", 1.0);
      if (c.has("opening")) {
        Section o = c.section("opening");
        const std::string law = o.text("law", "velcro");
        if (law != "velcro") o.fail("law", "\"" + law + "\" is not an opening law (velcro)");
        k.velcro = true;
        k.ratio = o.required_number("ratio");
        k.opened_by = o.has("compartment") ? compartment_index(o, "compartment", o.text("compartment", ""), index) : k.a;
        o.finish();
      }
      c.finish();
      n.connections.push_back(k);
    }
  }
  if (s.has("supply")) {
    Section c = s.section("supply");
    const std::string kind = c.text("kind", "", true);
    auto& sp = n.supply;
    sp.into = compartment_index(c, "into", c.text("into", "", true), index);
    sp.temperature = c.number("temperature", n.ambient_temperature);
    if (kind == "reservoir") {
      sp.kind = gas::SupplySpec::Kind::reservoir;
      sp.pressure = c.required_number("pressure");
      sp.area = c.required_number("area");
      sp.discharge = c.number("discharge_coefficient", 1.0);
    } else if (kind == "mass_flow") {
      sp.kind = gas::SupplySpec::Kind::mass_flow;
      sp.schedule = read_table(c, "schedule");
    } else {
      c.fail("kind", "\"" + kind + "\" is not a supply (reservoir, mass_flow)");
    }
    c.finish();
  }
  if (s.has("vents")) {
    const json& vents = s.raw("vents");
    if (!vents.is_array()) s.fail("vents", "must be an array");
    for (std::size_t i = 0; i < vents.size(); ++i) {
      Section c(vents[i], s.join("vents[" + std::to_string(i) + "]"), s.file());
      gas::VentSpec v;
      v.from = compartment_index(c, "from", c.text("from", "", true), index);
      v.area = c.required_number("area");
      v.discharge = c.number("discharge_coefficient", 1.0);
      c.finish();
      n.vents.push_back(v);
    }
  }
  s.finish();
  if (coupled) return n;  // volumes come from the mesh; assemble_model validates
  try {
    gas::validate(n);
  } catch (const errors::ParameterError& e) {
    s.fail(e.key(), e.problem());
  }
  return n;
}

void validate_gas(const gas::NetworkSpec& n, const std::string& file) {
  try {
    gas::validate(n);
  } catch (const errors::ParameterError& e) {
    throw SceneError(file, "gas." + e.key(), e.problem());
  }
}

gas::IntegratorSettings parse_integrator_section(Section& s) {
  gas::IntegratorSettings g;
  g.name = s.text("name", g.name);
  g.rtol = s.number("rtol", g.rtol);
  g.atol = s.number("atol", g.atol);
  g.fixed_step = s.number("fixed_step", 0);
  g.initial_step = s.number("initial_step", g.initial_step);
  g.max_steps = s.integer("max_steps", g.max_steps, 1, 1000000000000000L);  // the integrators' step budget
  const auto& names = gas::integrator_names();
  if (std::find(names.begin(), names.end(), g.name) == names.end()) {
    std::string all;
    for (const auto& n : names) all += " " + n;
    s.fail("name", "\"" + g.name + "\" is not an integrator (" + all.substr(1) + ")");
  }
  require_positive(s, "rtol", g.rtol);
  require_positive(s, "atol", g.atol);
  require_non_negative(s, "fixed_step", g.fixed_step);
  require_positive(s, "initial_step", g.initial_step);
  if (g.fixed_step > 0 && (g.name == "msadams" || g.name == "msbdf" || g.name.rfind("cvode", 0) == 0))
    s.fail("fixed_step", g.name + " is adaptive only (fixed steps: rk2 rk4 rkf45 rkck rk8pd arkode_erk)");
  s.finish();
  return g;
}

GasScene parse_gas_scene(const std::string& text, const std::string& file) {
  json root = parse_scene_json(text, file);
  GasScene sc;
  sc.file = file;
  Section top(root, "", sc.file);
  sc.name = top.text("name", "gas");
  {
    Section g = top.section("gas", true);
    sc.network = parse_gas_section(g);
  }
  {
    Section i = top.section("integrator");
    sc.integrator = parse_integrator_section(i);
  }
  {
    Section t = top.section("time", true);
    sc.end = t.required_number("end");
    require_positive(t, "end", sc.end);
    t.finish();
  }
  {
    Section o = top.section("output");
    sc.output_interval = o.number("interval", sc.end / 200);
    require_positive(o, "interval", sc.output_interval);
    o.finish();
  }
  top.finish();
  return sc;
}

GasScene load_gas_scene(const std::string& path) {
  return parse_gas_scene(read_scene_file(path), path);
}

}  // namespace inflate_app
