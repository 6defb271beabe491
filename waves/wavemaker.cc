// Wavemaker theory: transfer functions, ramps, paddle motions, spectra and irregular signals.
// References (cited next to each formula):
//   Biesel & Suquet (1951), Les appareils generateurs de houle en laboratoire, La Houille Blanche 6.
//   Dean & Dalrymple (1984), Water Wave Mechanics for Engineers and Scientists, ch. 6 (wavemakers),
//     ch. 11 (Stokes second order).
//   Madsen (1971), On the generation of long waves, J. Geophys. Res. 76(36), 8672-8683.
//   Schaffer (1996), Second-order wavemaker theory for irregular waves, Ocean Eng. 23(1), 47-88.
//   Goring (1978), Tsunamis: the propagation of long waves onto a shelf, Caltech report KH-R-38.
//   Hasselmann et al. (1973), JONSWAP, Dtsch. Hydrogr. Z. A8(12); Bretschneider (1959), Wave
//     variability and wave spectra for wind-generated gravity waves, US Army BEB Tech. Memo 118.
//   Seed thesis (shared/seed/thesis-sph-nonlinear-waves.txt): eqs. 3.53, 4.5-4.6, 5.3-5.5.
#include "waves/wavemaker.h"

#include "waves/dispersion.h"

#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace hyflume::waves {

namespace {

constexpr double pi = 3.14159265358979323846;

void require(bool ok, const std::string &what)
{
  if (!ok) throw std::invalid_argument(what);
}

/// 2 tanh(kh) / (1 + 2kh / sinh 2kh): the piston transfer function of seed thesis eq. 3.53 (Dean &
/// Dalrymple 1984, §6.2) rewritten with 4 sinh^2 kh = 2 tanh kh sinh 2kh, so that it neither
/// cancels for kh -> 0 (where it tends to kh) nor overflows for kh -> inf (where it tends to 2).
double piston_ratio(double kh)
{
  const double x = 2.0 * kh;
  // x / sinh x without overflow: 2 x e^{-x} / (1 - e^{-2x})
  const double x_over_sinh = x < 1e-4 ? 1.0 - x * x / 6.0
                                      : 2.0 * x * std::exp(-x) / (-std::expm1(-2.0 * x));
  return 2.0 * std::tanh(kh) / (1.0 + x_over_sinh);
}

} // namespace

double piston_height_to_stroke(double k, double depth)
{
  require(k > 0 && depth > 0, "piston_height_to_stroke: k and depth must be positive");
  return piston_ratio(k * depth);
}

// Biesel & Suquet (1951); Dean & Dalrymple (1984) §6.2 for a paddle whose displacement is
// X(z, t) = f(z) (S/2) sin(omega t), f = 1 at the still-water level. Projecting the paddle velocity
// onto the progressive mode cosh k(h+z) (the evanescent modes carry no energy away) gives
//   H/S = 4 k sinh kh / (sinh 2kh + 2kh) * int_{-h}^{0} f(z) cosh k(h+z) dz.
// For the flap hinged at l above the bed, f = (s - l)/(h - l) for s = z + h > max(l, 0) and 0 below,
// and the integral is sinh kh / k - (cosh kh - cosh k s0) / (k^2 (h - l)), s0 = max(l, 0), so
//   H/S = P(kh) [1 - r],  r = (cosh kh - cosh k s0) / (k (h - l) sinh kh),  P = piston H/S.
// (l = 0: r = tanh(kh/2)/kh, which is D&D's 4 (sinh kh/kh)(kh sinh kh - cosh kh + 1)/(sinh 2kh + 2kh).)
// r is evaluated through cosh a - cosh b = 2 sinh((a+b)/2) sinh((a-b)/2) with the exponentials
// factored out, which makes it exact near l -> h (r -> 1, H/S -> 0) and free of overflow.
double flap_height_to_stroke(double k, double depth, double hinge_above_bed)
{
  require(k > 0 && depth > 0, "flap_height_to_stroke: k and depth must be positive");
  require(hinge_above_bed <= depth, "flap_height_to_stroke: the hinge must not be above the still-water level");
  const double kh = k * depth;
  const double l = hinge_above_bed;
  double r;
  if (l >= 0)
    {
      // r = (1 - e^{-k(h+l)}) (1 - e^{-k(h-l)}) / (k (h-l) (1 - e^{-2kh})), with
      // (1 - e^{-y})/y -> 1 as y = k(h-l) -> 0.
      const double y = k * (depth - l);
      const double one_minus_e_y_over_y = y < 1e-8 ? 1.0 - y / 2.0 : -std::expm1(-y) / y;
      r = -std::expm1(-k * (depth + l)) * one_minus_e_y_over_y / (-std::expm1(-2.0 * kh));
    }
  else
    r = std::tanh(kh / 2.0) / (k * (depth - l)); // s0 = 0: (cosh kh - 1)/sinh kh = tanh(kh/2)
  return piston_ratio(kh) * (1.0 - r);
}

