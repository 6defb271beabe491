// Paddle motions: ramp, analytic derivatives, regular first- and second-order strokes (Madsen
// 1971 and its flap analogue; the full Schaffer 1996 theory), sinusoidal paddle, Goring (1978)
// solitary-wave paddle, tabulated signals.
#include "waves/analytic_waves.h"
#include "waves/time_series.h"
#include "waves/wavemaker.h"

#include "numerics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <string>
#include <memory>
#include <stdexcept>
#include <vector>

using namespace hyflume::waves;
using hyflume::waves::test::central_difference;
using hyflume::waves::test::pi;
using hyflume::waves::test::reference_wavenumber;
using hyflume::waves::test::simpson;

namespace {

/// Fourier sine and cosine coefficients of X over [t0, t0 + T] at n omega.
double sine_coefficient(const PaddleMotion &p, double omega, int n, double t0)
{
  const double T = 2 * pi / omega;
  return 2.0 / T * simpson([&](double t) { return p.position(t) * std::sin(n * omega * t); }, t0, t0 + T, 4000);
}
double cosine_coefficient(const PaddleMotion &p, double omega, int n, double t0)
{
  const double T = 2 * pi / omega;
  return 2.0 / T * simpson([&](double t) { return p.position(t) * std::cos(n * omega * t); }, t0, t0 + T, 4000);
}

/// velocity = d position/dt and acceleration = d velocity/dt, by central differences at times ts.
void expect_consistent_derivatives(const PaddleMotion &p, const std::vector<double> &ts, double x_scale,
                                   double t_scale, const char *what)
{
  const double h = 1e-5 * t_scale;
  for (double t : ts)
    {
      const double v_fd = central_difference([&](double s) { return p.position(s); }, t, h);
      const double a_fd = central_difference([&](double s) { return p.velocity(s); }, t, h);
      EXPECT_NEAR(p.velocity(t), v_fd, 1e-7 * x_scale / t_scale) << what << ", t = " << t;
      EXPECT_NEAR(p.acceleration(t), a_fd, 1e-7 * x_scale / (t_scale * t_scale)) << what << ", t = " << t;
    }
}

std::vector<double> times(double t0, double t1, int n)
{
  std::vector<double> ts;
  for (int i = 0; i < n; ++i) ts.push_back(t0 + (t1 - t0) * (i + 0.37) / n); // avoid the ramp's kinks
  return ts;
}

} // namespace

TEST(Ramp, HalfCosineValuesAndDerivatives)
{
  const double Tr = 3.0;
  EXPECT_EQ(ramp(-1.0, Tr), 0.0);
  EXPECT_EQ(ramp(0.0, Tr), 0.0);
  EXPECT_NEAR(ramp(Tr / 2, Tr), 0.5, 1e-15);
  EXPECT_NEAR(ramp(Tr / 4, Tr), 0.5 * (1 - std::cos(pi / 4)), 1e-15); // seed thesis eq. 5.5
  EXPECT_EQ(ramp(Tr, Tr), 1.0);
  EXPECT_EQ(ramp(10 * Tr, Tr), 1.0);
  EXPECT_EQ(ramp(0.1, 0.0), 1.0); // no ramp: a step at t = 0
  for (double t : times(0, Tr, 17))
    {
      EXPECT_NEAR(ramp_derivative(t, Tr, 1), central_difference([&](double s) { return ramp(s, Tr); }, t, 1e-6), 1e-9);
      EXPECT_NEAR(ramp_derivative(t, Tr, 2),
                  central_difference([&](double s) { return ramp_derivative(s, Tr, 1); }, t, 1e-6), 1e-8);
      EXPECT_GT(ramp_derivative(t, Tr, 1), 0.0); // monotone
    }
  EXPECT_THROW(ramp(1.0, -1.0), std::invalid_argument);
}

