// Set-ups shared by the SPH physics tests.
#pragma once

#include "sph/config.h"

#include <cmath>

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

} // namespace hyflume::sph::test_cases