double paddle_height_to_stroke(PaddleType paddle, double k, double depth, double hinge_above_bed)
{
  return paddle == PaddleType::piston ? piston_height_to_stroke(k, depth)
                                      : flap_height_to_stroke(k, depth, hinge_above_bed);
}

// Half-cosine ramp of seed thesis eq. 5.5, R = (1 - cos(pi t / T_r)) / 2 on 0 < t < T_r.
double ramp_derivative(double t, double duration, int order)
{
  require(duration >= 0, "ramp: duration must not be negative");
  require(order >= 0 && order <= 2, "ramp_derivative: order must be 0, 1 or 2");
  if (t <= 0) return 0.0;
  if (t >= duration) return order == 0 ? 1.0 : 0.0;
  const double w = pi / duration;
  switch (order)
    {
    case 0: return 0.5 * (1.0 - std::cos(w * t));
    case 1: return 0.5 * w * std::sin(w * t);
    default: return 0.5 * w * w * std::cos(w * t);
    }
}

double ramp(double t, double duration) { return ramp_derivative(t, duration, 0); }

namespace {

/// X(t) = sum_j R(t)^{p_j} A_j sin(omega_j t + phase_j) for t > 0, at rest before: the regular,
/// sinusoidal and irregular paddles. p = 1 for first-order components; p = 2 for the second-order
/// one, whose bound-wave target grows with the square of the first-order amplitude. Derivatives are
/// analytic (product rule with the ramp's derivatives).
class HarmonicPaddle : public PaddleMotion
{
public:
  struct Harmonic { double amplitude, omega, phase; int ramp_power; };

  HarmonicPaddle(std::vector<Harmonic> harmonics, double ramp_time)
    : harmonics_(std::move(harmonics)), ramp_time_(ramp_time)
  {
    require(ramp_time >= 0, "paddle: ramp time must not be negative");
  }
  double position(double t) const override { return derivative(t, 0); }
  double velocity(double t) const override { return derivative(t, 1); }
  double acceleration(double t) const override { return derivative(t, 2); }

private:
  double derivative(double t, int order) const
  {
    if (t <= 0) return 0.0;
    const double r0 = ramp_derivative(t, ramp_time_, 0), r1 = ramp_derivative(t, ramp_time_, 1),
                 r2 = ramp_derivative(t, ramp_time_, 2);
    // Envelopes E_p = R^p and their first two derivatives.
    const double e[3][3] = {{1.0, 0.0, 0.0},
                            {r0, r1, r2},
                            {r0 * r0, 2.0 * r0 * r1, 2.0 * (r1 * r1 + r0 * r2)}};
    double sum = 0;
    for (const Harmonic &h : harmonics_)
      {
        const double s = std::sin(h.omega * t + h.phase), c = std::cos(h.omega * t + h.phase);
        const double s0 = h.amplitude * s, s1 = h.amplitude * h.omega * c,
                     s2 = -h.amplitude * h.omega * h.omega * s;
        const double *E = e[h.ramp_power];
        if (order == 0) sum += E[0] * s0;
        else if (order == 1) sum += E[1] * s0 + E[0] * s1;
        else sum += E[2] * s0 + 2.0 * E[1] * s1 + E[0] * s2;
      }
    return sum;
  }

