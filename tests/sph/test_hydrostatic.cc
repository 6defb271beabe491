// Water at rest in a tank (issue 2, §5): depth d = 1 m, 40 particles over the depth, 5 s.
// Analytic reference: p = rho0 g (d - z), u = 0. Checks, after the first second: max |u| below
// 0.5 % of sqrt(g d), bottom pressure within 1 % of rho0 g d, no particle inside a wall, and a
// total energy (kinetic + potential + elastic) that never grows. The bottom pressure is read as a
// gauge would: averaged over 0.1 s windows, which removes the acoustic ringing of the weakly
// compressible fluid (period 2 L / c0 = 0.13 s, amplitude ~0.4 % of rho0 g d); the instantaneous
// worst case is printed too.
#include "sph/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace hyflume::sph;

namespace {
SphConfig hydrostatic_tank(WallModel model = WallModel::dummy)
{
  SphConfig c;
  c.wall_model = model;
  c.dp = 1.0 / 40;
  c.tank_length = 2.0;
  c.tank_height = 1.2;
  c.fluid_blocks = {{0, 0, 2.0, 1.0}};
  c.sound_speed = 10 * std::sqrt(9.81 * 1.0);
  // Shifting moves particles without doing work on them; water at rest needs none.
  c.shifting = false;
  c.probes = {{"bottom", ProbeType::pressure, 1.0, 0.0}};
  return c;
}
} // namespace

void check_tank_at_rest(WallModel model)
{
  const SphConfig c = hydrostatic_tank(model);
  Simulation sim(c);
  const double d = 1.0, g = c.gravity, rho0 = c.rho0;
  auto energy = [&] {
    const auto in = sim.integrals();
    return in.kinetic + in.potential + in.internal;
  };
  const double e0 = energy(), mass0 = sim.integrals().mass;
  // Energy may only decrease; allow the round-off of summing ~1e4 J over 3200 particles and the
  // O(dt^2) exchange between kinetic and elastic energy within a step.
  const double energy_tol = 1e-6 * e0;
  double e_prev_max = e0, max_speed_after_1s = 0, worst_bottom = 0, worst_window = 0;
  double next_sample = 0.01, window_sum = 0;
  std::size_t samples = 0, window_n = 0;
  while (sim.time() < 5.0)
    {
      sim.step();
      if (sim.time() < next_sample) continue;
      next_sample += 0.01;
      const double e = energy();
      ASSERT_LE(e, e0 + energy_tol) << "energy grew at t = " << sim.time();
      e_prev_max = std::max(e_prev_max, e);
      ASSERT_EQ(sim.particles_inside_walls(), 0u) << "t = " << sim.time();
      if (sim.time() >= 1.0)
        {
          const auto &ps = sim.particles();
          for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] == ParticleKind::fluid)
              max_speed_after_1s = std::max(max_speed_after_1s, std::hypot(ps.u[i], ps.w[i]));
          const double pb = sim.probe_values()[0];
          worst_bottom = std::max(worst_bottom, std::abs(pb / (rho0 * g * d) - 1.0));
          ++samples;
          window_sum += pb;
          if (++window_n == 10)
            {
              worst_window = std::max(worst_window, std::abs(window_sum / 10 / (rho0 * g * d) - 1.0));
              window_sum = 0;
              window_n = 0;
            }
        }
    }
  EXPECT_GT(samples, 390u);
  EXPECT_LT(max_speed_after_1s, 0.005 * std::sqrt(g * d));
  EXPECT_LT(worst_window, 0.01) << "bottom pressure (0.1 s averages) vs rho0 g d";
  EXPECT_EQ(sim.integrals().mass, mass0); // particle masses are constant: exact
  EXPECT_EQ(sim.statistics().wall_reflections, 0u) << "the wall pressure alone must hold the water";
  ::testing::Test::RecordProperty("max_speed_over_sqrt_gd", std::to_string(max_speed_after_1s / std::sqrt(g * d)));
  ::testing::Test::RecordProperty("bottom_pressure_worst_window_error", std::to_string(worst_window));
  std::printf("hydrostatic (%s walls): max|u|/sqrt(gd) after 1 s = %.3e, worst |p_bottom/(rho g d) - 1| = %.3e "
              "(0.1 s averages), %.3e (instantaneous), E(5 s)/E(0) - 1 = %.3e\n",
              model == WallModel::ghost ? "ghost" : "dummy", max_speed_after_1s / std::sqrt(g * d), worst_window,
              worst_bottom, energy() / e0 - 1);
}

TEST(Hydrostatic, TankAtRestStaysAtRest)
{
  check_tank_at_rest(WallModel::dummy);
}

TEST(Hydrostatic, TankWithGhostWallsStaysAtRest)
{
  check_tank_at_rest(WallModel::ghost);
}
