#include "fnpt/config.h"

#include <algorithm>
#include <cmath>

namespace hyflume::fnpt {

double FnptConfig::depth_at(double x) const
{
  if (bathymetry.empty()) return depth;
  if (x <= bathymetry.front().first) return bathymetry.front().second;
  if (x >= bathymetry.back().first) return bathymetry.back().second;
  const auto it = std::upper_bound(bathymetry.begin(), bathymetry.end(), x,
                                   [](double v, const std::pair<double, double> &p) { return v < p.first; });
  const auto &b = *it, &a = *(it - 1);
  const double s = (x - a.first) / (b.first - a.first);
  return a.second + s * (b.second - a.second);
}

double FnptConfig::max_depth() const
{
  if (bathymetry.empty()) return depth;
  double m = 0;
  for (const auto &p : bathymetry) m = std::max(m, p.second);
  return m;
}

double FnptConfig::min_depth() const
{
  if (bathymetry.empty()) return depth;
  double m = 1e300;
  for (const auto &p : bathymetry) m = std::min(m, p.second);
  return m;
}

double stable_omega_dt(TimeIntegrator integrator)
{
  // RK4 is stable on the imaginary axis up to 2 sqrt(2); ABM4 (PECE) grows there, slowly up to
  // 0.8 (+0.7 % per step; design notes §1.7).
  return integrator == TimeIntegrator::abm4 ? 0.8 : 2.0 * std::sqrt(2.0);
}

double stability_bound(double surface_node_spacing, double gravity, TimeIntegrator integrator)
{
  // omega_max = sqrt(g lambda_max), lambda_max = 5.2 / dx_node (square top cells, Q2, the worst
  // case measured in the design notes §1.7).
  const double lambda_max = 5.2 / surface_node_spacing;
  return stable_omega_dt(integrator) / std::sqrt(gravity * lambda_max);
}

} // namespace hyflume::fnpt
