// Full second-order wavemaker theory for regular waves (the superharmonic self-interaction of
// Schaffer 1996, Ocean Eng. 23(1), 47-88, derived here in its modal form and evaluated with the
// evanescent modes of both orders; docs/waves.md).
//
// Set-up (x >= 0 the fluid, -h < z < 0, u = z + h the height above the bed): the paddle surface
// is x = f(u) X(t), with f = 1 for the piston and f = (u - l)/(h - l) above a flap hinge at height
// l (f = 0 below a hinge above the bed). Complex amplitudes: X1 = Re{a1 e^{i w t}},
// a1 = -i S/2 (X1 = (S/2) sin wt), phi1 = Re{Phi e^{i w t}}, X2 = Re{A2 e^{2 i w t}}.
//
// First order. Phi = sum_j c_j F_j(u) e^{-i k_j x}, F_j = cosh(k_j u), with k_0 the progressive
// root of w^2 = g k tanh kh and k_j = -i kappa_j (j >= 1) the evanescent ones
// (kappa tan(kappa h) = -w^2/g, so cosh(k_j u) = cos(kappa_j u) and e^{-i k_j x} = e^{-kappa_j x}).
// The paddle condition Phi_x = i w a1 f, projected on the orthogonal F_n, gives
//   c_n = -w a1 P_n / (k_n N_n),   P_n = int f F_n du,   N_n = int F_n^2 du.                 (1)
//
// Second order, superharmonic part (e^{2 i w t}). The combined free-surface condition at z = 0,
//   phi2_tt + g phi2_z = -d/dt |grad phi1|^2 + (1/g) phi1_t d/dz (phi1_tt + g phi1_z),
// has, for the pair of modes (j, l), the forcing q_jl e^{-i (k_j + k_l) x} with (C = cosh k h,
// S = sinh k h)
//   q_jl = -i w c_j c_l k_j k_l (S_j S_l - C_j C_l) + (i w / 2g) c_j C_j c_l (g k_l^2 C_l - w^2 k_l S_l),
// summed over all ordered pairs. Its bound (particular) response is
//   Phi2b = sum_jl B_jl cosh(K_jl u) e^{-i K_jl x},  K_jl = k_j + k_l,
//   B_jl = q_jl / (g K_jl sinh K_jl h - 4 w^2 cosh K_jl h).                                   (2)
// (j = l = 0 is the Stokes bound harmonic; the others are its local, evanescent corrections.)
// The free second-order modes are D_n G_n(u) e^{-i K_n x}, G_n = cosh(K_n u), (2w)^2 = g K tanh K h.
// The paddle condition, Taylor-expanded about x = 0 (see wavemaker.cc, eq. (a)),
//   Phi2_x = 2 i w A2 f + (a1/2) (f' Phi_z - f Phi_xx)   on x = 0,
// projected on G_0, gives the progressive free amplitude D_0. Choosing A2 so that D_0 = 0,
//   A2 = [ sum_jl (-i K_jl) B_jl int cosh(K_jl u) G_0 du
//          - (a1/2) sum_j c_j (k_j int f' sinh(k_j u) G_0 du + k_j^2 int f cosh(k_j u) G_0 du) ]
//        / (2 i w int f G_0 du).                                                             (3)
// The integrals are closed-form (cosh/sinh products times polynomials of degree <= 1).
// The evanescent series are truncated at M and 2M modes and extrapolated to M -> inf;
// tests/waves/test_paddles.cc checks convergence, the long-wave limit (Madsen 1971), the deep-hinge
// flap against the piston and the far-field first-order height of (1). cases/fnpt_second_order
// checks it against the fully nonlinear FNPT tank (docs/validation/fnpt_second_order).
#include "waves/wavemaker.h"

#include "waves/dispersion.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace hyflume::waves {

