// Wavemaker theory shared by the SPH and FNPT wavemakers: linear transfer functions, second-order
// generation, paddle motions. (Interface contract; implementation in wavemaker.cc.)
//
// Phase convention used throughout: a paddle moving as X(t) = (S/2) sin(omega t) generates, far
// from the paddle, the progressive wave eta = (H/2) cos(k x - omega t), i.e. AiryWave(H, T, d) with
// phase 0 (the progressive mode is in phase with the paddle velocity; Dean & Dalrymple 1984 §6.2).
#pragma once

#include <complex>
#include <memory>
#include <vector>

namespace hyflume::waves {

/// Linear piston transfer function H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)
/// (seed thesis eq. 3.53; Dean & Dalrymple 1984). S is the full stroke.
double piston_height_to_stroke(double k, double depth);

/// Linear transfer function of a flap hinged at height `hinge_above_bed` above the bed
/// (0: bottom-hinged), H/S with S the full stroke at the still-water level (Biesel & Suquet 1951;
/// Dean & Dalrymple 1984, general hinge elevation).
/// Accepts 0 <= hinge_above_bed <= depth (at the still-water level H/S = 0) and also a hinge below
/// the bed (hinge_above_bed < 0, a flap in a pit), whose limit hinge_above_bed -> -inf is the piston.
double flap_height_to_stroke(double k, double depth, double hinge_above_bed);

/// Smooth start of a paddle signal: 0 at t <= 0, 1 at t >= duration, half-cosine in between.
/// (R(t) = (1 - cos(pi t / duration)) / 2, seed thesis eq. 5.5.) duration = 0: a step at t = 0.
double ramp(double t, double duration);

/// The highest solitary wave, H/d, that the first- and third-order theories of the Goring paddle
/// and of SolitaryWave are used for: both are weakly nonlinear expansions in H/d (the highest
/// solitary wave of the Euler equations is H/d = 0.83, Longuet-Higgins & Fenton 1974). Far above
/// it the third-order paddle's stroke even falls again with H (H/d = 1.4 to 4 gave strokes that
/// H/d = 0.8 exceeded).
constexpr double max_solitary_height_over_depth = 0.6;

/// Derivative of order 0, 1 or 2 of ramp(t, duration) with respect to t (the second derivative
/// jumps at t = 0 and t = duration, as the half-cosine ramp's does).
double ramp_derivative(double t, double duration, int order);

/// A paddle motion X(t): horizontal displacement of the paddle at the still-water level from its
/// rest position (piston: the whole paddle; flap: X = (z_swl - z_hinge) tan(theta)).
/// All motions made here are at rest (X = 0, dX/dt = 0) for t <= 0.
class PaddleMotion
{
public:
  virtual ~PaddleMotion() = default;
  virtual double position(double t) const = 0;     // [m]
  virtual double velocity(double t) const = 0;     // [m/s]
  virtual double acceleration(double t) const = 0; // [m/s^2]
};

enum class PaddleType { piston, flap };

/// Which second-order correction order 2 adds (see second_order_paddle_complex_amplitude and
/// second_order_paddle_amplitude).
enum class SecondOrderTheory
{
  full,     // Schaffer (1996) superharmonic, with the evanescent modes of both orders (default)
  long_wave // Madsen (1971) depth-integrated (flux) correction, exact only as kh -> 0
};

/// H/S of either paddle type (piston_height_to_stroke or flap_height_to_stroke).
double paddle_height_to_stroke(PaddleType paddle, double k, double depth, double hinge_above_bed = 0);

struct RegularWaveSpec
{
  double height = 0.1;        // target wave height H [m]
  double period = 2.0;        // T [s]
  double depth = 1.0;         // still-water depth at the paddle [m]
  PaddleType paddle = PaddleType::piston;
  double hinge_above_bed = 0; // flap only
  int order = 1;              // 1: linear; 2: with the second-order correction that cancels the
                              // spurious free second harmonic, by `second_order_theory`
  SecondOrderTheory second_order_theory = SecondOrderTheory::full;
  double ramp_time = 0;       // [s], 0: no ramp
  double gravity = 9.81;
};

/// First-order full stroke S = H / (H/S)(k) at the still-water level for the spec [m].
double regular_wave_stroke(const RegularWaveSpec &spec);

/// Amplitude A2 [m] of the second-harmonic paddle displacement A2 sin(2 omega t) that order 2 adds
/// to X = (S/2) sin(omega t) (independent of spec.order):
///   A2 = H^2 / (32 h_e) * (3 cosh kh / sinh^3 kh - 2 / m1),   m1 = H/S,
/// Madsen (1971) for the piston (h_e = h); for a flap the same depth-integrated derivation gives
/// h_e = int f(z) dz over the depth with f the paddle's shape (f = 1 at the still-water level):
/// h_e = (h - l)/2 for a hinge at l >= 0 above the bed. Long-wave theory: see wavemaker.cc.
double second_order_paddle_amplitude(const RegularWaveSpec &spec);

/// Full second-order theory (Schaffer 1996, superharmonic self-interaction of a regular wave;
/// derivation in second_order_wavemaker.cc): the complex amplitude A2 [m] of the second-harmonic
/// paddle displacement X2 = Re{A2 e^{2 i omega t}} that, added to X = (S/2) sin(omega t), leaves no
/// free progressive second harmonic. Piston and flap (any hinge height). The evanescent series of
/// both orders are summed to M = `evanescent_modes` and 2M modes and Richardson-extrapolated
/// (the truncation error falls like 1/M); M = 200 is converged to about 1e-5 relative.
/// In the long-wave limit kh -> 0 it tends to Madsen's -i second_order_paddle_amplitude(spec).
std::complex<double> second_order_paddle_complex_amplitude(const RegularWaveSpec &spec, int evanescent_modes = 200);

/// H/S of the first-order modal solution used by the full theory (progressive amplitude of the
/// eigenfunction expansion): equals paddle_height_to_stroke, a check of that machinery.
double first_order_modal_height_to_stroke(const RegularWaveSpec &spec, int evanescent_modes = 200);

/// Regular waves from a target height and period through the transfer function.
/// X(t) = R(t) (S/2) sin(omega t) [+ R(t)^2 Re{A2 e^{2 i omega t}} for order 2], R = ramp, with A2
/// from spec.second_order_theory (long_wave: A2 = -i second_order_paddle_amplitude).
std::unique_ptr<PaddleMotion> make_regular_paddle(const RegularWaveSpec &spec);

/// A paddle driven with a given stroke and frequency, X = (S/2) sin(omega t) with the ramp
/// (the seed's flume: stroke 0.2 m, omega = 3.13 rad/s).
std::unique_ptr<PaddleMotion> make_sinusoidal_paddle(double stroke, double omega, double ramp_time);

enum class SpectrumType { jonswap, bretschneider };

struct IrregularWaveSpec
{
  SpectrumType spectrum = SpectrumType::jonswap;
  double significant_height = 0.1; // Hm0 [m]
  double peak_period = 2.0;        // Tp [s]
  double gamma = 3.3;              // JONSWAP peak enhancement
  double f_min_over_fp = 0.5, f_max_over_fp = 3.0; // frequency band / peak frequency
  int components = 256;            // equally spaced frequencies in the band
  unsigned seed = 1;               // random phases (reproducible)
  double depth = 1.0;
  PaddleType paddle = PaddleType::piston;
  double hinge_above_bed = 0;
  double ramp_time = 0;
  double gravity = 9.81;
};

/// One-sided variance density S(f) [m^2 s] of the spectrum, normalised so that
/// int S df = Hm0^2 / 16.
/// (Integral over 0 < f < inf; the band [f_min, f_max] of irregular_components holds slightly
/// less, e.g. 99.0 % of it for JONSWAP gamma = 3.3 and the default band.)
double spectral_density(const IrregularWaveSpec &spec, double f);

/// The linear components of an irregular sea: elevation eta(t) = sum a_n cos(2 pi f_n t + phi_n)
/// at the paddle, with a_n = sqrt(2 S(f_n) df) and seeded uniform phases.
/// f_n = f_min + (n + 1/2) df, df = (f_max - f_min) / components (midpoints of the band);
/// phi_n = 2 pi (u_n + 1/2) / 2^32 with u_n the n-th output of std::mt19937(seed), one per
/// component in order of increasing frequency (the same phases on every platform).
struct WaveComponents
{
  std::vector<double> frequency, amplitude, phase; // [Hz], [m], [rad]
};
WaveComponents irregular_components(const IrregularWaveSpec &spec);

/// Paddle motion that generates the irregular sea (each component through the transfer function):
/// X(t) = R(t) sum (a_n / m1(k_n)) sin(2 pi f_n t + phi_n), m1 = H/S of the paddle.
std::unique_ptr<PaddleMotion> make_irregular_paddle(const IrregularWaveSpec &spec);

/// Surface profile of the solitary wave that the Goring paddle follows.
enum class SolitaryTheory
{
  first_order, // Boussinesq/KdV: eta = H sech^2(K xi), K = sqrt(3H/(4 d^3)), c = sqrt(g (d + H))
               // (Goring 1978; seed thesis eqs. 4.5-4.6)
  third_order  // Grimshaw (1971) / Fenton (1972): eta/d = e s^2 - 3/4 e^2 s^2 t^2
               // + e^3 (5/8 s^2 t^2 - 101/80 s^4 t^2), s = sech(alpha xi/d), t = tanh(alpha xi/d),
               // alpha = sqrt(3e/4) (1 - 5/8 e + 71/128 e^2), c^2 = g d (1 + e - e^2/20 - 3 e^3/70),
               // e = H/d
};

/// Goring's (1978) solitary-wave paddle: the paddle moves with the depth-averaged velocity of the
/// target wave, dX/dt = c eta(xi) / (d + eta(xi)), xi = c t - X - x0 (exact for any wave of
/// permanent form, by mass conservation), for the profile of `theory`. With d dX = eta dxi the ODE
/// integrates to X = (1/d) int_{-x0}^{xi} eta dxi', closed-form for both profiles and solved for X
/// by safeguarded Newton at every t (seed thesis eqs. 4.5-4.6 for the first-order profile). The
/// motion starts at t = 0 at rest where eta/H ~ 2e-3 and the full stroke is
/// (1/d) int eta dxi (first order: sqrt(16 H d / 3)).
/// Here x0 = goring_crest_offset(H, d, theory) = 3.8 d / alpha (eta/H ~ sech^2(3.8) = 2.0e-3 at
/// t = 0; alpha d^-1 = K at first order): the first-order target wave is SolitaryWave(H, d, -x0, g).
std::unique_ptr<PaddleMotion> make_goring_solitary_paddle(double height, double depth, double gravity = 9.81,
                                                          SolitaryTheory theory = SolitaryTheory::first_order);

/// Distance x0 [m] by which the Goring target crest starts behind the paddle.
double goring_crest_offset(double height, double depth, SolitaryTheory theory = SolitaryTheory::first_order);

/// Celerity c [m/s] of the solitary wave of `theory` (first order sqrt(g (d + H)); third order
/// Grimshaw 1971).
double solitary_celerity(double height, double depth, double gravity, SolitaryTheory theory);

/// Surface elevation eta [m] of the solitary wave of `theory` at distance xi [m] from its crest.
double solitary_elevation(double height, double depth, double xi, SolitaryTheory theory);

} // namespace hyflume::waves
