// The sampler (fnpt/sampler.h) against the analytic linear standing wave of waves/
// (waves::LinearStandingWave): eta, u, w, u_t, w_t and p at interior points, at a recorded step
// and between two steps (Hermite in time); the phi_t of the acceleration-potential problem is
// what makes u_t, w_t and p. Also the flags for points outside the water.
#include "fnpt/sampler.h"
#include "waves/analytic_waves.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace hyflume::fnpt;

namespace {
struct Tank
{
  static constexpr double L = 2.0, h = 0.8, A = 1e-3; // kh = 1.257, kA = 1.6e-3
  FnptConfig config() const
  {
    FnptConfig c;
    c.length = L;
    c.depth = h;
    c.cells_x = 32;
    c.cells_z = 8;
    const double k = M_PI / L;
    c.initial_elevation = [k](double x) { return A * std::cos(k * x); };
    c.time_step = wave.omega() > 0 ? 2 * M_PI / wave.omega() / 80 : 0.01;
    return c;
  }
  hyflume::waves::LinearStandingWave wave{A, 1, L, h};
};

/// Largest error of the sampled fields over points of the tank, in units of the linear scales.
void compare(const PointSample &s, const hyflume::waves::FieldSample &ref, double omega, double &ev, double &ea, double &ep)
{
  const double rho = 1000, g = 9.81, A = Tank::A;
  ev = std::max({ev, std::abs(s.field.u - ref.u) / (A * omega), std::abs(s.field.w - ref.w) / (A * omega)});
  ea = std::max({ea, std::abs(s.field.ut - ref.ut) / (A * omega * omega), std::abs(s.field.wt - ref.wt) / (A * omega * omega)});
  ep = std::max(ep, std::abs(s.field.p - ref.p) / (rho * g * A));
}
} // namespace

TEST(FnptSampler, MatchesTheLinearStandingWaveAtAndBetweenSteps)
{
  Tank setup;
  const FnptConfig c = setup.config();
  NumericalWaveTank tank(c);
  FieldSampler sampler(tank);
  const double omega = setup.wave.omega();
  const double xs[] = {0.0, 0.31, 0.77, 1.0, 1.52, 2.0}, zs[] = {-0.8, -0.55, -0.3, -0.05};
  auto check_at = [&](double t, const char *what) {
    double ev = 0, ea = 0, ep = 0;
    for (double x : xs)
      for (double z : zs)
        {
          const PointSample s = sampler.sample(x, z, t);
          EXPECT_FALSE(s.above_surface || s.below_bed || s.outside) << x << ", " << z;
          compare(s, setup.wave.sample(x, z, t), omega, ev, ea, ep);
        }
    std::printf("%s t = %.4f s: velocity %.2e, acceleration %.2e, pressure %.2e (of A omega, A omega^2, rho g A)\n",
                what, t, ev, ea, ep);
    // Linear theory is itself O(kA) = 2e-3 off the nonlinear solution.
    EXPECT_LT(ev, 1e-2);
    EXPECT_LT(ea, 1e-2);
    EXPECT_LT(ep, 1e-2);
  };
  sampler.record();
  check_at(0.0, "at the initial state");
  // A quarter period and a bit: velocities are largest.
  const std::size_t steps = 23;
  for (std::size_t s = 0; s < steps; ++s) tank.step();
  sampler.record();
  const double t1 = tank.time();
  tank.step();
  sampler.record();
  const double t2 = tank.time();
  check_at(t2, "at a step");
  check_at(0.5 * (t1 + t2), "between steps");
  EXPECT_THROW(sampler.sample(0.5, -0.4, t1 - 0.5 * (t2 - t1)), std::out_of_range);

  // Outside the water: above the surface (moved onto it, p = 0), below the bed, beyond the ends.
  const PointSample above = sampler.sample(0.3, 0.5, t2);
  EXPECT_TRUE(above.above_surface);
  EXPECT_EQ(above.field.p, 0.0);
  EXPECT_NEAR(above.field.eta, setup.wave.elevation(0.3, t2), 1e-2 * Tank::A);
  EXPECT_TRUE(sampler.sample(0.3, -1.5, t2).below_bed);
  EXPECT_TRUE(sampler.sample(-0.1, -0.4, t2).outside);

  // The locator is O(1): thousands of points per step are cheap (printed, not asserted).
  std::vector<double> px(2000), pz(2000);
  for (std::size_t i = 0; i < px.size(); ++i)
    {
      px[i] = Tank::L * (i + 0.5) / px.size();
      pz[i] = -Tank::h * (0.05 + 0.9 * std::fmod(0.618 * i, 1.0));
    }
  std::vector<PointSample> out(px.size());
  const auto t0 = std::chrono::steady_clock::now();
  sampler.sample(px.data(), pz.data(), px.size(), 0.5 * (t1 + t2), out.data());
  const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("2000 points between two frames: %.2f ms\n", ms);
}
