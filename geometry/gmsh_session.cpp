#include "geometry/gmsh_session.hpp"

#include <gmsh.h>

#include <atomic>

namespace geometry::detail {

namespace {
std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}
std::atomic<long> model_counter{0};
}  // namespace

GmshSession::GmshSession(const std::string& model_prefix) : lock_(gmsh_mutex()) {
  model_name_ = model_prefix + "_" + std::to_string(++model_counter);
  gmsh_call("gmsh could not be initialised", [] { gmsh::initialize(0, nullptr, false); });
  try {
    gmsh_call("gmsh could not be configured", [this] {
      gmsh::option::setNumber("General.Terminal", 0);
      gmsh::model::add(model_name_);
      gmsh::model::setCurrent(model_name_);
    });
  } catch (...) {
    try {
      gmsh::finalize();
    } catch (...) {
    }
    throw;
  }
}

GmshSession::~GmshSession() {
  try {
    gmsh::finalize();
  } catch (...) {
    // never throw from a destructor; gmsh state is reset by the next initialize anyway
  }
}

}  // namespace geometry::detail
