// Checkpoints of the FNPT tank (NumericalWaveTank::checkpoint / restore) and of its breaking
// monitor (BreakingMonitor::save / restore): a tank restored from a checkpoint into a new tank
// continues bit for bit as the tank it was taken from, with the moving paddle and a factorisation
// kept over several stages (whose warm starts and stale factorisation the checkpoint drops), for
// RK4 and ABM4; a checkpoint that does not fit is refused; a restored monitor tracks the crests
// and keeps the first warning as the original does. (The command-line run with its files:
// ctest cli.fnpt_checkpoint_resume.)
#include "fnpt/breaking_monitor.h"
#include "fnpt/wave_tank.h"
#include "fnpt/wavemaker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

using namespace hyflume::fnpt;

namespace {
FnptConfig piston_flume(TimeIntegrator integrator)
{
  FnptConfig c;
  c.length = 8;
  c.depth = 1;
  c.cells_x = 32;
  c.cells_z = 4;
  c.refactorization_interval = 3;
  c.integrator = integrator;
  c.filter_interval = integrator == TimeIntegrator::abm4 ? 10 : 0;
  c.wavemaker.type = WavemakerType::piston;
  c.wavemaker.geometry = PaddleGeometry::moving;
  c.wavemaker.signal = PaddleSignal::regular;
  c.wavemaker.height = 0.05;
  c.wavemaker.period = 1.6;
  c.time_step = c.wavemaker.period / 40;
  return c;
}

std::unique_ptr<NumericalWaveTank> make_tank(const FnptConfig &c)
{
  auto tank = std::make_unique<NumericalWaveTank>(c, make_paddle_motion(c.wavemaker, c.depth, c.gravity));
  tank->max_dtn_eigenvalue(); // as the program does before it runs: it leaves a factorisation behind
  return tank;
}
} // namespace

TEST(FnptCheckpoint, ARestoredTankContinuesBitForBit)
{
  for (TimeIntegrator integrator : {TimeIntegrator::rk4, TimeIntegrator::abm4})
    {
      const FnptConfig c = piston_flume(integrator);
      auto original = make_tank(c);
      for (int s = 0; s < 31; ++s) original->step();
      original->eta_t(); // an evaluated state at the checkpoint, as the program's monitor leaves it
      const SavedState state = original->checkpoint();
      auto restored = make_tank(c);
      restored->restore(state);
      EXPECT_EQ(restored->time(), original->time());
      EXPECT_EQ(restored->steps(), original->steps());
      for (int s = 0; s < 20; ++s)
        {
          original->step();
          restored->step();
        }
      EXPECT_GT(*std::max_element(original->eta().begin(), original->eta().end()), 0.01); // waves are running
      EXPECT_EQ(restored->eta(), original->eta()) << (integrator == TimeIntegrator::rk4 ? "rk4" : "abm4");
      EXPECT_EQ(restored->surface_potential(), original->surface_potential());
      EXPECT_EQ(restored->energy().total(), original->energy().total());
    }
}

TEST(FnptCheckpoint, ACheckpointOfAnotherTankIsRefused)
{
  const FnptConfig c = piston_flume(TimeIntegrator::abm4);
  auto tank = make_tank(c);
  for (int s = 0; s < 5; ++s) tank->step();
  const SavedState state = tank->checkpoint();

  FnptConfig finer = c;
  finer.cells_x = 40;
  EXPECT_THROW(make_tank(finer)->restore(state), std::invalid_argument); // other surface nodes
  FnptConfig other_dt = c;
  other_dt.time_step *= 0.5;
  EXPECT_THROW(make_tank(other_dt)->restore(state), std::invalid_argument);
  SavedState no_history = state;
  for (auto &[name, v] : no_history.scalars)
    if (name == "history") v = 4;
  EXPECT_THROW(make_tank(c)->restore(no_history), std::invalid_argument);
  SavedState bad_steps = state;
  for (auto &[name, v] : bad_steps.scalars)
    if (name == "steps") v = -1;
  EXPECT_THROW(make_tank(c)->restore(bad_steps), std::invalid_argument);
}

TEST(FnptCheckpoint, ARestoredMonitorTracksTheCrestsAndKeepsTheFirstWarning)
{
  // A steepening crest moving at 1 m/s: sech^2 profiles with a growing height, so that the slope
  // warning (30 deg) comes first and the track of the crest gives its speed.
  const std::size_t n = 401;
  std::vector<double> x(n), eta(n), eta_x(n), u(n), phis(n);
  for (std::size_t j = 0; j < n; ++j) x[j] = 0.025 * j;
  auto surface = [&](double t) {
    const double height = 0.1 + 0.4 * t, width = 0.4, xc = 2 + t;
    for (std::size_t j = 0; j < n; ++j)
      {
        const double s = 1 / std::cosh((x[j] - xc) / width);
        eta[j] = height * s * s;
        eta_x[j] = -2 * height * s * s * std::tanh((x[j] - xc) / width) / width;
        u[j] = 0.6 * eta[j];
        phis[j] = 0;
      }
    SurfaceView v;
    v.time = t;
    v.x = &x;
    v.eta = &eta;
    v.eta_x = &eta_x;
    v.u = &u;
    v.phis = &phis;
    return v;
  };
  MonitorConfig mc;
  mc.stop_on_breaking = false;
  BreakingMonitor original(mc, 1.0, 1e-3, 0.25);
  const double dt = 0.02;
  int s = 0;
  for (; s < 40; ++s) original.update(surface(s * dt));
  ASSERT_NE(original.first_warning().status, MonitorStatus::ok); // the warning came before the checkpoint
  SavedState state;
  original.save(state);
  BreakingMonitor restored(mc, 1.0, 1e-3, 0.25);
  restored.restore(state);
  for (; s < 60; ++s)
    {
      const MonitorReport a = original.update(surface(s * dt)), b = restored.update(surface(s * dt));
      EXPECT_EQ(a.crest_speed, b.crest_speed);
      EXPECT_EQ(a.crest_ratio, b.crest_ratio);
      EXPECT_EQ(a.sawtooth_eta, b.sawtooth_eta);
      EXPECT_EQ(a.message, b.message);
    }
  EXPECT_NEAR(original.update(surface(s * dt)).crest_speed, 1.0, 0.05);
  EXPECT_EQ(restored.first_warning().message, original.first_warning().message);
  EXPECT_EQ(restored.first_warning().time, original.first_warning().time);
  SavedState broken = state;
  for (auto &[name, v] : broken.arrays)
    if (name == "monitor_crest_track_length" && !v.empty()) v[0] += 1;
  BreakingMonitor refused(mc, 1.0, 1e-3, 0.25);
  EXPECT_THROW(refused.restore(broken), std::invalid_argument);
}
