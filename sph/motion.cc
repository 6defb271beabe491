#include "sph/motion.h"

#include "waves/wavemaker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hyflume::sph {

RigidPlacement RigidState::placement(double x0, double z0) const
{
  return {std::cos(theta), std::sin(theta), x0, z0, dx, dz};
}

void RigidState::rest_of(double x, double z, double x0, double z0, double &px, double &pz) const
{
  const double c = std::cos(theta), s = std::sin(theta);
  const double rx = x - (x0 + dx), rz = z - (z0 + dz);
  px = x0 + c * rx + s * rz;
  pz = z0 - s * rx + c * rz;
}

FunctionMotion::FunctionMotion(Signal dx, Signal dz, Signal theta, double dt_fd)
  : dx_(std::move(dx)), dz_(std::move(dz)), theta_(std::move(theta)), h_(dt_fd)
{}

RigidState FunctionMotion::at(double t) const
{
  // Fourth-order central differences: f' = (-f2 + 8 f1 - 8 f-1 + f-2)/(12 h),
  // f'' = (-f2 + 16 f1 - 30 f0 + 16 f-1 - f-2)/(12 h^2).
  auto diff = [&](const Signal &f, double &v, double &d1, double &d2) {
    if (!f)
      {
        v = d1 = d2 = 0;
        return;
      }
    const double f0 = f(t), fp = f(t + h_), fm = f(t - h_), fp2 = f(t + 2 * h_), fm2 = f(t - 2 * h_);
    v = f0;
    d1 = (-fp2 + 8 * fp - 8 * fm + fm2) / (12 * h_);
    d2 = (-fp2 + 16 * fp - 30 * f0 + 16 * fm - fm2) / (12 * h_ * h_);
  };
  RigidState s;
  diff(dx_, s.dx, s.u, s.ax);
  diff(dz_, s.dz, s.w, s.az);
  diff(theta_, s.theta, s.omega, s.alpha);
  return s;
}

TimeSeriesMotion::TimeSeriesMotion(std::vector<double> t, std::vector<double> dx,
                                   std::vector<double> dz, std::vector<double> theta)
  : dx_(t, std::move(dx)), dz_(t, std::move(dz)), theta_(t, std::move(theta))
{}

RigidState TimeSeriesMotion::at(double t) const
{
  RigidState s;
  dx_.evaluate(t, s.dx, s.u, s.ax);
  dz_.evaluate(t, s.dz, s.w, s.az);
  theta_.evaluate(t, s.theta, s.omega, s.alpha);
  return s;
}

SpectralTranslation::SpectralTranslation(std::vector<double> frequency, std::vector<double> amplitude,
                                         std::vector<double> phase, double ramp_time)
  : f_(std::move(frequency)), a_(std::move(amplitude)), phi_(std::move(phase)), ramp_(ramp_time)
{}

RigidState SpectralTranslation::at(double t) const
{
  double x = 0, v = 0, acc = 0;
  for (std::size_t n = 0; n < f_.size(); ++n)
    {
      const double w = 2 * M_PI * f_[n], arg = w * t + phi_[n];
      x += a_[n] * std::cos(arg);
      v -= a_[n] * w * std::sin(arg);
      acc -= a_[n] * w * w * std::cos(arg);
    }
  // R(t) = (1 - cos(pi t/tr))/2 on [0, tr] (eq. 5.5): X = R x, X' = R' x + R x', X'' = R'' x + 2 R' x' + R x''.
  double R = 1, R1 = 0, R2 = 0;
  if (ramp_ > 0 && t < ramp_)
    {
      const double k = M_PI / ramp_;
      R = t <= 0 ? 0 : 0.5 * (1 - std::cos(k * t));
      R1 = t <= 0 ? 0 : 0.5 * k * std::sin(k * t);
      R2 = t <= 0 ? 0 : 0.5 * k * k * std::cos(k * t);
    }
  RigidState s;
  s.dx = R * x;
  s.u = R1 * x + R * v;
  s.ax = R2 * x + 2 * R1 * v + R * acc;
  return s;
}

PistonMotion::PistonMotion(std::shared_ptr<const waves::PaddleMotion> paddle) : paddle_(std::move(paddle)) {}

RigidState PistonMotion::at(double t) const
{
  RigidState s;
  s.dx = paddle_->position(t);
  s.u = paddle_->velocity(t);
  s.ax = paddle_->acceleration(t);
  return s;
}

FlapMotion::FlapMotion(std::shared_ptr<const waves::PaddleMotion> paddle, double arm)
  : paddle_(std::move(paddle)), arm_(arm)
{
  if (!(arm > 0)) throw std::invalid_argument("flap: the hinge must lie below the still-water level");
}

RigidState FlapMotion::at(double t) const
{
  // X = arm tan(phi) with phi the clockwise angle; theta = -phi (counter-clockwise positive).
  const double X = paddle_->position(t), V = paddle_->velocity(t), A = paddle_->acceleration(t);
  const double phi = std::atan(X / arm_);
  // d phi/dt = V arm/(arm^2 + X^2); d2 phi/dt2 = (A arm (arm^2 + X^2) - 2 X V^2 arm)/(arm^2 + X^2)^2.
  const double den = arm_ * arm_ + X * X;
  const double phid = V * arm_ / den;
  const double phidd = (A * arm_ * den - 2 * X * V * V * arm_) / (den * den);
  RigidState s;
  s.theta = -phi;
  s.omega = -phid;
  s.alpha = -phidd;
  return s;
}

} // namespace hyflume::sph