TEST(RegularPaddle, FirstOrderStrokeAndPhaseFollowTheTransferFunction)
{
  for (PaddleType type : {PaddleType::piston, PaddleType::flap})
    {
      RegularWaveSpec spec;
      spec.height = 0.08;
      spec.period = 1.6;
      spec.depth = 0.6;
      spec.paddle = type;
      spec.hinge_above_bed = 0.1;
      spec.ramp_time = 2 * spec.period;
      const auto paddle = make_regular_paddle(spec);
      const double omega = 2 * pi / spec.period, k = reference_wavenumber(omega, spec.depth, 9.81), kh = k * spec.depth;
      // Transfer function written out here: eq. 3.53 (piston) or the general-hinge flap formula.
      const double l = spec.hinge_above_bed, h = spec.depth;
      const double m1 = type == PaddleType::piston
                          ? 2 * (std::cosh(2 * kh) - 1) / (std::sinh(2 * kh) + 2 * kh)
                          : 4 * std::sinh(kh) / (std::sinh(2 * kh) + 2 * kh)
                              * (std::sinh(kh) - (std::cosh(kh) - std::cosh(k * l)) / (k * (h - l)));
      // After the ramp: X = (S/2) sin(omega t) exactly, S = H/m1, no cosine part, no harmonics.
      const double t0 = 3 * spec.period;
      EXPECT_NEAR(sine_coefficient(*paddle, omega, 1, t0), 0.5 * spec.height / m1, 1e-12);
      EXPECT_NEAR(cosine_coefficient(*paddle, omega, 1, t0), 0.0, 1e-12);
      EXPECT_NEAR(sine_coefficient(*paddle, omega, 2, t0), 0.0, 1e-12);
      EXPECT_NEAR(regular_wave_stroke(spec), spec.height / m1, 1e-12);
      // Inside the ramp X = R(t) (S/2) sin(omega t).
      const double t = 0.7 * spec.ramp_time;
      EXPECT_NEAR(paddle->position(t), ramp(t, spec.ramp_time) * 0.5 * spec.height / m1 * std::sin(omega * t), 1e-14);
      EXPECT_EQ(paddle->position(-0.5), 0.0);
      EXPECT_EQ(paddle->velocity(0.0), 0.0);
    }
}

TEST(RegularPaddle, PistonSecondOrderIsMadsenFormula)
{
  // Madsen (1971): X = (S/2) sin wt + H^2/(32 h) (3 cosh kh / sinh^3 kh - 2/m1) sin 2wt, m1 = H/S.
  const double g = 9.81;
  double worst = 0;
  for (double depth : {0.3, 0.5, 1.0})
    {
      RegularWaveSpec spec;
      spec.height = 0.04;
      spec.period = 2.0;
      spec.depth = depth;
      spec.order = 2;
      spec.second_order_theory = SecondOrderTheory::long_wave;
      spec.ramp_time = 2.0;
      const auto paddle = make_regular_paddle(spec);
      const double omega = 2 * pi / spec.period, k = reference_wavenumber(omega, depth, g), kh = k * depth;
      const double m1 = 2 * (std::cosh(2 * kh) - 1) / (std::sinh(2 * kh) + 2 * kh);
      const double madsen = spec.height * spec.height / (32 * depth)
                            * (3 * std::cosh(kh) / std::pow(std::sinh(kh), 3) - 2 / m1);
      const double t0 = 5.0;
      EXPECT_NEAR(sine_coefficient(*paddle, omega, 2, t0) / madsen, 1.0, 1e-10) << "kh = " << kh;
      worst = std::max(worst, std::abs(sine_coefficient(*paddle, omega, 2, t0) / madsen - 1));
      hyflume::waves::test::record("A2_over_S1_at_kh_" + std::to_string(kh), madsen / (0.5 * spec.height / m1));
      EXPECT_NEAR(second_order_paddle_amplitude(spec) / madsen, 1.0, 1e-12);
      EXPECT_NEAR(sine_coefficient(*paddle, omega, 1, t0), 0.5 * spec.height / m1, 1e-12); // first order unchanged
      EXPECT_NEAR(cosine_coefficient(*paddle, omega, 2, t0), 0.0, 1e-12);
    }
  hyflume::waves::test::record("max_relative_error_vs_madsen", worst);
}

