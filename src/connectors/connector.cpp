#include "connector.h"

#include <algorithm>
#include <cmath>

#include "src/errors.h"

namespace chopper {

ConnectorType parse_connector_type(const std::string& text, const std::string& option) {
  if (text == "prism") return ConnectorType::prism;
  if (text == "dowel") return ConnectorType::dowel;
  if (text == "none") return ConnectorType::none;
  throw InputError(option + " '" + text + "': expected prism, dowel or none");
}

const char* connector_type_name(ConnectorType t) {
  switch (t) {
    case ConnectorType::prism:
      return "prism";
    case ConnectorType::dowel:
      return "dowel";
    case ConnectorType::none:
      return "none";
    case ConnectorType::tongue:
      return "tongue";
  }
  return "?";
}

double ConnectorSpec::pocket_radius(double r, ConnectorType t) const {
  // A pentagon's flats sit at r cos 36°; moving them out by the clearance grows the circumradius
  // by clearance / cos 36°. A round pin needs only the clearance.
  return t == ConnectorType::prism ? r + clearance / std::cos(M_PI / 5) : r + clearance;
}

double default_connector_radius(double min_printer_side) {
  return std::clamp(min_printer_side / 40, 2.0, 6.0);
}

}  // namespace chopper
