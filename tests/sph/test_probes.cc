// Pressure probes and their wet-fraction threshold (`Probes/Pressure wet fraction`): a probe on a
// wall under water reads the same with and without it, and a probe that sees only a lone splash
// particle reads that particle's pressure without it and 0 (dry) with it. Checked on the initial
// state of a tank at rest (the probes extrapolate as for a wall particle, Adami et al. 2012).
// Water-level gauges: the still-water level, a splash droplet high above the water, a dry column.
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

TEST(PressureProbes, WettedFractionColumnTellsAWettedSensorFromASplash)
{
  SphConfig c = tank_with_a_lone_particle(0.0);
  c.probe_write_wetted = true;
  c.probes.push_back({"bottom_face", ProbeType::pressure, 0.5, 0.0});
  c.probes.back().segment = true;
  c.probes.back().x1 = 1.5;
  c.probes.back().z1 = 0.0;
  // in the bottom-left corner: the walls take three quarters of the support there
  c.probes.push_back({"corner", ProbeType::pressure, 0.0, 0.02});
  Simulation with(c), without(tank_with_a_lone_particle(0.0));
  const auto names = with.probe_names();
  ASSERT_GE(names.size(), 6u);
  EXPECT_EQ(names[0], "under_water");
  EXPECT_EQ(names[1], "under_water_wet");
  EXPECT_EQ(names[2], "lone_particle");
  EXPECT_EQ(names[3], "lone_particle_wet");
  EXPECT_EQ(names[5], "bottom_face_wet");
  const auto v = with.probe_values(), v0 = without.probe_values();
  // The column only adds output: the readings are those without it, bit for bit.
  EXPECT_EQ(v[0], v0[0]);
  EXPECT_EQ(v[2], v0[1]);
  // Under water the fluid fills what the walls leave of the support: 1 to the kernel's lattice-sum
  // error, on the bottom face as on the side wall and in the corner.
  EXPECT_EQ(names[7], "corner_wet");
  EXPECT_NEAR(v[1], 1.0, 2e-3);
  EXPECT_NEAR(v[5], 1.0, 2e-3);
  EXPECT_NEAR(v[7], 1.0, 2e-3);
  // The lone particle, 1.5 dp from the face, fills a small part of the support: below the 1/2
  // that the threshold of the test above takes for wet, and above 0.
  EXPECT_GT(v[3], 0.0);
  EXPECT_LT(v[3], 0.25);
}

TEST(PressureProbes, MembraneReadingIsTheFluidsTimesTheWettedFraction)
{
  SphConfig fluid = tank_with_a_lone_particle(0.0), membrane = fluid;
  fluid.probe_write_wetted = true;
  membrane.probe_reading = SphConfig::PressureReading::membrane;
  Simulation f(fluid), m(membrane);
  const auto vf = f.probe_values(), vm = m.probe_values();
  // columns of `fluid`: under_water, under_water_wet, lone_particle, lone_particle_wet
  // Under water the membrane reads the fluid's pressure to the kernel's lattice-sum error.
  EXPECT_NEAR(vm[0] / vf[0], 1.0, 2e-3);
  EXPECT_LE(vm[0], vf[0]);
  // The lone splash particle covers a small part of the support: the dry rest reads 0.
  EXPECT_DOUBLE_EQ(vm[1], vf[2] * vf[3]);
  EXPECT_LT(std::abs(vm[1]), 0.25 * std::abs(vf[2]));
}

TEST(PressureProbes, MembraneForceOnAWallUnderWaterDownIntoTheCornerIsTheFluids)
{
  // The left wall's lower half, walked down into the corner with the bottom (the fluid on the left
  // of the direction of travel): its points near the corner see the bottom's dummy particles too.
  SphConfig fluid = tank_with_a_lone_particle(0.0);
  fluid.probes = {{"wall", ProbeType::force, 0.0, 0.5}};
  fluid.probes[0].x1 = 0.0;
  fluid.probes[0].z1 = 0.0;
  fluid.probes[0].segment = true;
  SphConfig membrane = fluid;
  membrane.probe_reading = SphConfig::PressureReading::membrane;
  Simulation f(fluid), m(membrane);
  const double fx = f.probe_values()[0], mx = m.probe_values()[0];
  // Hydrostatic load of the lower half metre of 1 m of water, rho g (1 - 0.25) 0.5 per unit
  // width, pushing the left wall to -x.
  EXPECT_NEAR(-fx / (1000.0 * 9.81 * 0.375), 1.0, 0.03);
  EXPECT_NEAR(mx / fx, 1.0, 2e-3);
}

namespace {
/// Still water 1 m deep in a tank 2 m long and 3 m tall (dp = 0.05), water-level gauges over it
/// and one over the dry right end; with `droplet`, one particle 1.5 m above the surface right over
/// the middle gauge, more than 5 R above the water (R = 2h = 0.2 m here), so that the gauge's first
/// collection of its column stops above the water and its march must collect the rest.
SphConfig still_water_with_gauges(bool droplet)
{
  SphConfig c;
  c.dp = 0.05;
  c.tank_length = 2.0;
  c.tank_height = 3.0;
  c.fluid_blocks = {{0, 0, 1.6, 1.0}};
  if (droplet) c.fluid_blocks.push_back({0.975, 2.475, 1.025, 2.525});
  c.sound_speed = 10 * std::sqrt(9.81 * 1.0);
  c.shifting = false;
  c.probes = {{"left", ProbeType::gauge, 0.3, 0.0},
              {"middle", ProbeType::gauge, 1.0, 0.0},
              {"over_the_dry_end", ProbeType::gauge, 1.85, 0.0}};
  return c;
}
} // namespace

TEST(WaterLevelGauges, ReadTheStillWaterLevelAndLookPastASplashDroplet)
{
  Simulation still(still_water_with_gauges(false)), splashed(still_water_with_gauges(true));
  ASSERT_EQ(splashed.particles().size(), still.particles().size() + 1);
  const auto v = still.probe_values(), w = splashed.probe_values();
  // The level where the water fills half of the kernel support: the still-water surface, the
  // top of the particles' volumes (the top row sits at 1 - dp/2).
  EXPECT_NEAR(v[0], 1.0, 0.1 * 0.05);
  EXPECT_NEAR(v[1], 1.0, 0.1 * 0.05);
  // A lone droplet fills less than half of the support: the gauge under it marches on down to the
  // water and reads its level. Its march starts above the droplet, so its levels (dp/4 apart) are
  // not those of the still water's march, and the interpolation between the two levels around
  // the crossing differs by far less than a hundredth of dp. The other gauge does not see it.
  EXPECT_NEAR(w[1], v[1], 0.01 * 0.05);
  EXPECT_EQ(w[0], v[0]);
  // No water under a gauge: no level (NaN, an empty cell in probes.csv's reader).
  EXPECT_TRUE(std::isnan(v[2]));
  EXPECT_TRUE(std::isnan(w[2]));
}
