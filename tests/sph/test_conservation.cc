// Conservation and failure handling of the standalone solver on a coarse dam break.
#include "sph/geometry.h"
#include "sph/kernels.h"
#include "sph/neighbour_search.h"
#include "sph/simulation.h"
#include "small_cases.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdio>

using namespace hyflume::sph;

namespace {
using test_cases::small_dam_break;
/// A block of water without gravity, at zero pressure, with an initial velocity, in a square tank
/// of side L (dp = 0.02, no shifting).
SphConfig weightless_block(double L, Rectangle block,
                           std::function<void(double, double, double &, double &)> velocity)
{
  SphConfig c;
  c.dp = 0.02;
  c.gravity = 0;
  c.tank_length = L;
  c.tank_height = L;
  c.fluid_blocks = {block};
  c.initial_velocity = std::move(velocity);
  c.hydrostatic_initial_pressure = false;
  c.shifting = false;
  return c;
}
} // namespace

TEST(Conservation, MassIsConservedToRoundOff)
{
  for (auto integrator : {TimeIntegrator::symplectic, TimeIntegrator::rk4})
    {
      Simulation sim(small_dam_break(integrator));
      const double m0 = sim.integrals().mass;
      const std::size_t n0 = sim.particles().n_fluid;
      while (sim.time() < 0.4) sim.step();
      EXPECT_EQ(sim.particles().n_fluid, n0);
      // The same masses summed in another order: equal to the last bits.
      EXPECT_NEAR(sim.integrals().mass, m0, 1e-13 * m0);
    }
}

TEST(Conservation, LinearMomentumOfFreeFluid)
{
  // Without gravity and walls out of reach, the pressure, viscous and diffusive terms are
  // antisymmetric in pairs: the total momentum of a drop with an initial velocity stays put.
  SphConfig c = weightless_block(4.0, {1.5, 1.5, 2.0, 2.0}, [](double x, double z, double &u, double &w) {
    u = 0.3 + 0.2 * std::sin(5 * z);
    w = 0.1 * std::cos(4 * x);
  });
  c.sound_speed = 10.0;
  Simulation sim(c);
  auto momentum = [&](double &px, double &pz) {
    px = pz = 0;
    const auto &ps = sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::fluid)
        {
          px += ps.mass[i] * ps.u[i];
          pz += ps.mass[i] * ps.w[i];
        }
  };
  double px0, pz0;
  momentum(px0, pz0);
  while (sim.time() < 0.3) sim.step();
  double px, pz;
  momentum(px, pz);
  const double scale = std::hypot(px0, pz0);
  EXPECT_NEAR(px, px0, 1e-10 * scale);
  EXPECT_NEAR(pz, pz0, 1e-10 * scale);
}

namespace {
/// Runs `run` and expects a NumericalFailure whose message says `what` and names the time, the
/// step and the place.
template <class Run>
void expect_named_failure(Run &&run, const std::string &what)
{
  try
    {
      run();
      FAIL() << "no failure reported";
    }
  catch (const NumericalFailure &e)
    {
      const std::string msg = e.what();
      for (const std::string &word : {what, std::string("t = "), std::string("step"), std::string("(x, z)")})
        EXPECT_NE(msg.find(word), std::string::npos) << word << " missing in: " << msg;
    }
}
} // namespace

