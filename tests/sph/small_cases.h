// Set-ups shared by the SPH physics tests.
#pragma once

#include "sph/config.h"
#include "sph/motion.h"

#include <cmath>
#include <memory>

namespace hyflume::sph::test_cases {

/// A 0.4 m square column of water at the left wall of a 1.6 m x 1 m tank, dp = 0.02 (20 particles
/// over its height), c0 = 10 sqrt(g H): a coarse dam break whose front hits the right wall at about
/// t = 0.35 s.
inline SphConfig small_dam_break(TimeIntegrator integrator = TimeIntegrator::symplectic)
{
  SphConfig c;
  c.dp = 0.02;
  c.tank_length = 1.6;
  c.tank_height = 1.0;
  c.fluid_blocks = {{0, 0, 0.4, 0.4}};
  c.sound_speed = 10 * std::sqrt(9.81 * 0.4);
  c.integrator = integrator;
  return c;
}

/// A piston flume: a 3 m x 0.8 m tank, water 0.5 m deep beyond the paddle face at x = 0.3 m,
/// dp = 0.025, the paddle at x = a sin(w t) (default a = 0.05 m, w = 2.5 rad/s: a stroke of 0.1 m),
/// its motion tabulated for 2 s.
inline SphConfig piston_flume(double a = 0.05, double w = 2.5)
{
  SphConfig c;
  c.dp = 0.025;
  c.tank_length = 3.0;
  c.tank_height = 0.8;
  c.fluid_blocks = {{0.3, 0, 3.0, 0.5}};
  c.sound_speed = 10 * std::sqrt(9.81 * 0.5);
  auto zero = [](double) { return 0.0; };
  c.wavemaker.type = WavemakerType::piston;
  c.wavemaker.x0 = 0.3;
  c.wavemaker.max_excursion = a;
  c.wavemaker.motion = std::make_shared<FunctionMotion>([=](double t) { return a * std::sin(w * t); }, zero, zero);
  c.motion_horizon = 2.0;
  return c;
}

} // namespace hyflume::sph::test_cases
