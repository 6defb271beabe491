// Damping ("numerical beach") zone: Newtonian cooling of eta and phi~ in both free-surface
// conditions, eta_t -= nu eta, phi~_t -= nu phi~, with
//     nu(x) = alpha omega ((x - x_d)/L_d)^2   on [x_d, x_d + L_d]
// (Cointe 1990; Clement 1996, J. Comput. Phys. 126; design notes §1.5). The quadratic ramp keeps
// the zone's own reflection small; L_d >= 1.5-2 wavelengths. The same term enters the Dirichlet
// data of the phi_t problem (the applied pressure p_a = rho nu phi~), so the pressure is
// consistent inside the zone.
#pragma once

#include "fnpt/config.h"

namespace hyflume::fnpt {

class DampingZone
{
public:
  explicit DampingZone(const DampingZoneConfig &c) : c_(c) {}
  bool enabled() const { return c_.enabled; }
  /// nu(x) [1/s].
  double coefficient(double x) const
  {
    if (!c_.enabled || x <= c_.start) return 0.0;
    const double s = (x - c_.start) / c_.length;
    const double r = s > 1 ? 1.0 : s;
    return c_.strength * c_.omega * r * r;
  }

private:
  DampingZoneConfig c_;
};

} // namespace hyflume::fnpt