namespace {
/// Runs c for `duration` and compares, over the fluid particles that `pick` selects at the start,
/// the change of their continuity density with the change of their exact kernel density
/// sum_j m_j W_ij over fluid and dummy particles (an independent measure of the particle
/// geometry). Returns sum |d rho_cont - d rho_kernel| / sum |d rho_kernel|; first_row_ratio is the
/// mean d rho_cont / d rho_kernel of the picked particles in the first row above the bottom.
double continuity_against_geometry(const SphConfig &c, double duration,
                                   const std::function<bool(double x, double z)> &pick,
                                   double &first_row_ratio, std::size_t &picked, std::size_t &first_row)
{
  Simulation sim(c);
  const WendlandC2 K(c.smoothing_length());
  auto kernel_density = [&](std::size_t i) {
    const auto &ps = sim.particles();
    double s = 0;
    for (std::size_t j = 0; j < ps.size(); ++j)
      s += ps.mass[j] * K.W(std::hypot(ps.x[i] - ps.x[j], ps.z[i] - ps.z[j]));
    return s;
  };
  std::vector<std::uint32_t> ids;
  std::vector<double> rho0, kernel0;
  {
    const auto &ps = sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::fluid && pick(ps.x[i], ps.z[i]))
        {
          ids.push_back(ps.id[i]);
          rho0.push_back(ps.rho[i]);
          kernel0.push_back(kernel_density(i));
        }
  }
  picked = ids.size();
  while (sim.time() < duration) sim.step();
  const auto &ps = sim.particles();
  double diff = 0, change = 0;
  first_row_ratio = 0;
  first_row = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    {
      if (ps.kind[i] != ParticleKind::fluid) continue;
      const auto it = std::find(ids.begin(), ids.end(), ps.id[i]);
      if (it == ids.end()) continue;
      const std::size_t k = it - ids.begin();
      const double d_cont = ps.rho[i] - rho0[k], d_geom = kernel_density(i) - kernel0[k];
      diff += std::abs(d_cont - d_geom);
      change += std::abs(d_geom);
      if (ps.z[i] < c.dp) { first_row_ratio += d_cont / d_geom; ++first_row; }
    }
  if (first_row > 0) first_row_ratio /= first_row;
  return diff / change;
}
} // namespace

TEST(Conservation, ContinuityDensityFollowsTheParticleGeometryAtAWall)
{
  // Water moving down onto the bottom (no gravity, no diffusion, no shifting): the continuity
  // density must change as the particle geometry does, Delta rho_i = Delta sum_j m_j W_ij over
  // fluid and dummy particles (the exact kernel density, an independent measure). The
  // continuity equation is the time derivative of that sum when every neighbour moves with the
  // velocity it is given; a dummy particle given the mirrored fluid velocity instead of the
  // wall's doubled the compression next to the wall (the cause of the near-wall compaction and
  // volume loss in violent sloshing; docs/theory.md, "Walls").
  SphConfig c = weightless_block(1.0, {0, 0, 1.0, 0.4}, [](double, double, double &u, double &w) {
    u = 0;
    w = -0.2;
  });
  c.delta = 0;
  c.alpha = 0;
  c.kinematic_viscosity = 0;
  c.sound_speed = 10.0;
  // Fluid particles within the kernel support of the bottom, away from the side walls; the
  // water moves 4 mm = 0.2 dp.
  const double h = c.smoothing_length();
  double ratio = 0;
  std::size_t picked = 0, first_row = 0;
  const double rel = continuity_against_geometry(
    c, 0.02, [h](double x, double z) { return z < 2 * h && x > 0.2 && x < 0.8; }, ratio, picked, first_row);
  ASSERT_GT(picked, 50u);
  ASSERT_GT(first_row, 10u);
  std::printf("water moving onto a wall: continuity vs kernel density change, relative difference %.4f; "
              "first row: ratio %.4f over %zu particles\n", rel, ratio, first_row);
  EXPECT_LT(rel, 0.05);
  EXPECT_NEAR(ratio, 1.0, 0.05);
}

TEST(Conservation, ContinuityDensityFollowsTheShiftsWhenShiftingIsConsistent)
{
  // A sheared block in a closed box (no gravity): the shear disorders the lattice and Sun et al.'s
  // shifting at full strength moves the particles back towards a regular one. The delta-SPH
  // diffusion stays on (consistent shifting needs it, SphConfig::shifts_in_continuity); it also
  // changes the continuity density, by far less than the shifts.
  // With SPH/Shifting in continuity the divergence sees the shifts as a transport velocity, and
  // the continuity density must follow the kernel density sum_j m_j W_ij through them, as it
  // does through the flow (the test above); without, it does not see them.
  SphConfig c = weightless_block(1.0, {0, 0, 1.0, 1.0}, [](double x, double z, double &u, double &w) {
    u = 0.3 * std::sin(M_PI * x) * std::cos(M_PI * z);
    w = -0.3 * std::cos(M_PI * x) * std::sin(M_PI * z);
  });
  c.tank_closed_top = true;
  c.kinematic_viscosity = 0;
  c.sound_speed = 10.0;
  c.shifting = true;
  c.shifting_strength = 1.0;
  const double h = c.smoothing_length();
  auto bulk = [h](double x, double z) { return x > 2 * h && x < 1 - 2 * h && z > 2 * h && z < 1 - 2 * h; };
  double ratio = 0;
  std::size_t picked = 0, first_row = 0;
  c.shifting_in_continuity = false;
  const double rel_plain = continuity_against_geometry(c, 0.3, bulk, ratio, picked, first_row);
  c.shifting_in_continuity = true;
  const double rel_consistent = continuity_against_geometry(c, 0.3, bulk, ratio, picked, first_row);
  ASSERT_GT(picked, 1000u);
  std::printf("sheared block with shifting: continuity vs kernel density change, relative difference "
              "%.4f (shifting in continuity), %.4f (not)\n", rel_consistent, rel_plain);
  EXPECT_LT(rel_consistent, 0.1);
  EXPECT_GT(rel_plain, 2 * rel_consistent);
}