namespace {

using cplx = std::complex<double>;
constexpr double pi = 3.14159265358979323846;

/// kappa in ((n - 1/2) pi/h, n pi/h) with kappa tan(kappa h) = -nu (nu = w^2/g > 0): bisection on
/// g(kappa) = kappa sin(kappa h) + nu cos(kappa h), which changes sign once in the bracket.
double evanescent_root(int n, double nu, double h)
{
  double lo = (n - 0.5) * pi / h, hi = n * pi / h;
  auto g = [&](double kappa) { return kappa * std::sin(kappa * h) + nu * std::cos(kappa * h); };
  const double g_lo = g(lo);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      if ((g(mid) > 0) == (g_lo > 0)) lo = mid; else hi = mid;
    }
  return 0.5 * (lo + hi);
}

/// Wavenumbers k_0 (real) and k_j = -i kappa_j, j = 1..modes, of angular frequency w in depth h.
std::vector<cplx> mode_wavenumbers(double w, double h, double g, int modes)
{
  std::vector<cplx> k{cplx(wavenumber(w, h, g), 0.0)};
  for (int n = 1; n <= modes; ++n) k.push_back(cplx(0.0, -evanescent_root(n, w * w / g, h)));
  return k;
}

/// Integrals over u0 <= u <= h of cosh(c u), u cosh(c u) and sinh(c u) (series near c = 0).
struct Primitive
{
  double u0, h;
  cplx cosh_(cplx c) const
  {
    if (std::abs(c) * h < 1e-4) return (h - u0) + c * c * (std::pow(h, 3) - std::pow(u0, 3)) / 6.0;
    return (std::sinh(c * h) - std::sinh(c * u0)) / c;
  }
  cplx u_cosh(cplx c) const
  {
    if (std::abs(c) * h < 1e-4) return (h * h - u0 * u0) / 2.0 + c * c * (std::pow(h, 4) - std::pow(u0, 4)) / 8.0;
    return (h * std::sinh(c * h) - u0 * std::sinh(c * u0)) / c - (std::cosh(c * h) - std::cosh(c * u0)) / (c * c);
  }
  cplx sinh_(cplx c) const
  {
    if (std::abs(c) * h < 1e-4) return c * (h * h - u0 * u0) / 2.0;
    return (std::cosh(c * h) - std::cosh(c * u0)) / c;
  }
  // Products by the sum and difference formulas.
  cplx cc(cplx a, cplx b) const { return 0.5 * (cosh_(a + b) + cosh_(a - b)); }
  cplx ucc(cplx a, cplx b) const { return 0.5 * (u_cosh(a + b) + u_cosh(a - b)); }
  cplx sc(cplx a, cplx b) const { return 0.5 * (sinh_(a + b) + sinh_(a - b)); }
};

/// The paddle shape f(u) (f = 1 at the still-water level) and the integrals it enters.
struct PaddleShape
{
  bool piston;
  double h, l; // depth; flap hinge height above the bed (may be negative: below the bed)
  Primitive wetted() const { return {piston ? 0.0 : std::max(l, 0.0), h}; } // where f != 0
  // int f cosh(a u) cosh(b u) du
  cplx f_cc(cplx a, cplx b) const
  {
    const Primitive p = wetted();
    return piston ? p.cc(a, b) : (p.ucc(a, b) - l * p.cc(a, b)) / (h - l);
  }
  // int f' sinh(a u) cosh(b u) du
  cplx df_sc(cplx a, cplx b) const { return piston ? cplx(0.0) : wetted().sc(a, b) / (h - l); }
};

