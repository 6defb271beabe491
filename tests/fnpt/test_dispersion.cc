// Discrete dispersion of the FNPT discretisation (design notes §3.1, test T2): on still water
// the linearised semi-discrete system oscillates with omega_h^2 = g lambda, lambda the
// eigenvalues of the discrete Dirichlet-to-Neumann operator (G v = lambda Mx v). The reference
// is the linear dispersion relation omega^2 = g k tanh(k h). In a closed tank of length L with a
// uniform mesh the eigenvectors are the cosine modes k_n = n pi / L (the tank is half of a
// periodic strip of length 2L, by reflection), so mode n = 2 has exactly one wavelength in the
// tank and the number of surface nodes per wavelength (PPW) is the number of surface
// intervals. For Q2 the phase-speed error must fall as PPW^-4.
#include "fnpt/wave_tank.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace hyflume::fnpt;

namespace {
/// Relative error omega_h/omega - 1 of mode 2 (one wavelength) for kh, PPW, vertical cells and degree.
double frequency_error(double kh, unsigned ppw, unsigned nz, unsigned degree)
{
  FnptConfig c;
  c.length = 1.0; // one wavelength
  const double k = 2 * M_PI / c.length;
  c.depth = kh / k;
  c.fe_degree = degree;
  c.cells_x = ppw / degree;
  c.cells_z = nz;
  c.time_step = 1e-3;
  NumericalWaveTank tank(c);
  const auto lambda = tank.dtn_eigenvalues();
  // lambda[0] = 0 (constant mode), lambda[1]: mode 1, lambda[2]: mode 2.
  EXPECT_NEAR(lambda[0], 0.0, 1e-9);
  const double omega_h = std::sqrt(c.gravity * lambda[2]);
  const double omega = std::sqrt(c.gravity * k * std::tanh(kh));
  return omega_h / omega - 1.0;
}
} // namespace

TEST(FnptDispersion, Q2PhaseErrorIsFourthOrderInSurfaceNodesPerWavelength)
{
  const double kh = 1.0;
  const unsigned nz = 8; // vertical error well below the horizontal one at these PPW
  const unsigned ppw[] = {8, 12, 16, 24};
  double err[4];
  for (int i = 0; i < 4; ++i)
    {
      err[i] = frequency_error(kh, ppw[i], nz, 2);
      std::printf("Q2 kh = 1, Nz = %u, PPW %2u: omega_h/omega - 1 = %.3e\n", nz, ppw[i], err[i]);
    }
  // Consistent mass: the discrete wave leads (Ainsworth & Wajid 2009), errors are positive.
  for (double e : err) EXPECT_GT(e, 0.0);
  // Observed orders between successive resolutions.
  for (int i = 0; i + 1 < 4; ++i)
    {
      const double order = std::log(err[i] / err[i + 1]) / std::log(double(ppw[i + 1]) / ppw[i]);
      std::printf("  order PPW %u -> %u: %.2f\n", ppw[i], ppw[i + 1], order);
      EXPECT_GT(order, 3.5);
      EXPECT_LT(order, 4.6);
    }
  // Accuracy needed for 20 wavelengths with < 5 deg phase error (design notes §3.1): PPW 16.
  EXPECT_LT(err[2], 7e-4);
}

TEST(FnptDispersion, Q1IsSecondOrder)
{
  const unsigned ppw[] = {16, 32};
  const double e16 = frequency_error(1.0, ppw[0], 16, 1), e32 = frequency_error(1.0, ppw[1], 16, 1);
  const double order = std::log(e16 / e32) / std::log(2.0);
  std::printf("Q1 kh = 1, Nz = 16: PPW 16 %.3e, PPW 32 %.3e, order %.2f\n", e16, e32, order);
  EXPECT_GT(order, 1.7);
  EXPECT_LT(order, 2.4);
}
