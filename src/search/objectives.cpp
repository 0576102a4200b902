#include "objectives.h"

#include <algorithm>

namespace chopper {

double objective_part(const std::vector<PartSummary>& parts, double theta0) {
  double sum = 0;
  for (const auto& p : parts) sum += p.theta;
  return sum / theta0;
}

double objective_util(const std::vector<PartSummary>& parts, double printer_volume) {
  double worst = 0;
  for (const auto& p : parts) worst = std::max(worst, 1.0 - p.volume / (p.theta * printer_volume));
  return worst;
}

double objective_seam(const std::vector<double>& cut_seams, const std::vector<PartSummary>& parts,
                      double theta0) {
  double sum = 0;
  for (double e : cut_seams) sum += e;
  for (const auto& p : parts) sum += (p.theta - 1) * p.last_seam;
  return sum / theta0;
}

double objective_connector(const std::vector<double>& cut_values) {
  double worst = 0;
  for (double v : cut_values) worst = std::max(worst, v);
  return worst;
}

}  // namespace chopper
