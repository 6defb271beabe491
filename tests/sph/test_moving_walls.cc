// Moving dummy-particle walls (issue 3, §4 ctest checks) at coarse resolution.
//  - A piston wavemaker with a prescribed motion: every wall particle of the paddle sits exactly
//    where the imposed motion puts it and carries its velocity and acceleration; the fluid mass
//    is conserved to round-off and no fluid particle enters a wall.
//  - A tank accelerated horizontally holds its water in the tilted hydrostatic state: in the tank
//    frame the water feels the body force -a, so the bottom pressure falls linearly along the
//    direction of the acceleration with slope dp/dx = -rho0 a (Euler's equation in the
//    accelerated frame; the free surface tilts with slope -a/g). This needs the wall acceleration
//    in the Adami et al. (2012) wall pressure, eq. (27) there: without it the tilt is wrong.
#include "sph/simulation.h"
#include "small_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

using namespace hyflume::sph;

TEST(MovingWalls, PistonFollowsTheImposedMotionAndConservesMass)
{
  const double a = 0.05, w = 2.5; // stroke 0.1 m
  auto dx = [=](double t) { return a * std::sin(w * t); };
  const SphConfig c = test_cases::piston_flume(a, w);
  Simulation sim(c);
  const double m0 = sim.integrals().mass;
  const std::size_t n0 = sim.particles().n_fluid;
  double worst_position = 0, worst_velocity = 0, worst_acceleration = 0;
  std::size_t paddle_particles = 0;
  while (sim.time() < 2.0)
    {
      sim.step();
      const double t = sim.time();
      const auto &ps = sim.particles();
      paddle_particles = 0;
      for (std::size_t i = 0; i < ps.size(); ++i)
        {
          if (ps.kind[i] != ParticleKind::wall || ps.body[i] != 1) continue;
          ++paddle_particles;
          worst_position = std::max({worst_position, std::abs(ps.x[i] - (ps.x_rest[i] + dx(t))),
                                     std::abs(ps.z[i] - ps.z_rest[i])});
          worst_velocity = std::max({worst_velocity, std::abs(ps.wall_u[i] - a * w * std::cos(w * t)),
                                     std::abs(ps.wall_w[i])});
          worst_acceleration = std::max(worst_acceleration,
                                        std::abs(ps.wall_ax[i] + a * w * w * std::sin(w * t)));
        }
      ASSERT_EQ(sim.particles_inside_walls(), 0u) << "t = " << t;
    }
  EXPECT_GT(paddle_particles, 0u);
  EXPECT_LT(worst_position, 1e-14);           // placed from the rest position: exact
  EXPECT_LT(worst_velocity, 1e-8 * a * w);    // 4th-order central differences of the formula
  EXPECT_LT(worst_acceleration, 1e-6 * a * w * w);
  EXPECT_EQ(sim.particles().n_fluid, n0);
  EXPECT_NEAR(sim.integrals().mass, m0, 1e-13 * m0);
  EXPECT_EQ(sim.statistics().wall_reflections, 0u) << "the wall pressure alone must hold the water";
}