// The flap's second-order amplitude, re-derived numerically from the depth-integrated second-order
// paddle condition (Madsen's argument, see wavemaker.cc): 2 w A2 int f dz = [int (u22 - G) dz]_{cos 2wt}
// with G = X1_z phi1_z - X1 phi1_xx on x = 0, the textbook first-order potential
// phi1 = g H/(2w) cosh k(h+z)/cosh kh sin(kx - wt), the Stokes bound potential
// phi22 = 3 H^2 w/32 cosh 2k(h+z)/sinh^4 kh sin 2(kx - wt), derivatives by finite differences and
// integrals by quadrature, so none of the closed-form algebra of wavemaker.cc is reused. For the
// piston the same procedure must give Madsen's published formula.
TEST(RegularPaddle, SecondOrderAmplitudeMatchesNumericalDepthIntegratedCondition)
{
  const double g = 9.81, H = 0.03, T = 1.5;
  double worst = 0;
  for (double h : {0.4, 0.8})
    for (double l_over_h : {-1.0, 0.0, 0.3, 0.6})
      {
        const bool piston = l_over_h < -0.5;
        RegularWaveSpec spec;
        spec.height = H;
        spec.period = T;
        spec.depth = h;
        spec.paddle = piston ? PaddleType::piston : PaddleType::flap;
        spec.hinge_above_bed = piston ? 0.0 : l_over_h * h;
        spec.order = 2;
        spec.second_order_theory = SecondOrderTheory::long_wave;
        const double w = 2 * pi / T, k = reference_wavenumber(w, h, g), kh = k * h;
        const double S = regular_wave_stroke(spec);
        const double zh = -h + spec.hinge_above_bed;
        // Paddle shape on the wetted part above the hinge (the quadratures below split at the
        // hinge, so each piece sees a smooth integrand, one-sided limits at the hinge included).
        const double z_split = piston ? -0.5 * h : std::max(zh, -h);
        auto f = [&](double z) { return piston ? 1.0 : (z - zh) / (0.0 - zh); };
        auto f_z = [&](double) { return piston ? 0.0 : 1.0 / (0.0 - zh); };
        auto phi1 = [&](double x, double z, double t) {
          return g * H / (2 * w) * std::cosh(k * (h + z)) / std::cosh(kh) * std::sin(k * x - w * t);
        };
        auto phi22 = [&](double x, double z, double t) {
          return 3 * H * H * w / 32 * std::cosh(2 * k * (h + z)) / std::pow(std::sinh(kh), 4) * std::sin(2 * (k * x - w * t));
        };
        const double dx = 1e-3 / k;
        auto flux_mismatch = [&](double t) {
          auto u22 = [&](double z) { return central_difference([&](double s) { return phi22(s, z, t); }, 0.0, dx); };
          auto paddle_terms = [&](double z) { // X1_z phi1_z - X1 phi1_xx, on the paddle only
            const double X1 = f(z) * 0.5 * S * std::sin(w * t), X1_z = f_z(z) * 0.5 * S * std::sin(w * t);
            const double phi1_z = central_difference([&](double s) { return phi1(0, s, t); }, z, dx);
            const double phi1_xx = (phi1(dx, z, t) - 2 * phi1(0, z, t) + phi1(-dx, z, t)) / (dx * dx);
            return X1_z * phi1_z - X1 * phi1_xx;
          };
          const double below = piston ? simpson([&](double z) { return u22(z) - paddle_terms(z); }, -h, z_split, 200)
                                      : simpson(u22, -h, z_split, 200); // no paddle below the hinge
          return below + simpson([&](double z) { return u22(z) - paddle_terms(z); }, z_split, 0.0, 200);
        };
        const double cos2 = 2.0 / T * simpson([&](double t) { return flux_mismatch(t) * std::cos(2 * w * t); }, 0, T, 200);
        const double h_e = (piston ? simpson(f, -h, z_split, 200) : 0.0) + simpson(f, z_split, 0.0, 200);
        const double A2_numerical = cos2 / (2 * w * h_e);
        EXPECT_NEAR(second_order_paddle_amplitude(spec) / A2_numerical, 1.0, 1e-5)
          << "h = " << h << ", hinge/h = " << l_over_h;
        worst = std::max(worst, std::abs(second_order_paddle_amplitude(spec) / A2_numerical - 1));
        const auto paddle = make_regular_paddle(spec);
        EXPECT_NEAR(sine_coefficient(*paddle, w, 2, 0.0) / A2_numerical, 1.0, 1e-5);
        if (piston)
          {
            const double m1 = 2 * (std::cosh(2 * kh) - 1) / (std::sinh(2 * kh) + 2 * kh);
            const double madsen = H * H / (32 * h) * (3 * std::cosh(kh) / std::pow(std::sinh(kh), 3) - 2 / m1);
            EXPECT_NEAR(A2_numerical / madsen, 1.0, 1e-5) << "procedure reproduces Madsen, h = " << h;
          }
      }
  hyflume::waves::test::record("max_relative_error_vs_numerical_condition", worst);
}

