#include "fnpt/sampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hyflume::fnpt {

void FieldSampler::record()
{
  auto frame = tank_.capture_frame();
  if (latest_ && NumericalWaveTank::frame_time(*frame) <= NumericalWaveTank::frame_time(*latest_))
    {
      latest_ = frame; // the same time again (e.g. after set_state): replace
      return;
    }
  previous_ = latest_;
  latest_ = frame;
}

double FieldSampler::earliest_time() const
{
  if (!latest_) throw std::out_of_range("FieldSampler: nothing recorded");
  return NumericalWaveTank::frame_time(previous_ ? *previous_ : *latest_);
}

double FieldSampler::latest_time() const
{
  if (!latest_) throw std::out_of_range("FieldSampler: nothing recorded");
  return NumericalWaveTank::frame_time(*latest_);
}

namespace {
/// Cubic Hermite interpolation on [0, h] at s = (t - t0)/h.
double hermite(double q0, double d0, double q1, double d1, double h, double s)
{
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * q0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * q1 + (s3 - s2) * h * d1;
}
} // namespace

void FieldSampler::sample(const double *x, const double *z, std::size_t n, double t, PointSample *out) const
{
  const double t1 = latest_time(), t0 = earliest_time();
  const double h = t1 - t0, tol = 1e-9 * std::max(h, 1e-12);
  if (t < t0 - tol || t > t1 + tol)
    throw std::out_of_range("FieldSampler: t = " + std::to_string(t) + " s outside the recorded interval [" +
                            std::to_string(t0) + ", " + std::to_string(t1) + "] s");
  if (!previous_ || h <= 0)
    {
      tank_.sample(*latest_, x, z, n, out);
      return;
    }
  const double s = std::clamp((t - t0) / h, 0.0, 1.0);
  // Both frames for all points at once (one collective call each on a distributed mesh).
  std::vector<PointSample> at0(n), at1(n);
  tank_.sample(*previous_, x, z, n, at0.data());
  tank_.sample(*latest_, x, z, n, at1.data());
  for (std::size_t i = 0; i < n; ++i)
    {
      const PointSample &a = at0[i], &b = at1[i];
      PointSample &r = out[i];
      r.field.eta = hermite(a.field.eta, a.eta_t, b.field.eta, b.eta_t, h, s);
      r.eta_t = (1 - s) * a.eta_t + s * b.eta_t;
      r.field.u = hermite(a.field.u, a.field.ut, b.field.u, b.field.ut, h, s);
      r.field.w = hermite(a.field.w, a.field.wt, b.field.w, b.field.wt, h, s);
      r.field.ut = (1 - s) * a.field.ut + s * b.field.ut;
      r.field.wt = (1 - s) * a.field.wt + s * b.field.wt;
      r.field.p = (1 - s) * a.field.p + s * b.field.p;
      r.p_t = (b.field.p - a.field.p) / h;
      r.above_surface = a.above_surface || b.above_surface;
      r.below_bed = a.below_bed || b.below_bed;
      r.outside = a.outside || b.outside;
    }
}

PointSample FieldSampler::sample(double x, double z, double t) const
{
  PointSample r;
  sample(&x, &z, 1, t, &r);
  return r;
}

double FieldSampler::elevation(double x, double t) const
{
  // z far below the surface: only eta and eta_t are used.
  return sample(x, -1e30, t).field.eta;
}

} // namespace hyflume::fnpt