  std::vector<Harmonic> harmonics_;
  double ramp_time_;
};

void check(const RegularWaveSpec &s)
{
  require(s.height > 0 && s.period > 0 && s.depth > 0 && s.gravity > 0,
          "regular wave: height, period, depth and gravity must be positive");
  require(s.order == 1 || s.order == 2, "regular wave: order must be 1 or 2");
  require(s.paddle == PaddleType::piston || s.hinge_above_bed < s.depth,
          "regular wave: the flap hinge must be below the still-water level");
  require(s.ramp_time >= 0, "regular wave: ramp time must not be negative");
}

} // namespace

double regular_wave_stroke(const RegularWaveSpec &spec)
{
  check(spec);
  const double omega = 2.0 * pi / spec.period;
  const double k = wavenumber(omega, spec.depth, spec.gravity);
  return spec.height / paddle_height_to_stroke(spec.paddle, k, spec.depth, spec.hinge_above_bed);
}

// Second-order correction for regular waves.
//
// Piston: Madsen (1971), in the form quoted in shared/design/fnpt-design-notes §1.3 (which marks it
// unverified; the derivation below reproduces it exactly, and tests/waves/test_paddles.cc checks
// both against each other):
//   X(t) = (S/2) sin(wt) + [H^2/(32 h) (3 cosh kh / sinh^3 kh - 2/m1)] sin(2wt),   m1 = H/S.
//
// Derivation (used to extend it to the flap; written out so it can be checked): the paddle surface
// is x = X(z,t) = f(z) X(t). Its kinematic condition phi_x - X_z phi_z = X_t, Taylor-expanded about
// x = 0, gives at second order, on -h < z < 0,
//   phi2_x = X2_t + X1_z phi1_z - X1 phi1_xx.                                          (a)
// Madsen determines X2 from the depth integral of (a): the second-harmonic volume flux at the
// paddle must equal that of the Stokes bound wave, int u22 dz = (3/16) H^2 w cosh kh / sinh^3 kh
// cos 2wt (u22 of Stokes second-order theory, Dean & Dalrymple 1984 ch. 11), so that a free second harmonic, which in the
// long-wave limit is depth-uniform, carries no flux and is absent. With phi1 the progressive
// first-order mode (evanescent modes neglected, as Madsen does), Laplace's equation gives
//   X1_z phi1_z - X1 phi1_xx = X1_z phi1_z + X1 phi1_zz = d/dz (X1 phi1_z),
// whose depth integral is X1(0,t) w1(0,0,t) for any paddle that vanishes at the bed or stands on it
// (phi1_z = 0 there); with X1 = (S/2) sin wt and w1 = -(H w/2) sin wt its 2w part is (S H w/8) cos 2wt.
// With X2 = A2 f(z) sin 2wt the depth integral of X2_t is 2 w A2 h_e, h_e = int_{-h}^0 f dz, so
//   2 w A2 h_e = (3/16) H^2 w cosh kh / sinh^3 kh - S H w / 8
//   A2 = H^2 / (32 h_e) (3 cosh kh / sinh^3 kh - 2 S/H),
// Madsen's formula for h_e = h (piston), and for the flap hinged at l >= 0 above the bed
// h_e = (h - l)/2 (below the bed, l < 0: h_e = h (h - 2l) / (2 (h - l))).
// Like Madsen's, this is a long-wave (flux) argument: it removes the free second harmonic exactly
// only as kh -> 0 and neglects the first-order evanescent modes that Schaffer (1996) includes
// (which matter where the paddle fits the progressive velocity profile poorly, e.g. a flap in
// shallow water). Like any second-order correction it presumes weak nonlinearity (small H/L and a
// moderate Ursell number H L^2 / h^3).
double second_order_paddle_amplitude(const RegularWaveSpec &spec)
{
  check(spec);
  const double omega = 2.0 * pi / spec.period, h = spec.depth, H = spec.height;
  const double k = wavenumber(omega, h, spec.gravity), kh = k * h;
  const double m1 = paddle_height_to_stroke(spec.paddle, k, h, spec.hinge_above_bed);
  double h_e = h;
  if (spec.paddle == PaddleType::flap)
    {
      const double l = spec.hinge_above_bed;
      h_e = l >= 0 ? 0.5 * (h - l) : h * (h - 2.0 * l) / (2.0 * (h - l));
    }
  const double sinh_kh = std::sinh(kh);
  // cosh kh / sinh^3 kh = coth kh / sinh^2 kh (-> 0 without overflow trouble for large kh)
  const double bound = 3.0 / (std::tanh(kh) * sinh_kh * sinh_kh);
  return H * H / (32.0 * h_e) * (bound - 2.0 / m1);
}