// The full theory (Schaffer 1996; waves/second_order_wavemaker.cc). Its first-order part is an
// eigenfunction expansion whose progressive amplitude must be the closed-form transfer function.
TEST(FullSecondOrderTheory, FirstOrderModalSolutionIsTheTransferFunction)
{
  for (double T : {1.0, 2.0, 4.0})
    for (double l : {-100.0, -0.2, 0.0, 0.15})
      {
        RegularWaveSpec spec;
        spec.period = T;
        spec.depth = 0.4;
        spec.paddle = l < -50 ? PaddleType::piston : PaddleType::flap;
        spec.hinge_above_bed = l < -50 ? 0.0 : l;
        const double k = reference_wavenumber(2 * pi / T, spec.depth, spec.gravity);
        EXPECT_NEAR(first_order_modal_height_to_stroke(spec) /
                      paddle_height_to_stroke(spec.paddle, k, spec.depth, spec.hinge_above_bed), 1.0, 1e-12)
          << "T = " << T << ", hinge = " << l;
      }
}

// As kh -> 0 the evanescent modes and the depth variation of the second-order flux vanish and the
// full theory must reduce to Madsen's (1971) long-wave formula; at kh = 0.68 (the FNPT case) the
// two differ by a fifth, the difference cases/fnpt_second_order measures.
TEST(FullSecondOrderTheory, PistonTendsToMadsenInTheLongWaveLimit)
{
  struct Case { double period, tolerance; };
  for (Case c : {Case{16.0, 1e-3}, Case{8.0, 1e-3}, Case{4.0, 1e-2}})
    {
      RegularWaveSpec spec;
      spec.height = 0.04;
      spec.period = c.period;
      spec.depth = 0.4;
      const std::complex<double> A2 = second_order_paddle_complex_amplitude(spec);
      const double madsen = second_order_paddle_amplitude(spec);
      const double kh = reference_wavenumber(2 * pi / c.period, spec.depth, spec.gravity) * spec.depth;
      EXPECT_NEAR(-A2.imag() / madsen, 1.0, c.tolerance) << "kh = " << kh; // sin(2wt) part
      EXPECT_LT(std::abs(A2.real()), c.tolerance * madsen) << "kh = " << kh; // cos(2wt) part
      hyflume::waves::test::record("full_over_madsen_at_kh_" + std::to_string(kh), -A2.imag() / madsen);
    }
  RegularWaveSpec spec; // the FNPT case
  spec.height = 0.04;
  spec.period = 2.0;
  spec.depth = 0.4;
  const double ratio = std::abs(second_order_paddle_complex_amplitude(spec)) / second_order_paddle_amplitude(spec);
  hyflume::waves::test::record("full_over_madsen_at_kh_0.680", ratio);
  EXPECT_GT(ratio, 1.1);
}

