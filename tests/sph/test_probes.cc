// Pressure probes and their wet-fraction threshold (`Probes/Pressure wet fraction`): a probe on a
// wall under water reads the same with and without it, and a probe that sees only a lone splash
// particle reads that particle's pressure without it and 0 (dry) with it. Checked on the initial
// state of a tank at rest (the probes extrapolate as for a wall particle, Adami et al. 2012).
#include "sph/simulation.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hyflume::sph;

namespace {
SphConfig tank_with_a_lone_particle(double wet_fraction)
{
  SphConfig c;
  c.dp = 0.05;
  c.tank_length = 2.0;
  c.tank_height = 1.5;
  // 1 m of water, and one particle in the air next to the right wall, 1.5 dp from its face.
  c.fluid_blocks = {{0, 0, 2.0, 1.0}, {1.9, 1.1, 1.95, 1.15}};
  c.sound_speed = 10 * std::sqrt(9.81 * 1.0);
  c.shifting = false;
  c.probe_wet_fraction = wet_fraction;
  c.probes = {{"under_water", ProbeType::pressure, 0.0, 0.5},
              {"lone_particle", ProbeType::pressure, 2.0, 1.125}};
  return c;
}
} // namespace

TEST(PressureProbes, WetFractionTurnsALoneSplashParticleDry)
{
  Simulation all(tank_with_a_lone_particle(0.0)), wet(tank_with_a_lone_particle(0.5));
  ASSERT_EQ(all.particles().size(), wet.particles().size());
  const auto p_all = all.probe_values(), p_wet = wet.probe_values();
  const double rho_g = 1000.0 * 9.81;
  // Under water the fluid fills the support's half: the threshold changes nothing (bit for bit),
  // and the reading is the hydrostatic pressure of the initial state at 0.5 m depth.
  EXPECT_EQ(p_all[0], p_wet[0]);
  EXPECT_NEAR(p_all[0] / (rho_g * 0.5), 1.0, 0.05);
  // The lone particle alone gives the unthresholded probe a reading (its own pressure, extrapolated
  // to the wall), which a wetted-fraction threshold of 1/2 turns into 0: it fills about a tenth of
  // the support's half.
  EXPECT_NE(p_all[1], 0.0);
  EXPECT_EQ(p_wet[1], 0.0);
}
