#include "gas/gas_properties.hpp"

#include <cmath>
#include <stdexcept>

namespace gas {

double GasProperties::critical_ratio() const { return std::pow(2.0 / (k + 1), k / (k - 1)); }

double GasProperties::choked_flow_function() const {
  const double r = critical_ratio();
  return std::sqrt(2 * k / (k - 1) * (std::pow(r, 2 / k) - std::pow(r, (k + 1) / k)));
}

GasProperties nitrogen() { return {1.40, 296.8}; }
GasProperties air() { return {1.40, 287.05}; }

GasProperties gas_by_name(const std::string& name) {
  if (name == "nitrogen") return nitrogen();
  if (name == "air") return air();
  throw std::invalid_argument("\"" + name + "\" is not a built-in gas (nitrogen, air)");
}

}  // namespace gas
