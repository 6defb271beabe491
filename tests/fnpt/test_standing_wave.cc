// Linear standing wave in a closed tank (test T3) and conservation (T13): the period against
// linear theory omega^2 = g k tanh(k h), k = pi/L (Faltinsen & Timokha 2009, mode 1), and the
// discrete volume int eta dx conserved to round-off by the consistent-flux kinematic condition.
#include "fnpt/wave_tank.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace hyflume::fnpt;

namespace {
struct StandingWaveRun
{
  double period = 0, volume_drift = 0, energy_drift = 0;
};

/// Runs mode 1 of a tank (L = 1 m, h = 1 m: kh = pi) from eta = A cos(kx), phi~ = 0 for
/// `periods` linear periods and measures the period from the up-crossings of the mode amplitude.
StandingWaveRun run(double amplitude, unsigned cells_x, unsigned cells_z, double steps_per_period, double periods)
{
  FnptConfig c;
  c.length = 1.0;
  c.depth = 1.0;
  c.cells_x = cells_x;
  c.cells_z = cells_z;
  const double k = M_PI / c.length;
  const double omega = std::sqrt(c.gravity * k * std::tanh(k * c.depth));
  const double T = 2 * M_PI / omega;
  c.time_step = T / steps_per_period;
  c.initial_elevation = [=](double x) { return amplitude * std::cos(k * x); };
  NumericalWaveTank tank(c);
  const std::size_t n = tank.n_surface_nodes();
  // Mode-1 amplitude a(t) = (2/L) int eta cos(kx) dx by the nodal quadrature of the mesh
  // (eta at the left wall would do as well; the projection filters the other modes).
  auto mode = [&]() {
    double s = 0;
    for (std::size_t j = 0; j < n; ++j) s += tank.eta()[j] * std::cos(k * tank.x()[j]);
    return s;
  };
  StandingWaveRun r;
  const double v0 = tank.volume(), e0 = tank.energy().total();
  std::vector<double> crossings;
  double prev_t = 0, prev_a = mode();
  const auto steps = static_cast<std::size_t>(std::round(periods * steps_per_period));
  for (std::size_t s = 0; s < steps; ++s)
    {
      tank.step();
      const double a = mode();
      if (prev_a < 0 && a >= 0) crossings.push_back(prev_t + (tank.time() - prev_t) * (-prev_a) / (a - prev_a));
      prev_t = tank.time();
      prev_a = a;
      r.volume_drift = std::max(r.volume_drift, std::abs(tank.volume() - v0));
    }
  r.energy_drift = tank.energy().total() / e0 - 1.0;
  // Linear interpolation of the crossings has error O(dt^2) per crossing, but the same at
  // every crossing for a periodic signal: the differences are accurate.
  r.period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  r.volume_drift /= tank.still_water_volume();
  return r;
}
} // namespace

TEST(FnptStandingWave, LinearPeriodMatchesLinearTheory)
{
  const double k = M_PI, g = 9.81;
  const double T = 2 * M_PI / std::sqrt(g * k * std::tanh(k));
  // 16 x 8 Q2 cells: 64 surface nodes per wavelength; T/60.
  const auto r = run(1e-4, 16, 8, 60, 10);
  const double err = r.period / T - 1.0;
  std::printf("linear standing wave kh = pi: T_h = %.8f s, T = %.8f s, T_h/T - 1 = %.3e\n", r.period, T, err);
  std::printf("  volume drift / still-water volume = %.2e, energy drift = %.2e\n", r.volume_drift, r.energy_drift);
  EXPECT_LT(std::abs(err), 1e-4); // the case file asks 0.1 %; the discretisation gives far better
  EXPECT_LT(r.volume_drift, 1e-12);
  EXPECT_LT(std::abs(r.energy_drift), 1e-4);
}

