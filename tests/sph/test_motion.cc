// Prescribed rigid motions of walls (sph/motion.h): exactness and derivative consistency.
#include "sph/motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace hyflume::sph;

TEST(RigidMotion, PlaceAndRestOfAreInverseAndKinematicsIsTheTimeDerivativeOfPlace)
{
  // A body translating and rotating about its pivot (0.4, 0.1): the velocity and acceleration of a
  // body point from RigidState::kinematics equal the time derivatives of its placed position.
  FunctionMotion m([](double t) { return 0.2 * std::sin(1.3 * t); }, [](double t) { return 0.05 * t * t; },
                   [](double t) { return 0.3 * std::sin(2.1 * t); });
  const double x0 = 0.4, z0 = 0.1, px = 0.9, pz = -0.3, t = 0.7, h = 1e-4;
  auto pos = [&](double s, double &x, double &z) { m.at(s).place(px, pz, x0, z0, x, z); };
  double x, z, xp, zp, xm, zm;
  pos(t, x, z);
  pos(t + h, xp, zp);
  pos(t - h, xm, zm);
  const RigidState s = m.at(t);
  double bx, bz;
  s.rest_of(x, z, x0, z0, bx, bz);
  EXPECT_NEAR(bx, px, 1e-14);
  EXPECT_NEAR(bz, pz, 1e-14);
  double vx, vz, ax, az;
  s.kinematics(x, z, x0 + s.dx, z0 + s.dz, vx, vz, ax, az);
  EXPECT_NEAR(vx, (xp - xm) / (2 * h), 1e-7);
  EXPECT_NEAR(vz, (zp - zm) / (2 * h), 1e-7);
  EXPECT_NEAR(ax, (xp - 2 * x + xm) / (h * h), 1e-4);
  EXPECT_NEAR(az, (zp - 2 * z + zm) / (h * h), 1e-4);
}

TEST(RigidMotion, FunctionMotionDerivativesAreFourthOrderAccurate)
{
  FunctionMotion m([](double t) { return 0.1 * std::sin(3 * t); }, nullptr, nullptr);
  for (double t : {0.0, 0.4, 1.9})
    {
      const RigidState s = m.at(t);
      EXPECT_NEAR(s.dx, 0.1 * std::sin(3 * t), 1e-15);
      EXPECT_NEAR(s.u, 0.3 * std::cos(3 * t), 1e-11);
      EXPECT_NEAR(s.ax, -0.9 * std::sin(3 * t), 1e-6);
      EXPECT_EQ(s.dz, 0.0);
      EXPECT_EQ(s.theta, 0.0);
    }
}

TEST(RigidMotion, TimeSeriesHitsItsSamplesAndReproducesAQuadraticExactly)
{
  // Catmull-Rom tangents are central differences, exact for a quadratic on a uniform grid, so the
  // cubic Hermite interpolant of t^2 is t^2 itself between the end intervals.
  std::vector<double> t, x, zero;
  for (int i = 0; i <= 20; ++i)
    {
      t.push_back(0.1 * i);
      x.push_back(0.1 * i * 0.1 * i);
      zero.push_back(0.0);
    }
  TimeSeriesMotion m(t, x, zero, x);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(m.at(t[i]).dx, x[i], 1e-15);
  for (double s : {0.13, 0.77, 1.51})
    {
      const RigidState r = m.at(s);
      EXPECT_NEAR(r.dx, s * s, 1e-14);
      EXPECT_NEAR(r.u, 2 * s, 1e-12);
      EXPECT_NEAR(r.ax, 2.0, 1e-9);
      EXPECT_NEAR(r.theta, s * s, 1e-14);
      EXPECT_NEAR(r.omega, 2 * s, 1e-12);
    }
  // outside the record the end values hold, at rest
  EXPECT_EQ(m.at(-1).dx, 0.0);
  EXPECT_NEAR(m.at(5).dx, 4.0, 1e-15);
  EXPECT_EQ(m.at(5).u, 0.0);
  EXPECT_THROW(TimeSeriesMotion({0, 0}, {0, 1}, {0, 0}, {0, 0}), std::invalid_argument);
}

TEST(RigidMotion, SpectralTranslationIsTheRampedSumWithConsistentDerivatives)
{
  // Seed thesis eqs. 5.3-5.5: X = R(t) sum a_n cos(2 pi f_n t + phi_n), R the half-cosine ramp.
  const std::vector<double> f = {0.3, 0.55, 0.8}, a = {0.02, 0.01, 0.005}, phi = {0.1, 2.0, -1.0};
  const double tr = 3.0;
  SpectralTranslation m(f, a, phi, tr);
  EXPECT_EQ(m.at(0).dx, 0.0);
  EXPECT_EQ(m.at(0).u, 0.0);
  // (not across t = tr: the half-cosine ramp of eq. 5.5 has a jump of R'' = k^2/2 there)
  for (double t : {1.0, 2.9, 3.2, 7.3})
    {
      double x = 0;
      for (std::size_t n = 0; n < f.size(); ++n) x += a[n] * std::cos(2 * M_PI * f[n] * t + phi[n]);
      const double R = t < tr ? 0.5 * (1 - std::cos(M_PI * t / tr)) : 1.0;
      const double h = 1e-4;
      const RigidState s = m.at(t), sp = m.at(t + h), sm = m.at(t - h);
      EXPECT_NEAR(s.dx, R * x, 1e-15);
      EXPECT_NEAR(s.u, (sp.dx - sm.dx) / (2 * h), 1e-8);
      EXPECT_NEAR(s.ax, (sp.u - sm.u) / (2 * h), 1e-7);
      EXPECT_EQ(s.dz, 0.0);
    }
}
