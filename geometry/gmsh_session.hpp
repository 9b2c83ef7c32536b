#pragma once
// Internal to geometry/ (not part of the public interface; do not include outside geometry/*.cpp):
// an RAII session around the gmsh C++ API, and translation of gmsh's std::string exceptions.

#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace geometry::detail {

// gmsh::initialize on construction (quiet: General.Terminal 0, no config files read), a fresh model
// named "<prefix>_<counter>" made current, gmsh::finalize on destruction (also when unwinding).
// gmsh has global state: sessions are serialised by a process-wide mutex, so they must not nest.
class GmshSession {
 public:
  explicit GmshSession(const std::string& model_prefix);
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  const std::string& model_name() const { return model_name_; }

 private:
  std::unique_lock<std::mutex> lock_;
  std::string model_name_;
};

// Runs f(); gmsh 4.8 reports errors by throwing std::string (or const char*): those become
// std::runtime_error("<context>: <gmsh text>"). Other exceptions pass through unchanged.
template <class F>
decltype(auto) gmsh_call(const std::string& context, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const std::string& text) {
    throw std::runtime_error(context + ": " + (text.empty() ? std::string("unknown gmsh error") : text));
  } catch (const char* text) {
    throw std::runtime_error(context + ": " + (text ? std::string(text) : std::string("unknown gmsh error")));
  }
}

}  // namespace geometry::detail
