// The FNPT tank as a source of water kinematics for other solvers (the coupling module wraps it
// as a waves::WaveField; fnpt/ knows nothing of SPH). Design notes §2.5.
//
// What it gives at any point (x, z) and any time t between the last two recorded steps:
//   eta, eta_t (surface elevation and its rate at x), u, w (grad phi), u_t, w_t (grad phi_t,
//   the Eulerian accelerations at the fixed point), p (Bernoulli with phi_t from the
//   acceleration-potential problem) and p_t.
// How: record() freezes the evaluated state of the tank after a step (geometry, phi and phi_t:
// one extra back-solve, no extra factorisation). A point is located in O(1) by the sigma
// locator (column from x, layer from the inverted sigma map; no general point search), and
// phi, grad phi, phi_t, grad phi_t come from the cell's FE_Q(p) shape functions on the exact
// degree-p geometry. Between two frames t0 < t1, eta, u and w are cubic Hermite in time (value
// and time derivative at both ends: third-order accurate); u_t, w_t and p are linear and p_t is
// the difference quotient of the frames (first order).
//
// Points above the discrete free surface are moved onto it (surface velocity, p = 0) and
// flagged; points below the bed are moved onto it, points outside 0 <= x <= L clamped; all
// flagged in PointSample (design notes §2.5: such points must not silently return zero).
//
// Velocities are cellwise gradients of the FE potential, so they jump slightly across cell
// faces (design notes §1.9); the jump falls with the mesh like the gradient error.
#pragma once

#include "fnpt/wave_tank.h"

#include <memory>

namespace hyflume::fnpt {

class FieldSampler
{
public:
  explicit FieldSampler(const NumericalWaveTank &tank) : tank_(tank) {}

  /// Records the tank's state at its current time (call after every step the coupling uses).
  void record();
  bool empty() const { return !latest_; }
  double earliest_time() const;
  double latest_time() const;

  /// Everything at (x, z, t), earliest_time() <= t <= latest_time() (throws std::out_of_range
  /// otherwise, with a tolerance of 1e-9 of the step).
  PointSample sample(double x, double z, double t) const;
  void sample(const double *x, const double *z, std::size_t n, double t, PointSample *out) const;
  double elevation(double x, double t) const;

private:
  const NumericalWaveTank &tank_;
  std::shared_ptr<const FieldFrame> previous_, latest_;
};

} // namespace hyflume::fnpt