// The evanescent series, Richardson-extrapolated from M and 2M modes, is converged at the default
// M = 200: it agrees with M = 800 to 1e-4 for pistons and flaps, in shallow and deep water.
TEST(FullSecondOrderTheory, EvanescentSeriesConverges)
{
  double worst = 0;
  for (double T : {1.0, 2.0, 4.0})
    for (double l : {-100.0, 0.0, 0.1})
      {
        RegularWaveSpec spec;
        spec.height = 0.04;
        spec.period = T;
        spec.depth = 0.4;
        spec.paddle = l < -50 ? PaddleType::piston : PaddleType::flap;
        spec.hinge_above_bed = l < -50 ? 0.0 : l;
        const std::complex<double> a200 = second_order_paddle_complex_amplitude(spec, 200),
                                   a800 = second_order_paddle_complex_amplitude(spec, 800);
        const double e = std::abs(a200 - a800) / std::abs(a800);
        EXPECT_LT(e, 1e-4) << "T = " << T << ", hinge = " << l;
        worst = std::max(worst, e);
      }
  hyflume::waves::test::record("max_relative_change_200_to_800_modes", worst);
}

// A flap hinged far below the bed moves almost uniformly over the depth: its full second-order
// stroke tends to the piston's (relative difference O(h / |l|)).
TEST(FullSecondOrderTheory, FlapWithADeepHingeTendsToThePiston)
{
  RegularWaveSpec piston;
  piston.height = 0.04;
  piston.period = 2.0;
  piston.depth = 0.4;
  RegularWaveSpec flap = piston;
  flap.paddle = PaddleType::flap;
  const std::complex<double> ap = second_order_paddle_complex_amplitude(piston);
  for (double l : {-40.0, -400.0})
    {
      flap.hinge_above_bed = l;
      const double e = std::abs(second_order_paddle_complex_amplitude(flap) - ap) / std::abs(ap);
      EXPECT_LT(e, 5 * piston.depth / std::abs(l)) << "hinge " << l << " m";
    }
}

// make_regular_paddle with order 2 adds Re{A2 e^{2 i w t}} of the selected theory (default full).
TEST(FullSecondOrderTheory, RegularPaddleUsesTheComplexAmplitude)
{
  for (PaddleType type : {PaddleType::piston, PaddleType::flap})
    {
      RegularWaveSpec spec;
      spec.height = 0.04;
      spec.period = 2.0;
      spec.depth = 0.4;
      spec.paddle = type;
      spec.hinge_above_bed = 0.1;
      spec.order = 2;
      const std::complex<double> A2 = second_order_paddle_complex_amplitude(spec);
      const auto p = make_regular_paddle(spec);
      const double w = 2 * pi / spec.period, t0 = spec.period; // one period after the start
      EXPECT_NEAR(cosine_coefficient(*p, w, 2, t0), A2.real(), 1e-9);
      EXPECT_NEAR(sine_coefficient(*p, w, 2, t0), -A2.imag(), 1e-9);
      EXPECT_NEAR(sine_coefficient(*p, w, 1, t0), 0.5 * regular_wave_stroke(spec), 1e-9);
    }
}

TEST(RegularPaddle, DerivativesAreConsistentIncludingRampAndSecondOrder)
{
  for (PaddleType type : {PaddleType::piston, PaddleType::flap})
    for (int order : {1, 2})
      {
        RegularWaveSpec spec;
        spec.paddle = type;
        spec.order = order;
        spec.ramp_time = 3.0;
        const auto p = make_regular_paddle(spec);
        expect_consistent_derivatives(*p, times(0.0, 8.0, 40), regular_wave_stroke(spec), spec.period / (2 * pi),
                                      "regular paddle");
      }
}

