#include "apps/scene.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

namespace inflate_app {

namespace {

using nlohmann::json;

// A JSON object seen through its key path; remembers which keys were read so that unknown keys
// can be reported.
class Section {
 public:
  Section(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {
    if (!j_.is_object()) fail("", "must be an object");
  }

  bool has(const std::string& key) const { return j_.contains(key); }

  double number(const std::string& key, double fallback, bool required = false) {
    seen_.insert(key);
    if (!j_.contains(key)) {
      if (required) fail(key, "is required (a number)");
      return fallback;
    }
    const json& v = j_.at(key);
    if (!v.is_number()) fail(key, "must be a number, got " + std::string(v.type_name()));
    return v.get<double>();
  }
  double required_number(const std::string& key) { return number(key, 0, true); }

  std::string text(const std::string& key, const std::string& fallback, bool required = false) {
    seen_.insert(key);
    if (!j_.contains(key)) {
      if (required) fail(key, "is required (a string)");
      return fallback;
    }
    const json& v = j_.at(key);
    if (!v.is_string()) fail(key, "must be a string, got " + std::string(v.type_name()));
    return v.get<std::string>();
  }

  bool boolean(const std::string& key, bool fallback) {
    seen_.insert(key);
    if (!j_.contains(key)) return fallback;
    const json& v = j_.at(key);
    if (!v.is_boolean()) fail(key, "must be true or false, got " + std::string(v.type_name()));
    return v.get<bool>();
  }

  std::vector<std::string> strings(const std::string& key) {
    seen_.insert(key);
    std::vector<std::string> out;
    if (!j_.contains(key)) return out;
    const json& v = j_.at(key);
    if (!v.is_array()) fail(key, "must be an array of strings");
    for (const json& s : v) {
      if (!s.is_string()) fail(key, "must be an array of strings");
      out.push_back(s.get<std::string>());
    }
    return out;
  }

  Section section(const std::string& key, bool required = false) {
    seen_.insert(key);
    static const json empty = json::object();
    if (!j_.contains(key)) {
      if (required) fail(key, "is required (an object)");
      return Section(empty, join(key), file_);
    }
    return Section(j_.at(key), join(key), file_);
  }

  const json& raw(const std::string& key) {
    seen_.insert(key);
    return j_.at(key);
  }

  // Rejects keys that were never read.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail(it.key(), "unknown key");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw SceneError(file_, key.empty() ? path_ : join(key), problem);
  }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> seen_;
};

void require_positive(Section& s, const std::string& key, double v) {
  if (!(v > 0)) s.fail(key, "must be > 0, got " + std::to_string(v));
}
void require_non_negative(Section& s, const std::string& key, double v) {
  if (!(v >= 0)) s.fail(key, "must be >= 0, got " + std::to_string(v));
}

}  // namespace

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
