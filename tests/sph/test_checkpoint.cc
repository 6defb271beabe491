// Checkpoints (Simulation::checkpoint, Simulation::restore): a simulation restored from a
// checkpoint continues exactly as the one that took it, bit for bit, through the impact of a
// coarse dam break, with dummy and with ghost walls, with the symplectic and the RK4 integrator,
// and in a moving tank. The restored simulation starts from the configuration's initial state, so
// anything the checkpoint missed would show as a difference.
#include "sph/simulation.h"
#include "small_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace hyflume::sph;

namespace {
void expect_restart_is_exact(const SphConfig &c, int steps_before, int steps_after)
{
  Simulation run(c);
  for (int k = 0; k < steps_before; ++k) run.step();
  const auto before = run.probe_values();
  const SimulationState state = run.checkpoint();
  // The re-sort of the checkpoint moves every field the probes read with its particle (the
  // pressure too): the same readings, to the round-off of sums taken in another order.
  const auto after = run.probe_values();
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t k = 0; k < before.size(); ++k)
    {
      if (std::isnan(before[k]) && std::isnan(after[k])) continue; // a gauge over a dry floor
      EXPECT_NEAR(after[k], before[k], 1e-9 * (1 + std::abs(before[k]))) << "probe column " << k;
    }
  Simulation resumed(c);
  resumed.restore(state);
  ASSERT_EQ(resumed.time(), run.time());
  for (int k = 0; k < steps_after; ++k)
    {
      run.step();
      resumed.step();
    }
  EXPECT_EQ(resumed.time(), run.time());
  EXPECT_EQ(resumed.statistics().steps, run.statistics().steps);
  const auto &a = run.particles(), &b = resumed.particles();
  ASSERT_EQ(a.size(), b.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    differ += a.x[i] != b.x[i] || a.z[i] != b.z[i] || a.u[i] != b.u[i] || a.w[i] != b.w[i] ||
              a.rho[i] != b.rho[i] || a.id[i] != b.id[i];
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(resumed.probe_values(), run.probe_values());
}
} // namespace

TEST(Checkpoints, DamBreakContinuesBitForBit)
{
  // The front reaches the right wall at about t = 0.35 s; 500 steps take it past 0.4 s.
  SphConfig c = test_cases::small_dam_break();
  c.probes = {{"wall", ProbeType::pressure, 1.6, 0.05}, {"bottom", ProbeType::pressure, 0.2, 0.0},
              {"gauge", ProbeType::gauge, 1.4, 0.0}};
  c.xsph_epsilon = 0.5; // the XSPH correction enters the drift: it must be saved
  expect_restart_is_exact(c, 150, 350);
}

TEST(Checkpoints, GhostWallsAndRk4ContinueBitForBit)
{
  SphConfig ghost = test_cases::small_dam_break();
  ghost.wall_model = WallModel::ghost;
  expect_restart_is_exact(ghost, 150, 200);
  expect_restart_is_exact(test_cases::small_dam_break(TimeIntegrator::rk4), 60, 100);
}

TEST(Checkpoints, PistonFlumeInARollingTankContinuesBitForBit)
{
  // Two moving bodies (the tank rolling about its bottom-left corner, a piston paddle in it): the
  // restored walls must be placed where the stopped run had them, with their velocity and
  // acceleration. A damping zone and a gauge in the tank frame too.
  SphConfig c = test_cases::piston_flume();
  auto zero = [](double) { return 0.0; };
  c.tank_motion = std::make_shared<FunctionMotion>(zero, zero, [](double t) { return 0.02 * std::sin(3.0 * t); });
  c.damping.x_start = 2.0;
  c.damping.length = 1.0;
  c.probes = {{"gauge", ProbeType::gauge, 1.5, 0.0}};
  expect_restart_is_exact(c, 200, 200);
}