TEST(SinusoidalPaddle, SeedFlumeMotion)
{
  // The seed's flume: stroke 0.2 m, omega = 3.13 rad/s.
  const double S = 0.2, omega = 3.13, Tr = 4.0;
  const auto p = make_sinusoidal_paddle(S, omega, Tr);
  for (double t : times(0.0, 12.0, 30))
    EXPECT_NEAR(p->position(t), ramp(t, Tr) * 0.5 * S * std::sin(omega * t), 1e-15);
  EXPECT_NEAR(p->velocity(7.0), 0.5 * S * omega * std::cos(omega * 7.0), 1e-14);
  EXPECT_NEAR(p->acceleration(7.0), -0.5 * S * omega * omega * std::sin(omega * 7.0), 1e-14);
  expect_consistent_derivatives(*p, times(0.0, 8.0, 30), S, 1.0 / omega, "sinusoidal paddle");
}

// Goring (1978), seed thesis eqs. 4.5-4.6.
class GoringPaddle : public ::testing::Test
{
protected:
  const double H = 0.1, d = 1.0, g = 9.81;
  const double K = std::sqrt(3 * H / (4 * d * d * d)), c = std::sqrt(g * (d + H));
  const std::unique_ptr<PaddleMotion> paddle = make_goring_solitary_paddle(H, d, g);
  const SolitaryWave target{H, d, -goring_crest_offset(H, d), g};
  const double t_end = (2 * goring_crest_offset(H, d) + 12 / K) / c; // crest well past the paddle
};

TEST_F(GoringPaddle, FinalStrokeIsSqrt16Hd3)
{
  const double S = std::sqrt(16 * H * d / 3);
  EXPECT_NEAR(paddle->position(t_end) / S, 1.0, 0.01);
  hyflume::waves::test::record("stroke_over_sqrt16Hd3", paddle->position(t_end) / S);
  // The remaining shortfall is the start offset: (1 + tanh 3.8)/2 = 0.99950.
  EXPECT_NEAR(paddle->position(10 * t_end) / S, 0.5 * (1 + std::tanh(3.8)), 1e-12);
  // The paddle displaces the wave's volume: S d = int eta dx (quadrature of the target wave).
  const double volume = simpson([&](double x) { return target.elevation(x, 0.0); }, -30 / K - 3.8 / K, 30 / K - 3.8 / K, 20000);
  EXPECT_NEAR(S * d / volume, 1.0, 1e-9);
  hyflume::waves::test::record("stroke_times_depth_over_volume_minus_1", S * d / volume - 1);
}

TEST_F(GoringPaddle, VelocityIsCEtaOverDPlusEtaAlongTheTrajectory)
{
  double worst = 0;
  for (double t : times(0.0, t_end, 200))
    {
      const double X = paddle->position(t), eta = target.elevation(X, t);
      EXPECT_NEAR(paddle->velocity(t), c * eta / (d + eta), 1e-13 * c) << "t = " << t;
      worst = std::max(worst, std::abs(paddle->velocity(t) - c * eta / (d + eta)) / c);
    }
  hyflume::waves::test::record("max_velocity_error_over_c", worst);
  // Starts (almost) at rest: eta/H = sech^2(3.8) = 2.0e-3 at the paddle at t = 0.
  EXPECT_NEAR(target.elevation(0.0, 0.0) / H, 2.0e-3, 0.05e-3);
  EXPECT_EQ(paddle->position(0.0), 0.0);
}

TEST_F(GoringPaddle, TrajectoryMatchesRungeKuttaIntegrationOfGoringsOde)
{
  // dX/dt = c eta(X, t)/(d + eta(X, t)) integrated from X(0) = 0 with classical RK4; independent of
  // the implicit (Newton) solution of eq. 4.5.
  auto rhs = [&](double t, double X) {
    const double eta = target.elevation(X, t);
    return c * eta / (d + eta);
  };
  const int n = 20000;
  const double dt = t_end / n;
  double X = 0, max_error = 0;
  for (int i = 0; i < n; ++i)
    {
      const double t = i * dt;
      const double k1 = rhs(t, X), k2 = rhs(t + dt / 2, X + dt / 2 * k1), k3 = rhs(t + dt / 2, X + dt / 2 * k2),
                   k4 = rhs(t + dt, X + dt * k3);
      X += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      max_error = std::max(max_error, std::abs(X - paddle->position(t + dt)));
    }
  EXPECT_LT(max_error, 1e-9 * std::sqrt(16 * H * d / 3));
  hyflume::waves::test::record("max_rk4_difference_over_stroke", max_error / std::sqrt(16 * H * d / 3));
}