std::unique_ptr<PaddleMotion> make_regular_paddle(const RegularWaveSpec &spec)
{
  check(spec);
  const double omega = 2.0 * pi / spec.period;
  std::vector<HarmonicPaddle::Harmonic> h{{0.5 * regular_wave_stroke(spec), omega, 0.0, 1}};
  if (spec.order == 2)
    {
      // Re{A2 e^{2 i w t}} = |A2| sin(2 w t + phase), phase = atan2(Re A2, -Im A2).
      const std::complex<double> A2 = spec.second_order_theory == SecondOrderTheory::full
                                        ? second_order_paddle_complex_amplitude(spec)
                                        : std::complex<double>(0.0, -second_order_paddle_amplitude(spec));
      h.push_back({std::abs(A2), 2.0 * omega, std::atan2(A2.real(), -A2.imag()), 2});
    }
  return std::make_unique<HarmonicPaddle>(std::move(h), spec.ramp_time);
}

std::unique_ptr<PaddleMotion> make_sinusoidal_paddle(double stroke, double omega, double ramp_time)
{
  require(stroke >= 0 && omega > 0, "sinusoidal paddle: stroke must not be negative, omega positive");
  return std::make_unique<HarmonicPaddle>(
    std::vector<HarmonicPaddle::Harmonic>{{0.5 * stroke, omega, 0.0, 1}}, ramp_time);
}

// ---------------------------------------------------------------------------------------------
// Spectra.

