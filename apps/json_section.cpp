#include "apps/json_section.hpp"

#include <algorithm>
#include <fstream>

namespace inflate_app {

namespace {

// Builds the document through nlohmann's SAX interface so that the key path is known at every
// event: where a duplicate key or a parse error occurs, the message can name it.
class StrictBuilder : public nlohmann::json_sax<json> {
 public:
  StrictBuilder(json& root, const std::string& text) : root_(root), text_(text) {}

  bool null() override { return value(nullptr); }
  bool boolean(bool v) override { return value(v); }
  bool number_integer(number_integer_t v) override { return value(v); }
  bool number_unsigned(number_unsigned_t v) override { return value(v); }
  bool number_float(number_float_t v, const string_t&) override { return value(v); }
  bool string(string_t& v) override { return value(v); }
  bool binary(binary_t& v) override { return value(json::binary(v)); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = stack_.back();
    f.key = k;
    if (f.node->contains(k)) {
      problem_ = "is given twice in the same object (JSON would silently keep the last)";
      return false;
    }
    return true;
  }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
    if (e.id == 406)  // out_of_range.406: a number the lexer read but no double holds
      problem_ = token + " (line " + std::to_string(line_of(position)) + ") is beyond the range of a double (about 1.8e308)";
    else
      problem_ = std::string("not valid JSON: ") + e.what();
    return false;
  }

  // The key path of the value being read: "gas.compartments[3].volume".
  std::string path() const {
    std::string p;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      // an array's open child is its last element; a value being read would be the next
      const std::size_t n = f.node->size();
      if (f.node->is_array()) p += "[" + std::to_string(i + 1 < stack_.size() ? n - 1 : n) + "]";
      else if (!f.key.empty()) p += (p.empty() ? "" : ".") + f.key;
    }
    return p;
  }
  const std::string& problem() const { return problem_; }

 private:
  struct Frame {
    json* node;
    std::string key;  // objects: the key just read
  };

  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& f = stack_.back();
    if (f.node->is_array()) {
      f.node->push_back(std::move(v));
      return &f.node->back();
    }
    json& slot = (*f.node)[f.key];
    slot = std::move(v);
    return &slot;
  }
  bool value(json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(json&& v) {
    stack_.push_back({place(std::move(v)), ""});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  int line_of(std::size_t position) const {
    const auto end = text_.begin() + static_cast<std::ptrdiff_t>(std::min(position, text_.size()));
    return 1 + static_cast<int>(std::count(text_.begin(), end, '\n'));
  }

  json& root_;
  const std::string& text_;
  std::vector<Frame> stack_;
  std::string problem_;
};

}  // namespace

std::string read_scene_file(const std::string& path) {
  constexpr std::size_t max_bytes = 256u << 20;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, "", "cannot be read (no such file or no permission)");
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) throw SceneError(path, "", "is larger than 256 MB: not a scene file");
  }
  if (in.bad()) throw SceneError(path, "", "cannot be read (a folder, or an I/O error)");
  return text;
}

json parse_scene_json(const std::string& text, const std::string& file) {
  json root;
  StrictBuilder builder(root, text);
  if (json::sax_parse(text, &builder)) return root;
  throw SceneError(file, builder.path(), builder.problem());
}

}  // namespace inflate_app