TEST_F(GoringPaddle, MotionIsMonotoneAndDerivativesConsistent)
{
  double previous = 0;
  for (double t : times(0.0, t_end, 500))
    {
      const double X = paddle->position(t);
      EXPECT_GT(X, previous);
      EXPECT_GT(paddle->velocity(t), 0.0);
      previous = X;
    }
  expect_consistent_derivatives(*paddle, times(0.0, t_end, 50), std::sqrt(16 * H * d / 3), 1 / (K * c), "Goring");
}

// The third-order profile (Grimshaw 1971, Fenton 1972), written out here independently of the
// polynomial form of wavemaker.cc, and the Goring paddle that follows it.
TEST(GoringPaddleThirdOrder, ProfileCelerityAndTrajectory)
{
  const double d = 1.0, g = 9.81;
  for (double e : {0.1, 0.2, 0.3})
    {
      const double H = e * d;
      const double alpha = std::sqrt(0.75 * e) * (1 - 5.0 / 8 * e + 71.0 / 128 * e * e);
      auto eta = [&](double xi) {
        const double s = 1 / std::cosh(alpha * xi / d), t = std::tanh(alpha * xi / d);
        return d * (e * s * s - 0.75 * e * e * s * s * t * t + e * e * e * (5.0 / 8 * s * s * t * t - 101.0 / 80 * std::pow(s, 4) * t * t));
      };
      for (double xi : {0.0, 0.3, -1.0, 2.5, 7.0})
        EXPECT_NEAR(solitary_elevation(H, d, xi, SolitaryTheory::third_order), eta(xi), 1e-15) << "xi = " << xi;
      EXPECT_NEAR(solitary_elevation(H, d, 0.0, SolitaryTheory::third_order), H, 1e-15); // crest height H
      // Celerity: Grimshaw's c^2 against Fenton's (1972) c/sqrt(gd) = 1 + e/2 - 3e^2/20 + 3e^3/56,
      // the same to third order.
      const double c = solitary_celerity(H, d, g, SolitaryTheory::third_order);
      EXPECT_NEAR(c / std::sqrt(g * d), 1 + e / 2 - 3 * e * e / 20 + 3 * e * e * e / 56, 2 * std::pow(e, 4));

      // Trajectory against RK4 integration of dX/dt = c eta(c t - X - x0)/(d + eta).
      const auto paddle = make_goring_solitary_paddle(H, d, g, SolitaryTheory::third_order);
      const double x0 = goring_crest_offset(H, d, SolitaryTheory::third_order);
      // Starts almost at rest: sech^2(3.8) = 2.0e-3 times the tail factor 1 - 3e/4 + 5e^2/8 of the profile.
      EXPECT_NEAR(eta(-x0) / H, 2.0e-3 * (1 - 0.75 * e + 5.0 / 8 * e * e), 0.02e-3);
      auto rhs = [&](double t, double X) {
        const double h = eta(c * t - X - x0);
        return c * h / (d + h);
      };
      const double t_end = (2 * x0 + 12 * d / alpha) / c;
      const int n = 20000;
      const double dt = t_end / n;
      double X = 0, max_error = 0;
      for (int i = 0; i < n; ++i)
        {
          const double t = i * dt;
          const double k1 = rhs(t, X), k2 = rhs(t + dt / 2, X + dt / 2 * k1), k3 = rhs(t + dt / 2, X + dt / 2 * k2),
                       k4 = rhs(t + dt, X + dt * k3);
          X += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
          max_error = std::max(max_error, std::abs(X - paddle->position(t + dt)));
        }
      const double volume = simpson(eta, -x0, 40 * d / alpha, 40000); // the wave's volume per unit width
      EXPECT_LT(max_error, 1e-9 * volume / d) << "e = " << e;
      // The paddle displaces the wave's volume: X(inf) d = int eta dxi from the start phase on.
      EXPECT_NEAR(paddle->position(20 * t_end) * d / volume, 1.0, 1e-9) << "e = " << e;
      expect_consistent_derivatives(*paddle, times(0.0, t_end, 50), volume / d, d / (alpha * c), "Goring third order");
      // The third-order wave is wider than the first-order one (alpha < sqrt(3e/4)): larger stroke.
      EXPECT_GT(volume / d, std::sqrt(16 * H * d / 3) * 0.999);
    }
}

