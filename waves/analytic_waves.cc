// Analytic wave fields. References (cited next to each formula):
//   Dean & Dalrymple (1984), Water Wave Mechanics for Engineers and Scientists: ch. 3-4 (linear
//     progressive and standing waves), ch. 11 (Stokes second-order theory).
//   Seed thesis (shared/seed/thesis-sph-nonlinear-waves.txt): eqs. 4.3-4.4 (solitary wave),
//     5.2 and 5.6-5.9 (linear sloshing), 5.10 (standing wave).
//   Faltinsen (1978), A numerical nonlinear method of sloshing in tanks with two-dimensional flow,
//     J. Ship Res. 22(3); Faltinsen & Timokha (2009), Sloshing, ch. 5 (linear modal theory).
#include "waves/analytic_waves.h"

#include "waves/depth_functions.h"
#include "waves/dispersion.h"
#include "waves/wavemaker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyflume::waves {

using detail::cosh_over_cosh;
using detail::cosh_over_sinh;
using detail::sinh_over_cosh;
using detail::sinh_over_sinh;

namespace {

constexpr double pi = 3.14159265358979323846;

void require(bool ok, const std::string &what)
{
  if (!ok) throw std::invalid_argument(what);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Airy wave (Dean & Dalrymple 1984 ch. 3-4): with a = H/2, th = k x - omega t + phase,
//   phi = (g a / omega) cosh k(z+d)/cosh kd sin th,   eta = -phi_t/g = a cos th,
//   u = a omega cosh k(z+d)/sinh kd cos th,  w = a omega sinh k(z+d)/sinh kd sin th,
//   p = -rho g z + rho g a cosh k(z+d)/cosh kd cos th   (linearised Bernoulli, p = -rho (phi_t + g z)),
// omega^2 = g k tanh kd.

AiryWave::AiryWave(double height, double period, double depth, double phase, double gravity,
                   double density)
  : H_(height), T_(period), d_(depth), phase_(phase), g_(gravity), rho_(density)
{
  require(height > 0 && period > 0 && depth > 0 && gravity > 0 && density > 0,
          "AiryWave: height, period, depth, gravity and density must be positive");
  omega_ = 2.0 * pi / period;
  k_ = waves::wavenumber(omega_, depth, gravity);
}

double AiryWave::elevation(double x, double t) const
{
  return 0.5 * H_ * std::cos(k_ * x - omega_ * t + phase_);
}

double AiryWave::potential(double x, double z, double t) const
{
  // (g a / omega) cosh k(z+d)/cosh kd = (a omega / k) cosh k(z+d)/sinh kd by the dispersion relation.
  return 0.5 * H_ * omega_ / k_ * cosh_over_sinh(k_, z, d_) * std::sin(k_ * x - omega_ * t + phase_);
}

FieldSample AiryWave::sample(double x, double z, double t) const
{
  const double a = 0.5 * H_, th = k_ * x - omega_ * t + phase_;
  const double c = std::cos(th), s = std::sin(th);
  FieldSample f;
  f.eta = a * c;
  const double ze = std::min(z, f.eta); // above the surface: the surface values
  const double ch = cosh_over_sinh(k_, ze, d_), sh = sinh_over_sinh(k_, ze, d_);
  f.u = a * omega_ * ch * c;
  f.w = a * omega_ * sh * s;
  f.ut = a * omega_ * omega_ * ch * s;
  f.wt = -a * omega_ * omega_ * sh * c;
  f.p = z > f.eta ? 0.0 : rho_ * g_ * (a * cosh_over_cosh(k_, z, d_) * c - z);
  return f;
}

// ---------------------------------------------------------------------------------------------
// Stokes second order (Dean & Dalrymple 1984 ch. 11), th = k x - omega t, a = H/2, depth h:
//   eta = a cos th + (k H^2/16) cosh kh (2 + cosh 2kh)/sinh^3 kh cos 2th,
//   phi = (g H/(2 omega)) cosh k(h+z)/cosh kh sin th + (3 H^2 omega/32) cosh 2k(h+z)/sinh^4 kh sin 2th,
//   u = a omega cosh k(h+z)/sinh kh cos th + (3 H^2 omega k/16) cosh 2k(h+z)/sinh^4 kh cos 2th,
//   w = a omega sinh k(h+z)/sinh kh sin th + (3 H^2 omega k/16) sinh 2k(h+z)/sinh^4 kh sin 2th,
//   p = -rho g z + rho g a cosh k(h+z)/cosh kh cos th
//       + (3/8) rho g k H^2 / sinh 2kh [cosh 2k(h+z)/sinh^2 kh - 1/3] cos 2th
//       - (1/8) rho g k H^2 / sinh 2kh [cosh 2k(h+z) - 1],
// the last from Bernoulli, p = -rho (phi_t + |grad phi|^2/2 + g z) + rho C with the constant
// C = g k H^2 / (8 sinh 2kh) that makes p = 0 on z = eta to second order (the mean bed pressure is
// then rho g h). omega from the linear dispersion relation (no second-order frequency correction).
// All depth factors are evaluated with e^{kh} factored out (depth_functions.h), e.g.
//   cosh 2k(h+z)/sinh^4 kh = 8 e^{2k(z-h)} (1 + e^{-4k(h+z)}) / (1 - e^{-2kh})^4.

StokesSecondOrderWave::StokesSecondOrderWave(double height, double period, double depth,
                                             double gravity, double density)
  : H_(height), T_(period), d_(depth), g_(gravity), rho_(density)
{
  require(height > 0 && period > 0 && depth > 0 && gravity > 0 && density > 0,
          "StokesSecondOrderWave: height, period, depth, gravity and density must be positive");
  omega_ = 2.0 * pi / period;
  k_ = waves::wavenumber(omega_, depth, gravity);
}

namespace {

/// Second-order amplitude coefficient cosh kh (2 + cosh 2kh) / sinh^3 kh = coth kh (2 + 3/sinh^2 kh).
double stokes_eta2_factor(double kh)
{
  const double sh = std::sinh(kh);
  return (2.0 + 3.0 / (sh * sh)) / std::tanh(kh);
}

} // namespace

double StokesSecondOrderWave::elevation(double x, double t) const
{
  const double th = k_ * x - omega_ * t;
  return 0.5 * H_ * std::cos(th)
         + k_ * H_ * H_ / 16.0 * stokes_eta2_factor(k_ * d_) * std::cos(2.0 * th);
}

double StokesSecondOrderWave::potential(double x, double z, double t) const
{
  const double k = k_, h = d_, th = k * x - omega_ * t;
  // cosh 2k(h+z)/sinh^4 kh written with exponentials as in sample(): no overflow for large kh.
  const double e2 = std::exp(-2.0 * k * h), m2 = -std::expm1(-2.0 * k * h);
  const double c2s4 = 8.0 * std::exp(2.0 * k * z) * e2 * (1.0 + std::exp(-4.0 * k * (h + z))) / (m2 * m2 * m2 * m2);
  return 0.5 * H_ * omega_ / k * cosh_over_sinh(k, z, h) * std::sin(th) +
         3.0 * H_ * H_ * omega_ / 32.0 * c2s4 * std::sin(2.0 * th);
}

FieldSample StokesSecondOrderWave::sample(double x, double z, double t) const
{
  const double a = 0.5 * H_, k = k_, h = d_, w = omega_;
  const double th = k * x - w * t;
  const double c1 = std::cos(th), s1 = std::sin(th), c2 = std::cos(2.0 * th), s2 = std::sin(2.0 * th);
  FieldSample f;
  f.eta = a * c1 + k * H_ * H_ / 16.0 * stokes_eta2_factor(k * h) * c2;

  const double e2 = std::exp(-2.0 * k * h), m2 = -std::expm1(-2.0 * k * h); // e^{-2kh}, 1 - e^{-2kh}
  const double m4 = -std::expm1(-4.0 * k * h);                              // 1 - e^{-4kh}
  // cosh 2k(h+z) / sinh^4 kh and sinh 2k(h+z) / sinh^4 kh
  auto cosh2_over_sinh4 = [&](double zz) {
    return 8.0 * std::exp(2.0 * k * zz) * e2 * (1.0 + std::exp(-4.0 * k * (h + zz))) / (m2 * m2 * m2 * m2);
  };
  auto sinh2_over_sinh4 = [&](double zz) {
    return 8.0 * std::exp(2.0 * k * zz) * e2 * -std::expm1(-4.0 * k * (h + zz)) / (m2 * m2 * m2 * m2);
  };

  const double ze = std::min(z, f.eta);
  const double U1 = a * w * cosh_over_sinh(k, ze, h), W1 = a * w * sinh_over_sinh(k, ze, h);
  const double U2 = 3.0 * H_ * H_ * w * k / 16.0 * cosh2_over_sinh4(ze);
  const double W2 = 3.0 * H_ * H_ * w * k / 16.0 * sinh2_over_sinh4(ze);
  f.u = U1 * c1 + U2 * c2;
  f.w = W1 * s1 + W2 * s2;
  f.ut = w * (U1 * s1 + 2.0 * U2 * s2);   // d/dt cos(n th) = n omega sin(n th)
  f.wt = -w * (W1 * c1 + 2.0 * W2 * c2);

  if (z > f.eta)
    f.p = 0.0;
  else
    {
      const double inv_sinh2kh = 2.0 * std::exp(-2.0 * k * h) / m4; // 1 / sinh 2kh
      // cosh 2k(h+z) / (sinh 2kh sinh^2 kh) = 4 e^{2k(z-h)} (1 + e^{-4k(h+z)}) / ((1 - e^{-4kh})(1 - e^{-2kh})^2)
      const double osc = 4.0 * std::exp(2.0 * k * z) * e2 * (1.0 + std::exp(-4.0 * k * (h + z))) / (m4 * m2 * m2);
      // (cosh 2k(h+z) - 1) / sinh 2kh = 2 sinh^2 k(h+z) / sinh 2kh = [sinh k(h+z)/sinh kh][sinh k(h+z)/cosh kh]
      const double mean = sinh_over_sinh(k, z, h) * sinh_over_cosh(k, z, h);
      f.p = rho_ * g_ * (-z + a * cosh_over_cosh(k, z, h) * c1
                         + 3.0 / 8.0 * k * H_ * H_ * (osc - inv_sinh2kh / 3.0) * c2
                         - k * H_ * H_ / 8.0 * mean);
    }
  return f;
}

// ---------------------------------------------------------------------------------------------
// Solitary wave, first order (Boussinesq): seed thesis eq. 4.3,
//   eta = H sech^2(K (x - x0 - c t)),  K = sqrt(3H / (4 d^3)),  c = sqrt(g (d + H)),
// with the depth-uniform horizontal velocity u = c eta / (d + eta) (mass flux (d + eta) u = c eta,
// which makes the continuity equation eta_t + ((d + eta) u)_x = 0 exact for the translating
// profile; for eta << d it is the thesis' eq. 4.4, u = eta sqrt(g/d)), and the vertical velocity
// that continuity then requires, w = -(z + d) u_x (zero at the bed; on z = eta it satisfies the
// kinematic condition exactly). The pressure integrates the vertical momentum equation of this
// velocity field from the surface, rho Dw/Dt = -p_z - rho g, p(eta) = 0:
//   Dw/Dt = (z + d) Q,  Q = (c - u) u_xx + u_x^2     (u_t = -c u_x for the translating wave),
//   p = rho g (eta - z) + rho Q ((eta + d)^2 - (z + d)^2) / 2,
// hydrostatic plus the long-wave non-hydrostatic correction (under the crest it lowers the bed
// pressure by 3/4 rho g H^2/d). All derivatives are analytic: with s = sech^2 xi, tau = tanh xi,
//   eta_x = -2 H K s tau,  eta_xx = 2 H K^2 s (2 - 3 s).

SolitaryWave::SolitaryWave(double height, double depth, double x0, double gravity, double density)
  : H_(height), d_(depth), x0_(x0), g_(gravity), rho_(density)
{
  require(height > 0 && depth > 0 && gravity > 0 && density > 0,
          "SolitaryWave: height, depth, gravity and density must be positive");
  require(height <= max_solitary_height_over_depth * depth, "SolitaryWave: the height must be at most 0.6 x the depth");
  K_ = std::sqrt(3.0 * height / (4.0 * depth * depth * depth));
  c_ = std::sqrt(gravity * (depth + height));
}

namespace {

/// sech^2(xi) = 4 e^{-2|xi|} / (1 + e^{-2|xi|})^2 (no overflow in cosh for large |xi|).
double sech2(double xi)
{
  const double e = std::exp(-2.0 * std::abs(xi));
  return 4.0 * e / ((1.0 + e) * (1.0 + e));
}

} // namespace

double SolitaryWave::elevation(double x, double t) const
{
  return H_ * sech2(K_ * (x - x0_ - c_ * t));
}

FieldSample SolitaryWave::sample(double x, double z, double t) const
{
  const double xi = K_ * (x - x0_ - c_ * t);
  const double s = sech2(xi), tau = std::tanh(xi);
  const double eta = H_ * s, eta_x = -2.0 * H_ * K_ * s * tau, eta_xx = 2.0 * H_ * K_ * K_ * s * (2.0 - 3.0 * s);
  const double D = d_ + eta;
  const double u = c_ * eta / D;
  const double u_x = c_ * d_ * eta_x / (D * D);
  const double u_xx = c_ * d_ * (eta_xx / (D * D) - 2.0 * eta_x * eta_x / (D * D * D));
  FieldSample f;
  f.eta = eta;
  const double ze = std::min(z, eta);
  f.u = u;
  f.w = -(ze + d_) * u_x;
  f.ut = -c_ * u_x;          // u = u(x - c t)
  f.wt = c_ * (ze + d_) * u_xx;
  if (z > eta)
    f.p = 0.0;
  else
    {
      const double Q = (c_ - u) * u_xx + u_x * u_x;
      f.p = rho_ * g_ * (eta - z) + rho_ * Q * 0.5 * (D * D - (z + d_) * (z + d_));
    }
  return f;
}

// ---------------------------------------------------------------------------------------------
// Linear standing wave of mode n in a closed tank (Dean & Dalrymple 1984 ch. 4; seed thesis eq.
// 5.10 up to the time origin): k = n pi / L, omega^2 = g k tanh kd (seed thesis eq. 5.2),
//   phi = -(A g / omega) cosh k(z+d)/cosh kd cos kx sin(omega t),  eta = -phi_t/g = A cos kx cos(omega t),
//   u = A omega cosh k(z+d)/sinh kd sin kx sin(omega t),  w = -A omega sinh k(z+d)/sinh kd cos kx sin(omega t),
//   p = -rho g z + rho g A cosh k(z+d)/cosh kd cos kx cos(omega t).

LinearStandingWave::LinearStandingWave(double amplitude, int mode, double length, double depth,
                                       double gravity, double density)
  : A_(amplitude), L_(length), d_(depth), g_(gravity), rho_(density)
{
  require(mode >= 1, "LinearStandingWave: mode must be 1 or more");
  require(length > 0 && depth > 0 && gravity > 0 && density > 0,
          "LinearStandingWave: length, depth, gravity and density must be positive");
  k_ = mode * pi / length;
  omega_ = angular_frequency(k_, depth, gravity);
}

double LinearStandingWave::elevation(double x, double t) const
{
  return A_ * std::cos(k_ * x) * std::cos(omega_ * t);
}

FieldSample LinearStandingWave::sample(double x, double z, double t) const
{
  const double cx = std::cos(k_ * x), sx = std::sin(k_ * x);
  const double ct = std::cos(omega_ * t), st = std::sin(omega_ * t);
  FieldSample f;
  f.eta = A_ * cx * ct;
  const double ze = std::min(z, f.eta);
  const double ch = cosh_over_sinh(k_, ze, d_), sh = sinh_over_sinh(k_, ze, d_);
  f.u = A_ * omega_ * ch * sx * st;
  f.w = -A_ * omega_ * sh * cx * st;
  f.ut = A_ * omega_ * omega_ * ch * sx * ct;
  f.wt = -A_ * omega_ * omega_ * sh * cx * ct;
  f.p = z > f.eta ? 0.0 : rho_ * g_ * (A_ * cosh_over_cosh(k_, z, d_) * cx * ct - z);
  return f;
}

// ---------------------------------------------------------------------------------------------
// Linear sloshing under horizontal excitation (Faltinsen 1978; Faltinsen & Timokha 2009 ch. 5;
// seed thesis eqs. 5.6-5.9). In the tank frame, x from the left wall, x_c = x - L/2, the velocity
// potential of the flow relative to the tank satisfies Laplace's equation, phi_x = 0 on the walls,
// phi_z = 0 on the bed and, linearised on z = 0 with the inertial force of the accelerating frame,
//   phi_t + g eta + X'' x_c = 0,   eta_t = phi_z.
// With the wall modes (seed thesis eq. 5.6, origin moved to the left wall)
//   phi = sum B_n(t) cos(k_n x) cosh k_n(z+d)/cosh k_n d,  eta = sum eta_n(t) cos(k_n x),
// k_n = n pi / L, omega_n^2 = g k_n tanh k_n d, and x_c = sum c_n cos(k_n x),
// c_n = 2((-1)^n - 1)/(L k_n^2) (-4/(L k_n^2) for odd n, 0 for even n), each mode obeys
//   B_n' = -g eta_n - c_n X'',   eta_n' = (omega_n^2/g) B_n,
//   eta_n'' + omega_n^2 eta_n = -(omega_n^2/g) c_n X''.
// Water at rest before t = 0 (Duhamel's integral from t = 0-, which contains the impulsive start):
//   B_n(t) = -c_n X'(t) + c_n omega_n int_0^t X'(tau) sin omega_n (t - tau) dtau,
// so B_n(0+) = -c_n X'(0): the impulsive flow, whose absolute potential phi + X' x_c vanishes on
// the free surface. (The seed thesis' eq. 5.9, as extracted to text, reads
// B_n = -c_n omega_n int_0^t X' sin omega_n (t - tau) dtau, which is -(B_n + c_n X'(t)) of the form
// here: the same elevation up to the sign convention of x (or of a), but a different split of the
// potential, whose x-derivative is neither the relative nor the absolute velocity away from the
// surface. The form here is checked against the free-surface, wall, bed and Euler equations and a
// direct integration of the modal equations in tests/waves/test_sloshing.cc.)
// For X = a sin(omega t): with delta = omega_n - omega, sigma = (omega_n + omega)/2 the closed forms
//   B_n   = c_n a omega (omega^2 cos wt - omega_n^2 cos w_n t) / (omega_n^2 - omega^2)
//         = c_n a omega [-cos w_n t + omega^2 t sin(sigma t) sinc(delta t/2) / (omega_n + omega)],
//   eta_n = (c_n a omega omega_n^2 / g) (omega sin wt - omega_n sin w_n t) / (omega_n^2 - omega^2)
//         = -(c_n a omega omega_n^2 / g) [sin w_n t + omega t cos(sigma t) sinc(delta t/2)] / (omega_n + omega)
// (cos/sin sum-to-product identities) hold exactly at every omega; at resonance (delta = 0)
// eta_n = -(c_n a omega_n^2/(2g)) (sin wt + wt cos wt) grows linearly in time.
// Pressure: p = -rho (phi_t + g z + X'' x_c), with x_c exact (the modal sum converges to it only
// slowly); velocities u = phi_x, w = phi_z relative to the tank.

LinearSloshingTank::LinearSloshingTank(double amplitude, double omega, double length, double depth,
                                       int modes, double gravity, double density)
  : a_(amplitude), omega_(omega), L_(length), d_(depth), g_(gravity), rho_(density), modes_(modes)
{
  require(omega > 0 && length > 0 && depth > 0 && gravity > 0 && density > 0,
          "LinearSloshingTank: omega, length, depth, gravity and density must be positive");
  require(modes >= 1, "LinearSloshingTank: at least one mode");
}

double LinearSloshingTank::natural_frequency(int n) const
{
  require(n >= 1, "LinearSloshingTank::natural_frequency: n must be 1 or more");
  return angular_frequency(n * pi / L_, d_, g_); // seed thesis eq. 5.2
}

double LinearSloshingTank::tank_displacement(double t) const { return t > 0 ? a_ * std::sin(omega_ * t) : 0.0; }
double LinearSloshingTank::tank_velocity(double t) const { return t > 0 ? a_ * omega_ * std::cos(omega_ * t) : 0.0; }
double LinearSloshingTank::tank_acceleration(double t) const
{
  return t > 0 ? -a_ * omega_ * omega_ * std::sin(omega_ * t) : 0.0;
}

LinearSloshingTank::ModeState LinearSloshingTank::mode_state(int n, double t) const
{
  if (t <= 0) return {0.0, 0.0, 0.0};
  const double kn = n * pi / L_, wn = natural_frequency(n), w = omega_;
  const double cn = -4.0 / (L_ * kn * kn); // odd n
  const double delta = wn - w, sigma = 0.5 * (wn + w);
  const double sc = detail::sinc(0.5 * delta * t);
  const double D = -(std::sin(wn * t) + w * t * std::cos(sigma * t) * sc) / (wn + w);
  const double E = -std::cos(wn * t) + w * w * t * std::sin(sigma * t) * sc / (wn + w);
  ModeState m;
  m.eta = cn * a_ * w * wn * wn / g_ * D;
  m.B = cn * a_ * w * E;
  m.B_t = -g_ * m.eta - cn * tank_acceleration(t); // dynamic free-surface condition of the mode
  return m;
}

double LinearSloshingTank::elevation(double x, double t) const
{
  double eta = 0;
  for (int j = 0; j < modes_; ++j)
    {
      const int n = 2 * j + 1;
      eta += mode_state(n, t).eta * std::cos(n * pi / L_ * x);
    }
  return eta;
}

FieldSample LinearSloshingTank::sample(double x, double z, double t) const
{
  std::vector<ModeState> state(modes_);
  FieldSample f;
  for (int j = 0; j < modes_; ++j)
    {
      const int n = 2 * j + 1;
      state[j] = mode_state(n, t);
      f.eta += state[j].eta * std::cos(n * pi / L_ * x);
    }
  const double ze = std::min(z, f.eta);
  double phi_t = 0;
  for (int j = 0; j < modes_; ++j)
    {
      const int n = 2 * j + 1;
      const double kn = n * pi / L_, cx = std::cos(kn * x), sx = std::sin(kn * x);
      const double ch = cosh_over_cosh(kn, ze, d_), sh = sinh_over_cosh(kn, ze, d_);
      f.u += -state[j].B * kn * sx * ch;
      f.w += state[j].B * kn * cx * sh;
      f.ut += -state[j].B_t * kn * sx * ch;
      f.wt += state[j].B_t * kn * cx * sh;
      phi_t += state[j].B_t * cx * cosh_over_cosh(kn, z, d_);
    }
  f.p = z > f.eta ? 0.0 : -rho_ * (phi_t + g_ * z + tank_acceleration(t) * (x - 0.5 * L_));
  return f;
}

} // namespace hyflume::waves