// The Laplace solver with a stale factorisation (FnptConfig::refactorization_interval): CG on
// the current matrix, preconditioned by the factorisation of an older one, must give the same
// evolution as a fresh factorisation at every stage, here for a steep standing wave (kA = 0.16)
// whose geometry changes by 5 % of the depth over a period; and it must need far fewer
// factorisations.
namespace {
/// The first mode of a 1 m tank, 1 m deep, amplitude 0.05 m, T/40 steps, with the given Laplace
/// solver and refactorisation interval.
FnptConfig first_mode_tank(unsigned interval, LinearSolverType solver = LinearSolverType::cholmod)
{
  FnptConfig c;
  c.length = 1.0;
  c.depth = 1.0;
  c.cells_x = 16;
  c.cells_z = 8;
  c.time_step = 1.13391748 / 40;
  c.refactorization_interval = interval;
  c.linear_solver = solver;
  c.initial_elevation = [](double x) { return 0.05 * std::cos(M_PI * x); };
  return c;
}
// Steps both tanks `steps` times; returns max_j |eta_a - eta_b| (plus |phi_a - phi_b| with
// `with_potential`) over max_j |eta_b|, on the free-surface nodes.
double step_both_and_compare(NumericalWaveTank &a, NumericalWaveTank &b, int steps, bool with_potential = false)
{
  for (int s = 0; s < steps; ++s)
    {
      a.step();
      b.step();
    }
  double diff = 0, scale = 0;
  for (std::size_t j = 0; j < b.n_surface_nodes(); ++j)
    {
      double d = std::abs(a.eta()[j] - b.eta()[j]);
      if (with_potential) d += std::abs(a.surface_potential()[j] - b.surface_potential()[j]);
      diff = std::max(diff, d);
      scale = std::max(scale, std::abs(b.eta()[j]));
    }
  return diff / scale;
}
} // namespace

TEST(FnptStandingWave, StaleFactorisationGivesTheSameWave)
{
  NumericalWaveTank fresh(first_mode_tank(1)), stale(first_mode_tank(8));
  const double rel = step_both_and_compare(stale, fresh, 60);
  const auto tf = fresh.timings(), ts = stale.timings();
  std::printf("stale factorisation: max |eta difference| / max |eta| = %.2e; factorisations %zu vs %zu, "
              "CG solves %zu, %.2f iterations per solve\n",
              rel, tf.factorizations, ts.factorizations, ts.cg_solves,
              ts.cg_solves ? double(ts.cg_iterations) / ts.cg_solves : 0.0);
  EXPECT_LT(rel, 1e-9);
  EXPECT_LE(ts.factorizations * 6, tf.factorizations);
  EXPECT_GT(ts.cg_solves, 0u);
}

// The serial direct solvers agree: CHOLMOD (sparse Cholesky LDL^T, the default) and UMFPACK (LU) give
// the same standing wave to round-off over 60 steps, with a fresh factorisation every stage and with
// the stale-factorisation CG.
TEST(FnptStandingWave, CholmodAndUmfpackGiveTheSameWave)
{
  for (unsigned interval : {1u, 8u})
    {
      NumericalWaveTank chol(first_mode_tank(interval, LinearSolverType::cholmod)),
        lu(first_mode_tank(interval, LinearSolverType::umfpack));
      EXPECT_LT(step_both_and_compare(chol, lu, 60, true), 1e-11) << "refactorisation interval " << interval;
    }
}

// ABM4 (PECE, started by RK4) against RK4 on the first standing mode over two periods: both are
// fourth-order, so their difference must fall by about 2^4 when the step is halved (T/100 ->
// T/200; omega_max dt = 0.45 -> 0.23 on this mesh, inside ABM4's range: at T/40 it is 1.14 and
// ABM4's highest modes grow by more than 10 % per step). ABM4 solves the Laplace problem about
// half as often.
TEST(FnptStandingWave, Abm4IsFourthOrderAgainstRk4AtHalfTheSolves)
{
  auto difference = [](int steps_per_period, std::size_t &solves_abm, std::size_t &solves_rk) {
    FnptConfig a = first_mode_tank(1), r = first_mode_tank(1);
    a.integrator = TimeIntegrator::abm4;
    a.time_step = r.time_step = 1.13391748 / steps_per_period;
    NumericalWaveTank abm(a), rk(r);
    const double rel = step_both_and_compare(abm, rk, 2 * steps_per_period);
    solves_abm = abm.timings().solves;
    solves_rk = rk.timings().solves;
    return rel;
  };
  std::size_t sa = 0, sr = 0;
  const double d100 = difference(100, sa, sr);
  EXPECT_LT(sa, 0.6 * sr);
  const double d200 = difference(200, sa, sr);
  std::printf("ABM4 vs RK4 over two periods: max |eta difference| / max |eta| = %.2e (T/100), %.2e (T/200), "
              "ratio %.1f; solves %zu vs %zu\n", d100, d200, d100 / d200, sa, sr);
  EXPECT_LT(d100, 1e-3);
  EXPECT_GT(d100 / d200, 10.0);
}