// --- Tabulated signals (a measured stroke, a tank-motion record) ---------------------------------

// Catmull-Rom tangents are exact for a quadratic on equispaced samples, and the cubic Hermite
// interpolant with exact tangents reproduces it: value, rate and second rate exact between the
// interior samples.
TEST(TabulatedSignal, ReproducesAQuadraticExactly)
{
  std::vector<double> t, y;
  for (int i = 0; i <= 20; ++i)
    {
      t.push_back(0.1 * i);
      y.push_back(1 + 2 * t.back() + 3 * t.back() * t.back());
    }
  const hyflume::waves::TabulatedSignal s(t, y);
  for (double tt = 0.13; tt < 1.85; tt += 0.071)
    {
      double v, d1, d2;
      s.evaluate(tt, v, d1, d2);
      EXPECT_NEAR(v, 1 + 2 * tt + 3 * tt * tt, 1e-12) << tt;
      EXPECT_NEAR(d1, 2 + 6 * tt, 1e-11) << tt;
      EXPECT_NEAR(d2, 6, 1e-9) << tt;
    }
}

// Sampled every h, a sinusoid is interpolated with errors that fall as h^3 (value), h^2 (rate) and
// h (second rate), the orders of the Catmull-Rom tangents' truncation error; outside the samples
// the end values hold at rest.
TEST(TabulatedSignal, ConvergesOnASinusoidAtTheOrdersOfItsTangents)
{
  const double omega = 3.13, a = 0.1;
  auto max_errors = [&](double h) {
    std::vector<double> t, y;
    for (double tt = 0; tt <= 10 + 1e-12; tt += h)
      {
        t.push_back(tt);
        y.push_back(a * std::sin(omega * tt));
      }
    const hyflume::waves::TabulatedSignal s(t, y);
    std::array<double, 3> e{0, 0, 0};
    for (double tt = 1; tt < 9; tt += 0.0037)
      {
        double v, d1, d2;
        s.evaluate(tt, v, d1, d2);
        e[0] = std::max(e[0], std::abs(v - a * std::sin(omega * tt)));
        e[1] = std::max(e[1], std::abs(d1 - a * omega * std::cos(omega * tt)));
        e[2] = std::max(e[2], std::abs(d2 + a * omega * omega * std::sin(omega * tt)));
      }
    return e;
  };
  const auto coarse = max_errors(0.02), fine = max_errors(0.01);
  EXPECT_NEAR(std::log2(coarse[0] / fine[0]), 3, 0.3);
  EXPECT_NEAR(std::log2(coarse[1] / fine[1]), 2, 0.3);
  EXPECT_NEAR(std::log2(coarse[2] / fine[2]), 1, 0.3);
  // At 200 samples per period the stroke record is good to 1e-5 of its amplitude.
  EXPECT_LT(fine[0], 1e-5 * a);

  const hyflume::waves::TabulatedSignal s({1, 2, 3}, {0.5, 0.7, 0.2});
  double v, d1, d2;
  s.evaluate(0.2, v, d1, d2);
  EXPECT_EQ(v, 0.5);
  EXPECT_EQ(d1, 0);
  s.evaluate(7, v, d1, d2);
  EXPECT_EQ(v, 0.2);
  EXPECT_EQ(d2, 0);
  EXPECT_THROW(hyflume::waves::TabulatedSignal({0, 0}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(hyflume::waves::TabulatedSignal({0}, {1}), std::invalid_argument);
}
