// Unit tests of the 1D free-surface operators (fnpt/surface_operators.h): exactness of the
// mass matrix and the L2-projected derivative on polynomials, and the 2dx filter.
#include "fnpt/surface_operators.h"

#include <gtest/gtest.h>

#include <cmath>

using hyflume::fnpt::SurfaceOperators;

namespace {
/// Surface nodes of n_el elements of degree p over [0, L] (Gauss-Lobatto positions for p = 3).
std::vector<double> nodes(unsigned n_el, unsigned p, double L)
{
  std::vector<double> local;
  if (p == 1) local = {0, 1};
  if (p == 2) local = {0, 0.5, 1};
  if (p == 3) local = {0, 0.5 - 0.5 / std::sqrt(5.0), 0.5 + 0.5 / std::sqrt(5.0), 1};
  std::vector<double> x;
  for (unsigned e = 0; e < n_el; ++e)
    for (unsigned k = (e == 0 ? 0 : 1); k <= p; ++k) x.push_back((e + local[k]) * L / n_el);
  return x;
}
} // namespace

TEST(SurfaceOperators, IntegratesAndDifferentiatesPolynomialsExactly)
{
  for (unsigned p = 1; p <= 3; ++p)
    {
      const double L = 2.5;
      SurfaceOperators s(nodes(7, p, L), p);
      std::vector<double> v(s.size()), exact(s.size());
      for (std::size_t j = 0; j < s.size(); ++j)
        {
          const double x = s.x()[j];
          v[j] = std::pow(x, p) - 2 * x + 1;        // in the FE space
          exact[j] = p * std::pow(x, p - 1) - 2.0;  // its derivative, also in the space
        }
      EXPECT_NEAR(s.integral(v), std::pow(L, p + 1) / (p + 1) - L * L + L, 1e-12) << "p = " << p;
      const auto d = s.derivative(v);
      for (std::size_t j = 0; j < s.size(); ++j) EXPECT_NEAR(d[j], exact[j], 1e-10) << "p = " << p << ", node " << j;
      // Interpolation reproduces the polynomial between the nodes.
      const double xm = 0.37 * L;
      EXPECT_NEAR(s.interpolate(v, xm), std::pow(xm, p) - 2 * xm + 1, 1e-12);
      // Mx^-1 (Mx v) = v.
      auto Mv = s.mass_times(v);
      s.solve_mass(Mv);
      for (std::size_t j = 0; j < s.size(); ++j) EXPECT_NEAR(Mv[j], v[j], 1e-12);
    }
}

TEST(SurfaceOperators, LonguetHigginsCokeletFilterRemovesTheSawtoothAndKeepsWater)
{
  SurfaceOperators s(nodes(40, 2, 4.0), 2);
  const double k = 2 * M_PI / 1.0; // 16 surface nodes per wavelength (dx_node = 1/16... )
  std::vector<double> smooth(s.size()), saw(s.size());
  for (std::size_t j = 0; j < s.size(); ++j)
    {
      smooth[j] = 0.01 * std::cos(k * s.x()[j]);
      saw[j] = smooth[j] + 1e-3 * (j % 2 ? -1.0 : 1.0);
    }
  EXPECT_GT(SurfaceOperators::sawtooth(saw), 0.05);
  const double water = s.integral(saw);
  auto filtered = saw;
  s.smooth_lhc(filtered, true);
  EXPECT_NEAR(s.integral(filtered), water, 1e-15);
  // The nodal 2dx mode carries water in the Q2 interpolant: with the element weights
  // (1, 4, 1) h/6 its volume is 1e-3 (1 - 4 + 1)/6 = -1e-3/3 per metre. The filter removes it,
  // and the volume is restored by a uniform level shift of -1e-3/3.
  const double shift = -1e-3 / 3.0;
  // The 2dx part is gone; the smooth wave (20 nodes per wavelength here) keeps its amplitude
  // to the filter's gain (10 + 8 cos(pi/10) - 2 cos(pi/5))/16 = 0.99938 (design notes §1.8).
  double err = 0;
  for (std::size_t j = 0; j < s.size(); ++j) err = std::max(err, std::abs(filtered[j] - shift - smooth[j]));
  EXPECT_LT(err, 1e-5);
  EXPECT_LT(SurfaceOperators::sawtooth(filtered), 1e-3);
  EXPECT_LT(SurfaceOperators::sawtooth(smooth), 1e-3);
  // Cubics (with a slope at the ends, as at a wavemaker) pass unchanged at every node.
  std::vector<double> cubic(s.size());
  for (std::size_t j = 0; j < s.size(); ++j)
    {
      const double x = s.x()[j];
      cubic[j] = 0.01 * (1 + 0.3 * x - 0.2 * x * x + 0.05 * x * x * x);
    }
  auto fc = cubic;
  s.smooth_lhc(fc, false);
  for (std::size_t j = 0; j < s.size(); ++j) EXPECT_NEAR(fc[j], cubic[j], 1e-15) << "node " << j;
}
