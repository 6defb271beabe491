// Wavemaker as Neumann data, on its mean position x = 0 (design notes §1.3, `mean_position`) or,
// for a piston with Geometry `moving`, on the face x = X(t) of the mesh mapped with the paddle
// (FlumeMesh::set_paddle; the normal stays (-1, 0), so the data below are the same).
//
// The paddle signal X(t) (displacement at the still-water level) comes from waves/ (transfer
// functions, second-order correction, spectra, Goring solitary paddle), so the SPH and FNPT
// wavemakers share one implementation. With outward normal n = (-1, 0) on x = 0:
//   piston:  d phi/dn = -U(t),                        U = X'(t)
//   flap:    d phi/dn = -U(t) (z - z_h)/(0 - z_h)  for z > z_h (hinge), 0 below (pedestal)
// and for the acceleration potential d phi_t/dn = the same with U' in place of U (the mean
// position does not move, so no convective term; on the moving face the term -U phi_zz of
// design notes §1.9 is omitted, which affects only the pressure near the paddle). The error of
// imposing the data at x = 0 instead of x = X(t) is O(S/lambda) at first order; at second order
// the mean position misses the -X phi_xx term (docs/validation/fnpt_second_order).
#pragma once

#include "fnpt/config.h"

#include <memory>
#include <string>

namespace hyflume::waves {
class PaddleMotion;
}

namespace hyflume::fnpt {

/// The paddle motion of a wavemaker configuration (waves::make_regular_paddle and friends; a
/// user formula is differentiated by central differences). Null for type none.
std::shared_ptr<const waves::PaddleMotion> make_paddle_motion(const WavemakerConfig &c, double depth,
                                                              double gravity);

class Wavemaker
{
public:
  /// `depth`: still-water depth at the paddle.
  Wavemaker(const WavemakerConfig &c, std::shared_ptr<const waves::PaddleMotion> motion, double depth);

  bool active() const { return c_.type != WavemakerType::none && motion_ != nullptr; }
  double position(double t) const;     // X(t) at the still-water level [m]
  double velocity(double t) const;     // [m/s]
  double acceleration(double t) const; // [m/s^2]

  /// Horizontal paddle velocity at height z divided by U (1 for a piston, linear for a flap).
  double profile(double z) const;
  /// d phi/dn and d phi_t/dn on x = 0 at height z.
  double normal_velocity(double z, double t) const { return -velocity(t) * profile(z); }
  double normal_acceleration(double z, double t) const { return -acceleration(t) * profile(z); }

private:
  WavemakerConfig c_;
  std::shared_ptr<const waves::PaddleMotion> motion_;
  double depth_;
};

} // namespace hyflume::fnpt