// The symplectic step updates the walls a second time for the continuity sweep only, skipping
// the dummies' velocity interpolation (DeltaSphScheme::wall_boundary, for_continuity). That
// update must leave everything the continuity sweep reads (density, volume, divergence velocity;
// pressure for the probes) exactly as the full update does; the full update is checked against
// hydrostatics elsewhere (Hydrostatic.*, MovingWalls.AcceleratedTank*).
TEST(Walls, UpdateForTheContinuityWritesWhatTheContinuityReadsAsTheFullOne)
{
  SphConfig c = small_dam_break(TimeIntegrator::symplectic);
  Simulation sim(c);
  while (sim.time() < 0.35) sim.step(); // the front has reached the right wall
  ParticleSet full = sim.particles();
  const double R = sim.scheme().support_radius();
  CellGrid grid;
  grid.setup(domain_box(c), R, 1);
  std::vector<std::uint32_t> perm;
  grid.sort(full.x, full.z, perm);
  full.reorder(perm);
  grid.index_sorted(full.x, full.z);
  NeighbourList walls, mirror;
  walls.build(full, grid, R, NeighbourList::Around::wall);
  mirror.build(full, grid, R, NeighbourList::Around::wall_mirror);
  ParticleSet cont = full;
  // Spoil what the update must write, so that a field it failed to write would show.
  for (std::size_t i = 0; i < cont.size(); ++i)
    {
      cont.u_div[i] = cont.w_div[i] = -7.0;
      if (cont.kind[i] == ParticleKind::wall) cont.rho[i] = cont.vol[i] = cont.p[i] = cont.prho2[i] = -7.0;
    }
  sim.scheme().wall_boundary(full, walls, mirror, false);
  sim.scheme().wall_boundary(cont, walls, mirror, true);
  std::size_t wet = 0;
  for (std::size_t i = 0; i < full.size(); ++i)
    {
      if (full.kind[i] == ParticleKind::wall && full.p[i] != 0.0) ++wet;
      ASSERT_EQ(cont.u_div[i], full.u_div[i]) << "particle " << i;
      ASSERT_EQ(cont.w_div[i], full.w_div[i]) << "particle " << i;
      ASSERT_EQ(cont.rho[i], full.rho[i]) << "particle " << i;
      ASSERT_EQ(cont.vol[i], full.vol[i]) << "particle " << i;
      ASSERT_EQ(cont.p[i], full.p[i]) << "particle " << i;
      ASSERT_EQ(cont.prho2[i], full.prho2[i]) << "particle " << i;
    }
  EXPECT_GT(wet, 60u); // the bottom under the flow and the foot of the right wall
}

TEST(Threads, ResultsDoNotDependOnTheNumberOfThreads)
{
  // Each particle's sums are taken over its own neighbours in one order whatever thread takes it,
  // and the thread shares fed back from the timings (ThreadBalance) only move which thread that
  // is: a dam break past its first impact gives the same bits on 1, 2 and 3 threads, with dummy
  // and with ghost walls.
  for (WallModel walls : {WallModel::dummy, WallModel::ghost})
    {
      SphConfig c = small_dam_break(TimeIntegrator::symplectic);
      c.wall_model = walls;
      std::vector<ParticleSet> results;
      std::vector<std::size_t> steps;
      const int before = omp_get_max_threads();
      for (int threads : {1, 2, 3})
        {
          omp_set_num_threads(threads);
          Simulation sim(c);
          while (sim.time() < 0.45) sim.step(); // the front has hit the right wall and runs up it
          results.push_back(sim.particles());
          steps.push_back(sim.statistics().steps);
        }
      omp_set_num_threads(before);
      const ParticleSet &a = results[0];
      for (std::size_t r = 1; r < results.size(); ++r)
        {
          const ParticleSet &b = results[r];
          ASSERT_EQ(steps[r], steps[0]);
          ASSERT_EQ(b.size(), a.size());
          ASSERT_EQ(b.id, a.id) << r + 1 << " threads";
          const std::pair<const char *, std::vector<double> ParticleSet::*> fields[] = {
            {"x", &ParticleSet::x}, {"z", &ParticleSet::z}, {"u", &ParticleSet::u},
            {"w", &ParticleSet::w}, {"rho", &ParticleSet::rho}};
          for (const auto &[name, field] : fields)
            for (std::size_t i = 0; i < a.size(); ++i)
              ASSERT_EQ((b.*field)[i], (a.*field)[i]) << name << " of particle " << a.id[i] << ", " << r + 1 << " threads";
        }
    }
}

