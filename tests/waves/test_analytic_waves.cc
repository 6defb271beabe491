// Analytic wave fields: each is checked against the equations it claims to solve (continuity,
// irrotationality, Euler's equations, the free-surface and bed conditions) by finite differences,
// to the order the theory claims; plus speed, profile and frequency checks.
#include "waves/analytic_waves.h"

#include "numerics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace hyflume::waves;
using hyflume::waves::test::central_difference;
using hyflume::waves::test::pi;
using hyflume::waves::test::record;
using hyflume::waves::test::reference_wavenumber;
using hyflume::waves::test::simpson;

namespace {

constexpr double g = 9.81, rho = 1000.0;
using Component = double FieldSample::*;

double d_dx(const WaveField &f, Component c, double x, double z, double t, double h)
{
  return central_difference([&](double s) { return f.sample(s, z, t).*c; }, x, h);
}
double d_dz(const WaveField &f, Component c, double x, double z, double t, double h)
{
  return central_difference([&](double s) { return f.sample(x, s, t).*c; }, z, h);
}
double d_dt(const WaveField &f, Component c, double x, double z, double t, double h)
{
  return central_difference([&](double s) { return f.sample(x, z, s).*c; }, t, h);
}

/// Largest residuals of continuity, irrotationality, the local accelerations (against time
/// differences of the velocity) and Euler's equations over the points; `nonlinear` includes the
/// advective terms u . grad u.
struct FieldResiduals { double divergence = 0, vorticity = 0, local_acceleration = 0, momentum = 0; };

FieldResiduals field_residuals(const WaveField &f, const std::vector<double> &xs, const std::vector<double> &zs,
                               const std::vector<double> &ts, bool nonlinear, double h, double density = rho)
{
  FieldResiduals r;
  for (double x : xs)
    for (double z : zs)
      for (double t : ts)
        {
          const FieldSample s = f.sample(x, z, t);
          const double ux = d_dx(f, &FieldSample::u, x, z, t, h), uz = d_dz(f, &FieldSample::u, x, z, t, h);
          const double wx = d_dx(f, &FieldSample::w, x, z, t, h), wz = d_dz(f, &FieldSample::w, x, z, t, h);
          const double px = d_dx(f, &FieldSample::p, x, z, t, h), pz = d_dz(f, &FieldSample::p, x, z, t, h);
          r.divergence = std::max(r.divergence, std::abs(ux + wz));
          r.vorticity = std::max(r.vorticity, std::abs(uz - wx));
          r.local_acceleration = std::max({r.local_acceleration, std::abs(s.ut - d_dt(f, &FieldSample::u, x, z, t, h)),
                                           std::abs(s.wt - d_dt(f, &FieldSample::w, x, z, t, h))});
          const double adv_u = nonlinear ? s.u * ux + s.w * uz : 0.0, adv_w = nonlinear ? s.u * wx + s.w * wz : 0.0;
          r.momentum = std::max({r.momentum, std::abs(density * (s.ut + adv_u) + px),
                                 std::abs(density * (s.wt + adv_w) + pz + density * g)});
        }
  return r;
}

/// Largest residuals of the exact free-surface conditions over one wavelength at time t:
/// kinematic eta_t + u eta_x - w = 0 and dynamic p = 0, both on z = eta.
struct SurfaceResiduals { double kinematic = 0, dynamic = 0; };

SurfaceResiduals surface_residuals(const WaveField &f, double wavelength, double t, double h)
{
  SurfaceResiduals r;
  for (int i = 0; i < 64; ++i)
    {
      const double x = wavelength * i / 64.0, eta = f.elevation(x, t);
      const double eta_t = central_difference([&](double s) { return f.elevation(x, s); }, t, h);
      const double eta_x = central_difference([&](double s) { return f.elevation(s, t); }, x, h);
      const FieldSample s = f.sample(x, eta, t);
      r.kinematic = std::max(r.kinematic, std::abs(eta_t + s.u * eta_x - s.w));
      r.dynamic = std::max(r.dynamic, std::abs(s.p));
    }
  return r;
}

std::vector<double> linspace(double a, double b, int n)
{
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Airy

TEST(AiryWave, FieldIsDivergenceFreeIrrotationalAndSatisfiesLinearEuler)
{
  const double H = 0.1, T = 2.0, d = 1.0;
  const AiryWave wave(H, T, d, 0.3);
  const double k = wave.wavenumber(), w = 2 * pi / T, U = 0.5 * H * w;
  EXPECT_NEAR(k / reference_wavenumber(w, d, g), 1.0, 1e-12);
  // Points below the trough (z < -H/2), where the linear field is defined without extrapolation.
  const auto r = field_residuals(wave, linspace(0.1, 4.0, 5), linspace(-d, -0.06, 5), {0.0, 0.45, 1.3}, false, 1e-5);
  record("divergence_over_kU", r.divergence / (k * U));
  record("vorticity_over_kU", r.vorticity / (k * U));
  record("momentum_over_rho_g_k_a", r.momentum / (rho * g * k * 0.5 * H));
  EXPECT_LT(r.divergence, 1e-8 * k * U);
  EXPECT_LT(r.vorticity, 1e-8 * k * U);
  EXPECT_LT(r.local_acceleration, 1e-8 * w * U);
  EXPECT_LT(r.momentum, 1e-7 * rho * g * k * 0.5 * H); // rho u_t = -p_x, rho w_t = -p_z - rho g
  for (double x : linspace(0, 5, 7)) EXPECT_NEAR(wave.sample(x, -d, 0.7).w, 0.0, 1e-15); // bed
}

TEST(AiryWave, SatisfiesLinearisedFreeSurfaceConditionsOnStillWaterLevel)
{
  const double H = 0.1, T = 2.0, d = 1.0;
  const AiryWave wave(H, T, d);
  int checked = 0;
  for (double x : linspace(0, 6, 25))
    for (double t : {0.1, 0.8})
      {
        const double eta = wave.elevation(x, t);
        if (eta < 0) continue; // z = 0 is above a trough, where samples are surface values
        const double eta_t = central_difference([&](double s) { return wave.elevation(x, s); }, t, 1e-5);
        const FieldSample s = wave.sample(x, 0.0, t);
        EXPECT_NEAR(s.w, eta_t, 1e-9);             // kinematic: eta_t = phi_z on z = 0
        EXPECT_NEAR(s.p, rho * g * eta, 1e-9);     // dynamic: p = -rho phi_t = rho g eta on z = 0
        ++checked;
      }
  EXPECT_GT(checked, 20);
}

TEST(AiryWave, AboveTheSurfaceZeroPressureAndSurfaceVelocity)
{
  const AiryWave wave(0.1, 2.0, 1.0);
  for (double x : {0.2, 1.1, 2.5})
    {
      const double eta = wave.elevation(x, 0.3);
      const FieldSample above = wave.sample(x, eta + 0.05, 0.3), at = wave.sample(x, eta, 0.3);
      EXPECT_EQ(above.p, 0.0);
      EXPECT_EQ(above.u, at.u);
      EXPECT_EQ(above.w, at.w);
      EXPECT_EQ(above.ut, at.ut);
      EXPECT_DOUBLE_EQ(above.eta, eta);
    }
}

TEST(AiryWave, PressureHydrostaticFarBelowSurfaceInDeepWater)
{
  const double H = 0.1, T = 1.0, d = 10.0; // kd = 40
  const AiryWave wave(H, T, d);
  const double lambda = 2 * pi / wave.wavenumber();
  for (double x : linspace(0, lambda, 9))
    {
      const double z = -1.1 * lambda; // dynamic part ~ e^{kz} = e^{-2.2 pi} = 1e-3 of rho g H/2
      const double dynamic = wave.sample(x, z, 0.2).p + rho * g * z;
      EXPECT_LT(std::abs(dynamic), 1e-3 * rho * g * H);
      // and it is the deep-water limit rho g (H/2) e^{kz} cos(kx - wt)
      EXPECT_NEAR(dynamic, rho * g * H / 2 * std::exp(wave.wavenumber() * z) * std::cos(wave.wavenumber() * x - 2 * pi / T * 0.2),
                  1e-9 * rho * g * H);
    }
}

// ---------------------------------------------------------------------------------------------
// Stokes second order, and the order of accuracy compared with Airy

TEST(StokesSecondOrder, ElevationIsDeanDalrympleForm)
{
  const double H = 0.1, T = 2.0, d = 0.8;
  const StokesSecondOrderWave wave(H, T, d);
  const double k = wave.wavenumber(), L = 2 * pi / k, kh = k * d;
  for (double x : linspace(0, L, 9))
    {
      const double th = k * x - 2 * pi / T * 0.4;
      const double eta2 = pi * H * H / (8 * L) * std::cosh(kh) * (2 + std::cosh(2 * kh)) / std::pow(std::sinh(kh), 3);
      EXPECT_NEAR(wave.elevation(x, 0.4), H / 2 * std::cos(th) + eta2 * std::cos(2 * th), 1e-14);
    }
}

TEST(StokesSecondOrder, FieldIsDivergenceFreeAndIrrotational)
{
  const double H = 0.1, T = 2.0, d = 1.0;
  const StokesSecondOrderWave wave(H, T, d);
  const double k = wave.wavenumber(), U = 0.5 * H * 2 * pi / T;
  const auto r = field_residuals(wave, linspace(0.1, 4.0, 5), linspace(-d, -0.07, 5), {0.0, 0.6}, true, 1e-5);
  EXPECT_LT(r.divergence, 1e-8 * k * U);
  EXPECT_LT(r.vorticity, 1e-8 * k * U);
  EXPECT_LT(r.local_acceleration, 1e-8 * 2 * pi / T * U);
  for (double x : linspace(0, 5, 7)) EXPECT_NEAR(wave.sample(x, -d, 0.7).w, 0.0, 1e-15);
}

// Halving H must divide the residuals of the exact conditions by 4 for Airy (second-order error)
// and by 8 for Stokes second order (third-order error).
TEST(StokesSecondOrder, ExactFreeSurfaceConditionsHoldToThirdOrderAiryToSecond)
{
  const double T = 2.0, d = 1.0, H = 0.06;
  const double lambda = 2 * pi / reference_wavenumber(2 * pi / T, d, g);
  auto residuals = [&](const WaveField &w) { return surface_residuals(w, lambda, 0.35, 1e-6); };
  const SurfaceResiduals s1 = residuals(StokesSecondOrderWave(H, T, d)), s2 = residuals(StokesSecondOrderWave(H / 2, T, d));
  const SurfaceResiduals a1 = residuals(AiryWave(H, T, d)), a2 = residuals(AiryWave(H / 2, T, d));
  record("stokes_kinematic_ratio", s1.kinematic / s2.kinematic);
  record("stokes_dynamic_ratio", s1.dynamic / s2.dynamic);
  record("airy_kinematic_ratio", a1.kinematic / a2.kinematic);
  record("airy_dynamic_ratio", a1.dynamic / a2.dynamic);
  record("stokes_over_airy_kinematic", s1.kinematic / a1.kinematic);
  record("stokes_over_airy_dynamic", s1.dynamic / a1.dynamic);
  EXPECT_NEAR(s1.kinematic / s2.kinematic, 8.0, 1.0);
  EXPECT_NEAR(s1.dynamic / s2.dynamic, 8.0, 1.0);
  EXPECT_NEAR(a1.kinematic / a2.kinematic, 4.0, 0.5);
  EXPECT_NEAR(a1.dynamic / a2.dynamic, 4.0, 0.5);
  EXPECT_LT(s1.kinematic, 0.2 * a1.kinematic);
  EXPECT_LT(s1.dynamic, 0.2 * a1.dynamic);
}

TEST(StokesSecondOrder, EulerEquationsHoldToThirdOrder)
{
  const double T = 2.0, d = 1.0, H = 0.06;
  auto momentum = [&](const WaveField &w, double h_wave) {
    return field_residuals(w, linspace(0.1, 4.0, 6), linspace(-d, -0.6 * h_wave - 0.01, 5), {0.0, 0.6}, true, 1e-5).momentum;
  };
  const double s1 = momentum(StokesSecondOrderWave(H, T, d), H), s2 = momentum(StokesSecondOrderWave(H / 2, T, d), H);
  const double a1 = momentum(AiryWave(H, T, d), H), a2 = momentum(AiryWave(H / 2, T, d), H);
  record("stokes_momentum_ratio", s1 / s2);
  record("airy_momentum_ratio", a1 / a2);
  EXPECT_NEAR(s1 / s2, 8.0, 1.0);
  EXPECT_NEAR(a1 / a2, 4.0, 0.5);
  EXPECT_LT(s1, 0.2 * a1);
}

TEST(StokesSecondOrder, PressureHydrostaticFarBelowSurfaceInDeepWater)
{
  const double H = 0.1, T = 1.0, d = 10.0;
  const StokesSecondOrderWave wave(H, T, d);
  const double lambda = 2 * pi / wave.wavenumber();
  for (double x : linspace(0, lambda, 9))
    {
      const double z = -1.1 * lambda;
      EXPECT_LT(std::abs(wave.sample(x, z, 0.2).p + rho * g * z), 1e-3 * rho * g * H);
    }
  // No overflow far beyond cosh's range (kd = 400).
  const StokesSecondOrderWave very_deep(0.1, 1.0, 100.0);
  const FieldSample s = very_deep.sample(0.3, -0.2, 0.1);
  EXPECT_TRUE(std::isfinite(s.u) && std::isfinite(s.w) && std::isfinite(s.p) && std::isfinite(s.eta));
}

// ---------------------------------------------------------------------------------------------
// Solitary wave (seed thesis eqs. 4.3-4.4)

TEST(SolitaryWave, CrestTravelsAtSqrtGDPlusH)
{
  const double H = 0.2, d = 1.0, x0 = 5.0; // the seed's case a/d = 0.2
  const SolitaryWave wave(H, d, x0);
  auto crest = [&](double t) {
    // coarse scan, then golden-section search on the elevation
    double best = 0, eta_best = -1;
    for (double x = -50; x < 50; x += 0.01)
      if (wave.elevation(x, t) > eta_best) { eta_best = wave.elevation(x, t); best = x; }
    double a = best - 0.02, b = best + 0.02;
    const double r = 0.5 * (std::sqrt(5.0) - 1);
    for (int i = 0; i < 80; ++i)
      {
        const double c1 = b - r * (b - a), c2 = a + r * (b - a);
        if (wave.elevation(c1, t) > wave.elevation(c2, t)) b = c2; else a = c1;
      }
    return 0.5 * (a + b);
  };
  const double c_measured = (crest(3.0) - crest(0.0)) / 3.0;
  EXPECT_NEAR(c_measured / std::sqrt(g * (d + H)), 1.0, 1e-7);
  record("crest_speed_relative_error", c_measured / std::sqrt(g * (d + H)) - 1);
  EXPECT_NEAR(wave.celerity(), std::sqrt(g * (d + H)), 1e-14);
  EXPECT_NEAR(crest(0.0), x0, 1e-6);
  EXPECT_NEAR(wave.elevation(x0, 0.0), H, 1e-15);
}

TEST(SolitaryWave, ProfileSatisfiesKdvFirstIntegralAndHasSolitaryVolume)
{
  // The steady KdV solitary wave obeys eta_x^2 = (3/d^3) eta^2 (H - eta); its volume is
  // int eta dx = 2H/K = 4 sqrt(H d^3/3).
  const double H = 0.15, d = 0.8;
  const SolitaryWave wave(H, d, 0.0);
  const double scale = 3 / std::pow(d, 3) * std::pow(2 * H / 3, 2) * (H / 3); // max of the right side
  for (double x : linspace(-6, 6, 49))
    {
      const double eta = wave.elevation(x, 0.4);
      const double eta_x = central_difference([&](double s) { return wave.elevation(s, 0.4); }, x, 1e-5);
      EXPECT_NEAR(eta_x * eta_x, 3 / std::pow(d, 3) * eta * eta * (H - eta), 1e-8 * scale) << "x = " << x;
    }
  const double volume = simpson([&](double x) { return wave.elevation(x, 0.0); }, -40, 40, 40000);
  EXPECT_NEAR(volume / (4 * std::sqrt(H * d * d * d / 3)), 1.0, 1e-10);
  record("volume_relative_error", volume / (4 * std::sqrt(H * d * d * d / 3)) - 1);
}

TEST(SolitaryWave, VelocityIsSeedThesisEq44ForSmallAmplitude)
{
  // u = eta sqrt(g/d) (eq. 4.4) is the small-amplitude limit of u = c eta/(d + eta).
  const double H = 1e-3, d = 1.0;
  const SolitaryWave wave(H, d, 0.0);
  for (double x : linspace(-20, 20, 11))
    {
      const FieldSample s = wave.sample(x, -0.5, 0.0);
      EXPECT_NEAR(s.u / (s.eta * std::sqrt(g / d)), 1.0, 1e-3) << "x = " << x;
    }
}

TEST(SolitaryWave, ContinuityKinematicConditionAndVerticalMomentum)
{
  const double H = 0.2, d = 1.0;
  const SolitaryWave wave(H, d, 1.0);
  const double c = wave.celerity(), K = std::sqrt(3 * H / (4 * d * d * d));
  const double u_scale = c * H / d;
  double worst_div = 0, worst_vertical = 0;
  for (double x : linspace(-3, 5, 17))
    for (double z : linspace(-d, -0.05, 6))
      {
        const FieldSample s = wave.sample(x, z, 0.3);
        const double ux = d_dx(wave, &FieldSample::u, x, z, 0.3, 1e-5), wz = d_dz(wave, &FieldSample::w, x, z, 0.3, 1e-5);
        worst_div = std::max(worst_div, std::abs(ux + wz));
        const double wx = d_dx(wave, &FieldSample::w, x, z, 0.3, 1e-5), pz = d_dz(wave, &FieldSample::p, x, z, 0.3, 1e-5);
        worst_vertical = std::max(worst_vertical, std::abs(rho * (s.wt + s.u * wx + s.w * wz) + pz + rho * g));
        EXPECT_NEAR(s.ut, d_dt(wave, &FieldSample::u, x, z, 0.3, 1e-5), 1e-8 * u_scale * K * c);
        EXPECT_NEAR(s.wt, d_dt(wave, &FieldSample::w, x, z, 0.3, 1e-5), 1e-8 * u_scale * K * c);
      }
  record("divergence_over_K_u", worst_div / (u_scale * K));
  record("vertical_momentum_over_rho_g", worst_vertical / (rho * g));
  EXPECT_LT(worst_div, 1e-8 * u_scale * K);
  EXPECT_LT(worst_vertical, 1e-6 * rho * g);
  // On the surface: eta_t + u eta_x = w exactly, and p = 0.
  const SurfaceResiduals r = surface_residuals(wave, 8.0, 0.3, 1e-6);
  EXPECT_LT(r.kinematic, 1e-8 * u_scale);
  EXPECT_LT(r.dynamic, 1e-9 * rho * g * H);
  for (double x : linspace(-3, 5, 9)) EXPECT_NEAR(wave.sample(x, -d, 0.3).w, 0.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Linear standing wave

TEST(LinearStandingWave, FrequencyFromDispersionAndPeriodicity)
{
  const double A = 0.02, L = 2.0, d = 0.6;
  for (int n : {1, 2, 5})
    {
      const LinearStandingWave wave(A, n, L, d);
      const double k = n * pi / L, omega_ref = std::sqrt(g * k * std::tanh(k * d));
      EXPECT_NEAR(wave.omega() / omega_ref, 1.0, 1e-14);
      const double period = 2 * pi / omega_ref;
      for (double x : {0.0, 0.3, 1.1})
        {
          EXPECT_NEAR(wave.elevation(x, 0.2 + period), wave.elevation(x, 0.2), 1e-15);
          EXPECT_NEAR(wave.elevation(x, 0.2 + period / 2), -wave.elevation(x, 0.2), 1e-15);
        }
      // Nodes of mode n at x = L (2j + 1)/(2n).
      EXPECT_NEAR(wave.elevation(L / (2 * n), 0.1), 0.0, 1e-15);
    }
}

// Euler's equations, with k fixed by the walls, hold only at the natural frequency: this pins
// omega independently of the formula above.
TEST(LinearStandingWave, SatisfiesFieldEquationsWallsBedAndFreeSurface)
{
  const double A = 0.02, L = 2.0, d = 0.6;
  const LinearStandingWave wave(A, 2, L, d);
  const double k = 2 * pi / L, U = A * wave.omega();
  const auto r = field_residuals(wave, linspace(0.1, 1.9, 5), linspace(-d, -0.03, 5), {0.1, 0.5, 0.9}, false, 1e-5);
  record("momentum_over_rho_g_k_A", r.momentum / (rho * g * k * A));
  EXPECT_LT(r.divergence, 1e-8 * k * U);
  EXPECT_LT(r.vorticity, 1e-8 * k * U);
  EXPECT_LT(r.local_acceleration, 1e-8 * wave.omega() * U);
  EXPECT_LT(r.momentum, 1e-7 * rho * g * k * A);
  for (double z : linspace(-d, -0.03, 5))
    for (double t : {0.1, 0.6})
      {
        EXPECT_NEAR(wave.sample(0.0, z, t).u, 0.0, 1e-15); // walls
        EXPECT_NEAR(wave.sample(L, z, t).u, 0.0, 1e-15);
      }
  for (double x : linspace(0, L, 5)) EXPECT_NEAR(wave.sample(x, -d, 0.3).w, 0.0, 1e-15);
  for (double x : linspace(0, L, 21))
    for (double t : {0.05, 0.4})
      {
        const double eta = wave.elevation(x, t);
        if (eta < 0) continue;
        const double eta_t = central_difference([&](double s) { return wave.elevation(x, s); }, t, 1e-5);
        EXPECT_NEAR(wave.sample(x, 0.0, t).w, eta_t, 1e-9);
        EXPECT_NEAR(wave.sample(x, 0.0, t).p, rho * g * eta, 1e-9);
      }
}

// The potentials (used as relaxation-zone targets by the FNPT tank) are those of the velocities:
// grad phi = (u, w) by central differences, at and below the still-water level and up to a crest.
TEST(WavePotentials, GradientIsTheVelocity)
{
  const double H = 0.1, T = 2.0, d = 1.0, h = 1e-5;
  const AiryWave airy(H, T, d, 0.3);
  const StokesSecondOrderWave stokes(H, T, d);
  double worst = 0;
  for (double x : linspace(0.0, 5.0, 6))
    for (double z : {-d, -0.6, -0.2, 0.0, 0.04})
      for (double t : {0.0, 0.7})
        {
          const FieldSample fa = airy.sample(x, std::min(z, airy.elevation(x, t)), t);
          const FieldSample fs = stokes.sample(x, std::min(z, stokes.elevation(x, t)), t);
          const double za = std::min(z, airy.elevation(x, t)), zs = std::min(z, stokes.elevation(x, t));
          const double ua = central_difference([&](double s) { return airy.potential(s, za, t); }, x, h);
          const double wa = central_difference([&](double s) { return airy.potential(x, s, t); }, za, h);
          const double us = central_difference([&](double s) { return stokes.potential(s, zs, t); }, x, h);
          const double ws = central_difference([&](double s) { return stokes.potential(x, s, t); }, zs, h);
          for (double e : {ua - fa.u, wa - fa.w, us - fs.u, ws - fs.w}) worst = std::max(worst, std::abs(e));
        }
  EXPECT_LT(worst, 1e-8);
  record("max_gradient_minus_velocity", worst);
}