namespace {

void check(const IrregularWaveSpec &s)
{
  require(s.significant_height > 0 && s.peak_period > 0, "irregular wave: Hm0 and Tp must be positive");
  require(s.spectrum != SpectrumType::jonswap || s.gamma > 0, "irregular wave: JONSWAP gamma must be positive");
  require(s.f_min_over_fp >= 0 && s.f_max_over_fp > s.f_min_over_fp,
          "irregular wave: the band needs 0 <= f_min < f_max");
  require(s.components >= 1, "irregular wave: at least one component");
  require(s.depth > 0 && s.gravity > 0, "irregular wave: depth and gravity must be positive");
  require(s.paddle == PaddleType::piston || s.hinge_above_bed < s.depth,
          "irregular wave: the flap hinge must be below the still-water level");
  require(s.ramp_time >= 0, "irregular wave: ramp time must not be negative");
}

/// Pierson-Moskowitz shape in x = f/fp normalised to unit area: 5 x^-5 exp(-5/4 x^-4)
/// (int_0^inf = 1: substitute u = (5/4) x^-4). This is the Bretschneider spectrum
/// S = (5/16) Hs^2 fp^4 f^-5 exp(-5/4 (fp/f)^4) (Bretschneider 1959, the two-parameter form with
/// Tp; seed thesis eq. 5.3 writes the same in omega) divided by Hs^2 / (16 fp).
double pm_shape(double x)
{
  if (x <= 0) return 0.0;
  const double x4 = x * x * x * x;
  return 5.0 / (x4 * x) * std::exp(-1.25 / x4);
}

/// JONSWAP peak enhancement gamma^r, r = exp(-(x-1)^2 / (2 sigma^2)), sigma = 0.07 for x <= 1 and
/// 0.09 above (Hasselmann et al. 1973).
double peak_enhancement(double x, double gamma)
{
  const double sigma = x <= 1.0 ? 0.07 : 0.09;
  const double r = std::exp(-(x - 1.0) * (x - 1.0) / (2.0 * sigma * sigma));
  return std::pow(gamma, r);
}

/// int_0^inf pm_shape(x) gamma^r(x) dx = 1 + int pm_shape (gamma^r - 1) dx: the JONSWAP shape's
/// area, by which it is divided so that int S df = Hm0^2/16 for every gamma. The correction
/// integrand lives within 12 sigma of the peak (gamma^r - 1 < 1e-30 beyond); composite Simpson on
/// each side of x = 1 (sigma, and so the integrand's second derivative, jumps there).
double jonswap_area(double gamma)
{
  thread_local double cached_gamma = std::numeric_limits<double>::quiet_NaN(), cached_area = 1.0;
  if (gamma == cached_gamma) return cached_area;
  auto correction = [gamma](double x) { return pm_shape(x) * (peak_enhancement(x, gamma) - 1.0); };
  auto simpson = [&](double a, double b) {
    const int n = 2000; // even
    const double h = (b - a) / n;
    double s = correction(a) + correction(b);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * correction(a + i * h);
    return s * h / 3.0;
  };
  cached_area = 1.0 + simpson(1.0 - 12 * 0.07, 1.0) + simpson(1.0, 1.0 + 12 * 0.09);
  cached_gamma = gamma;
  return cached_area;
}

} // namespace

double spectral_density(const IrregularWaveSpec &spec, double f)
{
  check(spec);
  if (f <= 0) return 0.0;
  const double fp = 1.0 / spec.peak_period, x = f / fp;
  const double scale = spec.significant_height * spec.significant_height / (16.0 * fp); // m0 / fp
  if (spec.spectrum == SpectrumType::bretschneider) return scale * pm_shape(x);
  return scale * pm_shape(x) * peak_enhancement(x, spec.gamma) / jonswap_area(spec.gamma);
}

WaveComponents irregular_components(const IrregularWaveSpec &spec)
{
  check(spec);
  const double fp = 1.0 / spec.peak_period;
  const double f_lo = spec.f_min_over_fp * fp, f_hi = spec.f_max_over_fp * fp;
  const int n = spec.components;
  const double df = (f_hi - f_lo) / n;
  // Random phases: std::mt19937's output sequence is fixed by the C++ standard, while
  // std::uniform_real_distribution's algorithm is not; mapping each 32-bit draw u to
  // 2 pi (u + 1/2) / 2^32 (uniform on (0, 2 pi)) makes the phases identical on every platform.
  std::mt19937 generator(spec.seed);
  WaveComponents c;
  c.frequency.resize(n);
  c.amplitude.resize(n);
  c.phase.resize(n);
  for (int i = 0; i < n; ++i)
    {
      const double f = f_lo + (i + 0.5) * df;
      c.frequency[i] = f;
      c.amplitude[i] = std::sqrt(2.0 * spectral_density(spec, f) * df); // a_n = sqrt(2 S df)
      c.phase[i] = 2.0 * pi * (static_cast<double>(generator()) + 0.5) / 4294967296.0;
    }
  return c;
}