TEST(Failure, EscapedParticleStopsTheRunWithWhereAndWhen)
{
  // Fluid beside the tank below its rim can only have leaked through a wall: NumericalFailure
  // names it, with the time, the step and the place.
  SphConfig c = small_dam_break(TimeIntegrator::symplectic);
  c.fluid_blocks.push_back({1.76, 0.3, 1.84, 0.38}); // beyond the right wall layers (x > 1.7 m)
  expect_named_failure([&] { Simulation sim(c); }, "escaped the domain");
}

TEST(Failure, DensityBlowUpStopsTheRunWithWhereAndWhen)
{
  // A drop thrown down onto the bottom at 12 m/s with c0 = 80 m/s is compressed by about
  // v/c0 = 15 %, beyond an allowed deviation of 5 %: a density blow-up, named.
  SphConfig c = small_dam_break(TimeIntegrator::symplectic);
  c.fluid_blocks = {{0.6, 0.3, 1.0, 0.5}};
  c.sound_speed = 80;
  c.max_density_deviation = 0.05;
  c.hydrostatic_initial_pressure = false;
  c.initial_velocity = [](double, double, double &u, double &w) {
    u = 0;
    w = -12.0;
  };
  expect_named_failure(
    [&] {
      Simulation sim(c);
      while (sim.time() < 0.1) sim.step();
    },
    "density blow-up");
}

TEST(Splash, DropThrownOverTheRimSpillsAndIsCounted)
{
  // A drop thrown over the right wall of an open tank falls outside it: it is taken out of the
  // run and counted, and the mass in the tank plus the spilled mass stays the initial mass. With
  // both wall models (a ghost wall must end at the rim like the dummy layers).
  for (const WallModel model : {WallModel::dummy, WallModel::ghost})
    {
      SCOPED_TRACE(model == WallModel::dummy ? "dummy walls" : "ghost walls");
      SphConfig c = small_dam_break(TimeIntegrator::symplectic);
      c.wall_model = model;
      c.fluid_blocks = {{0.0, 0.0, 0.4, 0.2}, {0.9, 0.7, 1.1, 0.8}}; // a small dam break, and the drop
      c.sound_speed = 80;
      c.hydrostatic_initial_pressure = false;
      c.initial_velocity = [](double x, double, double &u, double &w) {
        u = x > 0.8 ? 8.0 : 0.0;
        w = x > 0.8 ? 8.0 : 0.0; // its lowest front corner clears the rim by 0.17 m, twice the support
      };
      Simulation sim(c);
      const double m0 = sim.integrals().mass;
      const std::size_t n0 = sim.particles().n_fluid;
      while (sim.time() < 0.5) ASSERT_NO_THROW(sim.step());
      const auto &st = sim.statistics();
      EXPECT_EQ(st.spilled_particles, 50u); // the whole 10 x 5 drop, none of the other water
      EXPECT_EQ(sim.particles().n_fluid + st.spilled_particles, n0);
      EXPECT_NEAR(sim.integrals().mass + st.spilled_mass, m0, 1e-12 * m0);
    }
}

