// Prescribed rigid-body motions of walls: translation of a reference point (the pivot) and
// rotation about it, with the first two time derivatives, which enter the wall boundary conditions
// (Adami et al. 2012 pressure with the wall acceleration; Marrone et al. 2013 velocity).
#pragma once

#include "waves/time_series.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hyflume::waves {
class PaddleMotion;
}

namespace hyflume::sph {

/// Displacement (dx, dz) of the pivot from its rest position and rotation theta about it
/// (counter-clockwise, radians), with velocities and accelerations.
/// The map from the rest configuration to the current one of a body with pivot (x0, z0), with the
/// rotation's cosine and sine computed once for all the points it places (the wall particles at
/// every stage: four trigonometric calls per particle were a third of the wall-motion cost).
struct RigidPlacement
{
  double c = 1, s = 0, x0 = 0, z0 = 0, dx = 0, dz = 0;
  void operator()(double px, double pz, double &x, double &z) const
  {
    const double rx = px - x0, rz = pz - z0;
    x = x0 + dx + c * rx - s * rz;
    z = z0 + dz + s * rx + c * rz;
  }
  /// The inverse: a current point back to the rest configuration (RigidState::rest_of without
  /// evaluating cos and sin again, for loops over particles).
  void rest_of(double x, double z, double &px, double &pz) const
  {
    const double rx = x - (x0 + dx), rz = z - (z0 + dz);
    px = x0 + c * rx + s * rz;
    pz = z0 - s * rx + c * rz;
  }
};

struct RigidState
{
  double dx = 0, dz = 0, theta = 0;
  double u = 0, w = 0, omega = 0;
  double ax = 0, az = 0, alpha = 0;

  /// The placement of points of a body with rest pivot (x0, z0) at this state.
  RigidPlacement placement(double x0, double z0) const;
  /// Maps a point given in the rest configuration to its position at this state.
  void place(double px, double pz, double x0, double z0, double &x, double &z) const
  {
    placement(x0, z0)(px, pz, x, z);
  }
  /// Velocity and acceleration of the body at the (current) point (x, z); (xc, zc) is the current
  /// pivot position. v = V + omega x r, a = A + alpha x r - omega^2 r, r from the current pivot
  /// (2D: omega along y out of the x-z plane, counter-clockwise positive).
  void kinematics(double x, double z, double xc, double zc, double &vx, double &vz, double &accx,
                  double &accz) const
  {
    const double rx = x - xc, rz = z - zc;
    vx = u - omega * rz;
    vz = w + omega * rx;
    accx = ax - alpha * rz - omega * omega * rx;
    accz = az + alpha * rx - omega * omega * rz;
  }
  /// Maps a current point back to the rest configuration.
  void rest_of(double x, double z, double x0, double z0, double &px, double &pz) const;
};

class RigidMotion
{
public:
  virtual ~RigidMotion() = default;
  virtual RigidState at(double t) const = 0;
};

/// dx, dz, theta given as functions of t (from the case file's formulas); velocities and
/// accelerations by central differences of step `dt_fd` (fourth-order stencils).
class FunctionMotion : public RigidMotion
{
public:
  using Signal = std::function<double(double)>;
  FunctionMotion(Signal dx, Signal dz, Signal theta, double dt_fd = 1e-4);
  RigidState at(double t) const override;

private:
  Signal dx_, dz_, theta_;
  double h_;
};

/// dx, dz, theta sampled in a table (e.g. a CSV file), each interpolated by waves::TabulatedSignal
/// (cubic Hermite, Catmull-Rom tangents: the velocity is continuous, the acceleration piecewise
/// linear); before the first sample the first value holds, after the last the last.
class TimeSeriesMotion : public RigidMotion
{
public:
  TimeSeriesMotion(std::vector<double> t, std::vector<double> dx, std::vector<double> dz,
                   std::vector<double> theta);
  RigidState at(double t) const override;

private:
  waves::TabulatedSignal dx_, dz_, theta_;
};

/// A horizontal translation X(t) = R(t) sum_n a_n cos(2 pi f_n t + phi_n) from spectral components
/// (random tank excitation from a Bretschneider spectrum, seed thesis eqs. 5.3-5.5), with the
/// half-cosine ramp R of eq. 5.5; velocity and acceleration analytic.
class SpectralTranslation : public RigidMotion
{
public:
  SpectralTranslation(std::vector<double> frequency, std::vector<double> amplitude,
                      std::vector<double> phase, double ramp_time);
  RigidState at(double t) const override;

private:
  std::vector<double> f_, a_, phi_;
  double ramp_;
};

/// A piston wavemaker: the paddle translates horizontally with X(t) of a waves::PaddleMotion.
class PistonMotion : public RigidMotion
{
public:
  explicit PistonMotion(std::shared_ptr<const waves::PaddleMotion> paddle);
  RigidState at(double t) const override;

private:
  std::shared_ptr<const waves::PaddleMotion> paddle_;
};

/// A flap wavemaker hinged `arm` below the still-water level: the paddle displacement X(t) at the
/// still-water level sets theta = -atan(X / arm) (positive X toward +x rotates the top to +x,
/// i.e. clockwise about the hinge).
class FlapMotion : public RigidMotion
{
public:
  FlapMotion(std::shared_ptr<const waves::PaddleMotion> paddle, double arm);
  RigidState at(double t) const override;

private:
  std::shared_ptr<const waves::PaddleMotion> paddle_;
  double arm_;
};

} // namespace hyflume::sph