namespace {
// Horizontal tank motion x_T(t) with acceleration a0 R(t), R the half-cosine ramp over tr
// (R = (1 - cos(pi t / tr)) / 2, then 1): integrated twice by hand.
double accelerated_tank_position(double t, double a0, double tr)
{
  const double k = M_PI / tr;
  auto ramp_x = [&](double s) { return a0 / 2 * (s * s / 2 + (std::cos(k * s) - 1) / (k * k)); };
  if (t <= tr) return ramp_x(t);
  const double v_tr = a0 / 2 * tr; // sin(k tr) = 0
  return ramp_x(tr) + v_tr * (t - tr) + a0 / 2 * (t - tr) * (t - tr);
}

struct TiltResult
{
  double slope, expected, incompressible, reflections;
};

TiltResult accelerated_tank_tilt(double a0, WallModel model, bool shifting)
{
  const double L = 1.0, d = 0.5, g = 9.81, tr = 2.0;
  SphConfig c;
  c.dp = d / 40;
  c.tank_length = L;
  c.tank_height = 0.9;
  c.fluid_blocks = {{0, 0, L, d}};
  c.sound_speed = 10 * std::sqrt(g * d);
  c.wall_model = model;
  c.shifting = shifting;
  auto zero = [](double) { return 0.0; };
  c.tank_motion = std::make_shared<FunctionMotion>(
      [=](double t) { return accelerated_tank_position(t, a0, tr); }, zero, zero);
  const double T1 = 2 * M_PI / std::sqrt(g * M_PI / L * std::tanh(M_PI * d / L));
  const double t_end = tr + 0.3 + T1;
  c.motion_horizon = t_end;
  const std::vector<double> xs = {0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85};
  for (std::size_t k = 0; k < xs.size(); ++k)
    c.probes.push_back({"bottom" + std::to_string(k), ProbeType::pressure, xs[k], 0.0});
  Simulation sim(c);
  // Average the bottom pressures over the last second (about one period of the first sloshing
  // mode, T1 = 1.18 s, and many acoustic periods), then fit a straight line.
  std::vector<double> sum(xs.size(), 0.0);
  std::size_t n = 0;
  double next = 0;
  while (sim.time() < t_end)
    {
      sim.step();
      if (sim.time() < t_end - T1 || sim.time() < next) continue;
      next = sim.time() + 0.005;
      const auto v = sim.probe_values();
      for (std::size_t k = 0; k < xs.size(); ++k) sum[k] += v[k];
      ++n;
    }
  const double xm = std::accumulate(xs.begin(), xs.end(), 0.0) / xs.size();
  double pm = 0;
  for (auto &s : sum) { s /= n; pm += s / xs.size(); }
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < xs.size(); ++k)
    {
      sxy += (xs[k] - xm) * (sum[k] - pm);
      sxx += (xs[k] - xm) * (xs[k] - xm);
    }
  // The weakly compressible fluid is denser where the pressure is higher: in the exact steady
  // state of the modelled equations dp/dx = -rho(p) a, with rho(p) from the Tait equation of state
  // (rho/rho0 = 1 + p/(rho0 c0^2) to first order: +1 % at the bottom of this tank).
  const double rho_bottom = sim.scheme().eos().density(pm);
  return {sxy / sxx, -rho_bottom * a0, -c.rho0 * a0, double(sim.statistics().wall_reflections)};
}
} // namespace

void expect_tilt(WallModel model, const char *name, bool shifting)
{
  const double a0 = 0.2 * 9.81;
  const TiltResult r = accelerated_tank_tilt(a0, model, shifting);
  std::printf("accelerated tank (%s walls, shifting %s) a = %.3f m/s^2: bottom dp/dx = %.2f Pa/m, expected "
              "-rho(p) a = %.2f (error %.2f %%; -rho0 a = %.2f), wall reflections %.0f\n",
              name, shifting ? "on" : "off", a0, r.slope, r.expected, 100 * (r.slope / r.expected - 1),
              r.incompressible, r.reflections);
  ::testing::Test::RecordProperty("tilt_error", std::to_string(r.slope / r.expected - 1));
  EXPECT_NEAR(r.slope / r.expected, 1.0, 0.01);
}

TEST(MovingWalls, AcceleratedTankHoldsTheTiltedHydrostaticPressure)
{
  // The wall model alone, without particle shifting, as the bundled non-violent cases run.
  expect_tilt(WallModel::dummy, "dummy", false);
}

TEST(MovingWalls, AcceleratedTankWithConsistentShiftingHoldsTheTiltedHydrostaticPressure)
{
  // With the default shifting (Sun et al.'s full strength, the divergence seeing the shifts). When
  // the continuity density did not follow the shifts, the tilt came out 2.0 % low at strength 1/4
  // and 4.0 % low at full strength (docs/theory.md, "Particle shifting").
  expect_tilt(WallModel::dummy, "dummy", true);
  expect_tilt(WallModel::ghost, "ghost", true);
}

TEST(MovingWalls, AcceleratedTankWithGhostWallsHoldsTheTiltedHydrostaticPressure)
{
  // The ghost particles mirror the fluid across the moving walls (seed eqs. 4.1-4.2) with the
  // pressure carried by g - a_w.
  expect_tilt(WallModel::ghost, "ghost", false);
}