std::unique_ptr<PaddleMotion> make_irregular_paddle(const IrregularWaveSpec &spec)
{
  const WaveComponents c = irregular_components(spec);
  std::vector<HarmonicPaddle::Harmonic> h;
  h.reserve(c.frequency.size());
  for (std::size_t i = 0; i < c.frequency.size(); ++i)
    {
      const double omega = 2.0 * pi * c.frequency[i];
      const double k = wavenumber(omega, spec.depth, spec.gravity);
      const double m1 = paddle_height_to_stroke(spec.paddle, k, spec.depth, spec.hinge_above_bed);
      // eta_n = a_n cos(w t + phi) at the paddle needs X_n = (a_n / m1) sin(w t + phi): stroke
      // 2 a_n / m1 and the same phase relation as the regular paddle (header).
      h.push_back({c.amplitude[i] / m1, omega, c.phase[i], 1});
    }
  return std::make_unique<HarmonicPaddle>(std::move(h), spec.ramp_time);
}

// ---------------------------------------------------------------------------------------------
// Goring (1978) solitary-wave paddle.
//
// Both profiles are eta/d = E(T) (1 - T^2)-type polynomials in T = tanh(alpha xi / d):
// eta/d = P'(T) (1 - T^2) with P odd, P(T) = p1 T + p3 T^3 + p5 T^5, because d/dxi of
// (d/alpha) P(T(xi)) is P'(T) (1 - T^2). Then int eta dxi = d (d/alpha) [P(T)] and
//   first order: P = e T                                    (eta = H sech^2, alpha = sqrt(3e/4))
//   third order: P = e T - (e^2/4 + 17 e^3/80) T^3 + 101 e^3/400 T^5
// (from int s^2 = T, int s^2 t^2 = T^3/3, int s^4 t^2 = T^3/3 - T^5/5, each times d/alpha, and
// 5/24 - 101/240 = -17/80).

namespace {

/// Start phase: eta/H = sech^2(3.8) = 2.0e-3 at the paddle at t = 0 (the seed thesis' Appendix B
/// code uses the same offset, lambda = 3.8/k).
constexpr double goring_start_phase = 3.8;

struct SolitaryProfile
{
  double e, alpha, p1, p3, p5; // e = H/d; P(T) coefficients

  SolitaryProfile(double height, double depth, SolitaryTheory theory) : e(height / depth)
  {
    if (theory == SolitaryTheory::first_order)
      {
        alpha = std::sqrt(0.75 * e);
        p1 = e, p3 = 0, p5 = 0;
      }
    else
      {
        alpha = std::sqrt(0.75 * e) * (1.0 - 5.0 / 8.0 * e + 71.0 / 128.0 * e * e);
        p1 = e, p3 = -(0.25 * e * e + 17.0 / 80.0 * e * e * e), p5 = 101.0 / 400.0 * e * e * e;
      }
  }
  double P(double T) const { return T * (p1 + T * T * (p3 + T * T * p5)); }
  double dP(double T) const { return p1 + T * T * (3 * p3 + 5 * p5 * T * T); }
  double ddP(double T) const { return T * (6 * p3 + 20 * p5 * T * T); }
  double eta_over_d(double T) const { return dP(T) * (1 - T * T); }                          // E(T)
  double deta_over_d_dT(double T) const { return ddP(T) * (1 - T * T) - 2 * T * dP(T); }   // E'(T)
};

double celerity(double height, double depth, double gravity, SolitaryTheory theory)
{
  const double e = height / depth;
  if (theory == SolitaryTheory::first_order) return std::sqrt(gravity * (depth + height));
  return std::sqrt(gravity * depth * (1.0 + e - e * e / 20.0 - 3.0 * e * e * e / 70.0)); // Grimshaw (1971)
}

class GoringPaddle : public PaddleMotion
{
public:
  GoringPaddle(double height, double depth, double gravity, SolitaryTheory theory)
    : d_(depth), profile_(height, depth, theory), c_(celerity(height, depth, gravity, theory)),
      K_(profile_.alpha / depth), x0_(goring_start_phase / K_), scale_(depth / profile_.alpha),
      P_start_(profile_.P(-std::tanh(goring_start_phase)))
  {}