/// A2 of eq. (3) with the evanescent series truncated at `evanescent_modes` modes.
cplx truncated_second_order_amplitude(const RegularWaveSpec &spec, int evanescent_modes)
{
  const double g = spec.gravity, h = spec.depth, w = 2.0 * pi / spec.period;
  const PaddleShape shape{spec.paddle == PaddleType::piston, h, spec.hinge_above_bed};
  const Primitive depth{0.0, h};
  const cplx i(0.0, 1.0);

  // First order, eq. (1), with the first-order stroke of the target height.
  const double S = regular_wave_stroke(spec);
  const cplx a1 = -i * (0.5 * S);
  const std::vector<cplx> k = mode_wavenumbers(w, h, g, evanescent_modes);
  const std::size_t M = k.size();
  std::vector<cplx> c(M), C(M), Sh(M);
  for (std::size_t j = 0; j < M; ++j)
    {
      c[j] = -w * a1 * shape.f_cc(k[j], 0.0) / (k[j] * depth.cc(k[j], k[j]));
      C[j] = std::cosh(k[j] * h);
      Sh[j] = std::sinh(k[j] * h);
    }

  // Progressive free second-order mode.
  const double K0 = wavenumber(2.0 * w, h, g);

  // Bound response, eq. (2), projected on G_0 (first sum of eq. 3).
  cplx bound_projection = 0.0;
  for (std::size_t j = 0; j < M; ++j)
    for (std::size_t l = 0; l < M; ++l)
      {
        const cplx q = -i * w * c[j] * c[l] * k[j] * k[l] * (Sh[j] * Sh[l] - C[j] * C[l])
                       + (i * w / (2.0 * g)) * c[j] * C[j] * c[l] * (g * k[l] * k[l] * C[l] - w * w * k[l] * Sh[l]);
        // (-i K) B int cosh(K u) G_0 du with B from eq. (2). The integral equals
        // cosh(K0 h) (g K sinh K h - 4 w^2 cosh K h) / (g (K^2 - K0^2)) by the free dispersion
        // relation of K0, so the denominator of B cancels exactly: this form stays accurate for
        // the evanescent pairs j = l, whose 2 kappa_j nearly resonates with a free evanescent mode
        // of 2w (the denominator of B vanishes to leading order in 1/j).
        const cplx K = k[j] + k[l];
        bound_projection += -i * K * q * std::cosh(K0 * h) / (g * (K * K - K0 * K0));
      }

  // The paddle's own second-order terms, (a1/2) (f' Phi_z - f Phi_xx), projected on G_0.
  cplx paddle_projection = 0.0;
  for (std::size_t j = 0; j < M; ++j)
    paddle_projection += c[j] * (k[j] * shape.df_sc(k[j], K0) + k[j] * k[j] * shape.f_cc(k[j], K0));
  paddle_projection *= 0.5 * a1;

  return (bound_projection - paddle_projection) / (2.0 * i * w * shape.f_cc(K0, 0.0));
}

} // namespace

cplx second_order_paddle_complex_amplitude(const RegularWaveSpec &spec, int evanescent_modes)
{
  if (evanescent_modes < 1) throw std::invalid_argument("second-order paddle: at least one evanescent mode");
  (void)regular_wave_stroke(spec); // validates the spec
  // The truncation error of eq. (3) falls like 1/M (the paddle-surface corner makes the
  // first-order evanescent amplitudes decay only like 1/kappa^3): Richardson extrapolation from M
  // and 2M modes removes that leading term (tests/waves/test_paddles.cc: converged to ~1e-5).
  return 2.0 * truncated_second_order_amplitude(spec, 2 * evanescent_modes) -
         truncated_second_order_amplitude(spec, evanescent_modes);
}

double first_order_modal_height_to_stroke(const RegularWaveSpec &spec, int evanescent_modes)
{
  // Far-field elevation of eq. (1): eta = -(1/g) phi1_t at z = 0, progressive mode only:
  // |eta| = w |c_0| cosh(k_0 h) / g per unit stroke amplitude S/2.
  const double g = spec.gravity, h = spec.depth, w = 2.0 * pi / spec.period;
  const PaddleShape shape{spec.paddle == PaddleType::piston, h, spec.hinge_above_bed};
  const std::vector<cplx> k = mode_wavenumbers(w, h, g, evanescent_modes);
  const cplx a1(0.0, -0.5);
  const cplx c0 = -w * a1 * shape.f_cc(k[0], 0.0) / (k[0] * Primitive{0.0, h}.cc(k[0], k[0]));
  return 2.0 * w * std::abs(c0) * std::cosh(k[0].real() * h) / g;
}

} // namespace hyflume::waves
