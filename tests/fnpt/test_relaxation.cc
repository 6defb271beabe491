// Relaxation zones (Jacobsen, Fuhrman & Fredsoe 2012): a zone on [0, 1.5 wavelengths] that blends
// the surface toward a linear (Airy) wave generates it, and a zone toward still water at the far
// end absorbs it. Checked against linear theory: the height and phase of the wave between the
// zones, and the reflected part from a least-squares split into incident and reflected waves.
#include "fnpt/wave_tank.h"
#include "waves/analytic_waves.h"
#include "waves/wavemaker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <memory>
#include <vector>

using namespace hyflume::fnpt;

TEST(FnptRelaxation, GeneratesTheTargetAiryWaveAndAbsorbsAtTheFarEnd)
{
  const double d = 1.0, T = 2.0, H = 0.01, ramp = 4.0;
  const auto airy = std::make_shared<hyflume::waves::AiryWave>(H, T, d);
  const double k = airy->wavenumber(), omega = airy->omega(), lambda = 2 * M_PI / k;
  FnptConfig c;
  c.length = 4.5 * lambda;
  c.depth = d;
  c.cells_x = 60; // Q2: 121 surface nodes, 27 per wavelength
  c.cells_z = 4;
  c.time_step = T / 40;
  c.reference_period = T;
  RelaxationZoneConfig generation;
  generation.start = 0;
  generation.length = 1.5 * lambda;
  generation.target = [airy, ramp](double x, double t, double &eta, double &phis) {
    const double R = hyflume::waves::ramp(t, ramp), e = airy->elevation(x, t);
    eta = R * e;
    phis = R * airy->potential(x, e, t);
  };
  RelaxationZoneConfig absorption;
  absorption.start = 3.0 * lambda;
  absorption.length = 1.5 * lambda;
  absorption.at_far_end = true;
  c.relaxation = {generation, absorption};
  NumericalWaveTank tank(c, nullptr);

  // Complex first harmonic at gauges between the zones over 15-25 s (5 periods, the wave front
  // has crossed the flume and come back twice by then).
  const std::vector<double> xs = {1.7 * lambda, 2.0 * lambda, 2.3 * lambda, 2.6 * lambda};
  std::vector<std::complex<double>> B(xs.size(), 0.0);
  int samples = 0;
  while (tank.time() < 25.0 - 1e-9)
    {
      tank.step();
      if (tank.time() > 15.0 + 1e-9)
        {
          for (std::size_t g = 0; g < xs.size(); ++g)
            B[g] += tank.elevation(xs[g]) * std::exp(std::complex<double>(0, -omega * tank.time()));
          ++samples;
        }
    }
  for (auto &b : B) b *= 2.0 / samples; // eta ~ Re(B e^{i omega t}): B = 2 <eta e^{-i omega t}>
  // Least squares B_g = Z_I e^{-i k x_g} + Z_R e^{i k x_g} (Mansard & Funke 1980), normal equations.
  std::complex<double> a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (std::size_t g = 0; g < xs.size(); ++g)
    {
      const std::complex<double> ei = std::exp(std::complex<double>(0, -k * xs[g])), er = std::conj(ei);
      a11 += std::conj(ei) * ei, a12 += std::conj(ei) * er, a22 += std::conj(er) * er;
      b1 += std::conj(ei) * B[g], b2 += std::conj(er) * B[g];
    }
  const std::complex<double> det = a11 * a22 - a12 * std::conj(a12);
  const std::complex<double> zi = (a22 * b1 - a12 * b2) / det, zr = (a11 * b2 - std::conj(a12) * b1) / det;
  // Airy target eta = (H/2) cos(k x - omega t) = Re((H/2) e^{-i k x} e^{i omega t}): Z_I = H/2.
  EXPECT_NEAR(std::abs(zi) / (0.5 * H), 1.0, 0.02);
  EXPECT_NEAR(std::arg(zi), 0.0, 0.05); // phase of the incident wave against the target [rad]
  EXPECT_LT(std::abs(zr) / std::abs(zi), 0.03);
  ::testing::Test::RecordProperty("incident_over_target", std::to_string(std::abs(zi) / (0.5 * H)));
  ::testing::Test::RecordProperty("reflection", std::to_string(std::abs(zr) / std::abs(zi)));
}

// Zones outside the flume are refused with a message that says where they are.
TEST(FnptRelaxation, ZoneOutsideTheFlumeIsRefused)
{
  FnptConfig c;
  c.length = 10;
  c.cells_x = 20;
  c.time_step = 0.05;
  RelaxationZoneConfig z;
  z.start = 6;
  z.length = 5;
  z.at_far_end = true;
  c.relaxation = {z};
  EXPECT_THROW(NumericalWaveTank(c, nullptr), std::invalid_argument);
}