TEST(Splash, DropThrownAboveAnOpenTankFliesBallisticallyAndIsKept)
{
  // Above an open tank there is no ceiling: a drop thrown upward at 12 m/s climbs 7.3 m, far
  // above the grid's box (1.5 m), and falls back. Its particles interact only among themselves,
  // pairwise antisymmetrically, so the total momentum follows gravity alone, P_z(t) = P_z(0) - M g t
  // (the analytic ballistic reference), to round-off.
  SphConfig c = small_dam_break(TimeIntegrator::symplectic);
  c.fluid_blocks = {{0.6, 0.3, 1.0, 0.5}};
  c.sound_speed = 80;
  c.hydrostatic_initial_pressure = false;
  const double w0 = 12.0;
  c.initial_velocity = [w0](double, double, double &u, double &w) {
    u = 0;
    w = w0;
  };
  Simulation sim(c);
  auto momentum_z = [&](double &mass, double &zmax) {
    const auto &ps = sim.particles();
    double pz = 0;
    mass = 0;
    zmax = -1e300;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::fluid)
        {
          pz += ps.mass[i] * ps.w[i];
          mass += ps.mass[i];
          zmax = std::max(zmax, ps.z[i]);
        }
    return pz;
  };
  double mass, zmax, highest = 0;
  const double pz0 = momentum_z(mass, zmax);
  ASSERT_NEAR(pz0, mass * w0, 1e-12 * mass * w0);
  while (sim.time() < 1.6) // past the apex (t = 1.22 s), still in the air
    {
      ASSERT_NO_THROW(sim.step());
      const double pz = momentum_z(mass, zmax);
      highest = std::max(highest, zmax);
      ASSERT_NEAR(pz, pz0 - mass * c.gravity * sim.time(), 1e-9 * pz0) << "t = " << sim.time();
    }
  EXPECT_GT(highest, 0.5 + w0 * w0 / (2 * c.gravity) - 0.1); // the top row reached the apex
  EXPECT_LT(zmax, highest);                                   // and is on its way down
}

TEST(Splash, LoneDropletsCarryNoTension)
{
  // Two particles flying apart in free flight (no gravity, no walls in reach). In reality spray is
  // at the ambient pressure and keeps flying apart; with the continuity density of SPH the pair
  // goes into tension and pulls itself back together. A pair's renormalisation matrix is singular
  // (lambda = 0), so splash without tension keeps its density at rho0 or above and its pressure
  // p >= 0: the expansion does not slow down. Without it (the control) the pair turns round.
  auto expansion_rate = [](bool no_tension, double &p_min) {
    SphConfig c;
    c.dp = 0.02;
    c.gravity = 0;
    c.tank_length = 4.0;
    c.tank_height = 4.0;
    c.fluid_blocks = {{2.0, 2.0, 2.04, 2.02}}; // 2 x 1 particles
    c.hydrostatic_initial_pressure = false;
    c.sound_speed = 20.0;
    c.splash_without_tension = no_tension;
    const double k = 2.0, xc = 2.02, zc = 2.01; // u = k (x - xc): radial expansion
    c.initial_velocity = [=](double x, double z, double &u, double &w) {
      u = k * (x - xc);
      w = k * (z - zc);
    };
    Simulation sim(c);
    auto rate = [&]() { // mean over the particles of (r - rc) . u / |r - rc|^2
      const auto &ps = sim.particles();
      double s = 0, cx = 0, cz = 0;
      int n = 0;
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == ParticleKind::fluid) { cx += ps.x[i]; cz += ps.z[i]; ++n; }
      cx /= n;
      cz /= n;
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == ParticleKind::fluid)
          {
            const double dx = ps.x[i] - cx, dz = ps.z[i] - cz;
            s += (dx * ps.u[i] + dz * ps.w[i]) / (dx * dx + dz * dz) / n;
          }
      return s;
    };
    const double r0 = rate();
    p_min = 1e300;
    while (sim.time() < 0.01)
      {
        sim.step();
        for (std::size_t i = 0; i < sim.particles().size(); ++i)
          if (sim.particles().kind[i] == ParticleKind::fluid) p_min = std::min(p_min, sim.particles().p[i]);
      }
    // The expansion rate of free (ballistic) flight from t = 0 is k / (1 + k t): r grows linearly.
    return rate() / (r0 / (1.0 + r0 * sim.time()));
  };
  double p_min_clip, p_min_free;
  const double with_clip = expansion_rate(true, p_min_clip);
  const double without = expansion_rate(false, p_min_free);
  std::printf("expansion rate / ballistic: no tension %.4f, control %.4f; p min %.1f / %.1f Pa\n",
              with_clip, without, p_min_clip, p_min_free);
  EXPECT_GE(p_min_clip, 0.0);
  EXPECT_NEAR(with_clip, 1.0, 0.01); // the ballistic expansion
  EXPECT_LT(p_min_free, 0.0);
  EXPECT_LT(without, 0.9); // the control: tension slows the droplet
}