  // X = (d/alpha) [P(T(xi)) - P(T(-x0))], xi = c t - X - x0, implicit in X. F(X) = X - that has
  // F' = 1 + eta/d >= 1 and changes sign on [0, full stroke]: safeguarded Newton.
  double position(double t) const override
  {
    if (t <= 0) return 0.0;
    double lo = 0.0, hi = scale_ * (profile_.P(1.0) - P_start_);
    double X = scale_ * (profile_.P(std::tanh(K_ * (c_ * t - x0_))) - P_start_); // X = 0 in xi
    X = std::min(std::max(X, lo), hi);
    for (int it = 0; it < 100; ++it)
      {
        const double T = tanh_phase(t, X);
        const double F = X - scale_ * (profile_.P(T) - P_start_);
        if (F > 0) hi = X; else lo = X;
        double next = X - F / (1.0 + profile_.eta_over_d(T));
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi); // Newton left the bracket: bisect
        const double step = std::abs(next - X);
        X = next;
        if (step <= 1e-15 * hi) break;
      }
    return X;
  }
  // dX/dt = c eta / (d + eta) (Goring 1978), at X(t).
  double velocity(double t) const override
  {
    if (t <= 0) return 0.0;
    const double eta = d_ * profile_.eta_over_d(tanh_phase(t, position(t)));
    return c_ * eta / (d_ + eta);
  }
  // d2X/dt2 = c d / (d + eta)^2 deta/dt along the paddle, deta/dt = deta/dxi (c - dX/dt),
  // deta/dxi = d E'(T) dT/dxi = d E'(T) K (1 - T^2).
  double acceleration(double t) const override
  {
    if (t <= 0) return 0.0;
    const double T = tanh_phase(t, position(t));
    const double eta = d_ * profile_.eta_over_d(T);
    const double Xdot = c_ * eta / (d_ + eta);
    const double eta_dot = d_ * profile_.deta_over_d_dT(T) * K_ * (1 - T * T) * (c_ - Xdot);
    return c_ * d_ / ((d_ + eta) * (d_ + eta)) * eta_dot;
  }

private:
  double tanh_phase(double t, double X) const { return std::tanh(K_ * (c_ * t - X - x0_)); }
  double d_;
  SolitaryProfile profile_;
  double c_, K_, x0_, scale_, P_start_;
};

} // namespace

double goring_crest_offset(double height, double depth, SolitaryTheory theory)
{
  require(height > 0 && depth > 0, "Goring paddle: height and depth must be positive");
  return goring_start_phase * depth / SolitaryProfile(height, depth, theory).alpha;
}

double solitary_celerity(double height, double depth, double gravity, SolitaryTheory theory)
{
  require(height > 0 && depth > 0 && gravity > 0, "solitary wave: height, depth and gravity must be positive");
  return celerity(height, depth, gravity, theory);
}

double solitary_elevation(double height, double depth, double xi, SolitaryTheory theory)
{
  require(height > 0 && depth > 0, "solitary wave: height and depth must be positive");
  const SolitaryProfile p(height, depth, theory);
  return depth * p.eta_over_d(std::tanh(p.alpha * xi / depth));
}

std::unique_ptr<PaddleMotion> make_goring_solitary_paddle(double height, double depth, double gravity,
                                                          SolitaryTheory theory)
{
  require(height > 0 && depth > 0 && gravity > 0, "Goring paddle: height, depth and gravity must be positive");
  require(height <= max_solitary_height_over_depth * depth, "Goring paddle: the height must be at most 0.6 x the depth");
  return std::make_unique<GoringPaddle>(height, depth, gravity, theory);
}

} // namespace hyflume::waves
