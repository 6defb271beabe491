// The wavemaker as Neumann data: the consistent-flux kinematic condition carries the paddle's
// inflow into the surface exactly, d/dt int eta dx = U (h + eta(0)) (design notes §1.2), for a
// piston and for a bottom-hinged flap (whose inflow is U (h + eta(0))^2 / (2 h): its linear
// velocity profile integrated up to the moving surface).
#include "fnpt/wave_tank.h"
#include "waves/wavemaker.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hyflume::fnpt;

namespace {
/// X = a sin(omega t) without ramp.
class Sine : public hyflume::waves::PaddleMotion
{
public:
  double position(double t) const override { return 0.02 * std::sin(2.0 * t); }
  double velocity(double t) const override { return 0.04 * std::cos(2.0 * t); }
  double acceleration(double t) const override { return -0.08 * std::sin(2.0 * t); }
};
} // namespace

TEST(FnptWavemaker, PaddleInflowReachesTheSurfaceExactly)
{
  for (WavemakerType type : {WavemakerType::piston, WavemakerType::flap})
    {
      FnptConfig c;
      c.length = 6;
      c.depth = 1;
      c.cells_x = 30;
      c.cells_z = 4;
      c.time_step = 0.05;
      c.wavemaker.type = type;
      // Bottom-hinged: the flap's velocity profile is then linear over the whole wet face and the
      // face quadrature exact. (A hinge above the bed puts a kink in the profile inside a face,
      // whose quadrature error, O(1e-6) here, is not what this test is about.)
      c.wavemaker.hinge_above_bed = 0.0;
      auto paddle = std::make_shared<Sine>();
      NumericalWaveTank tank(c, paddle);
      for (int s = 0; s < 20; ++s)
        {
          // Rate of the volume from the consistent flux against the paddle's inflow.
          double rate = 0;
          const auto &et = tank.eta_t();
          std::vector<double> v(et);
          // int eta_t dx with the surface weights: volume() of a state equal to eta_t.
          const auto eta = tank.eta(), phis = tank.surface_potential();
          tank.set_state(v, phis);
          rate = tank.volume();
          tank.set_state(eta, phis);
          const double U = paddle->velocity(tank.time()), wet = c.depth + tank.eta()[0];
          const double inflow = type == WavemakerType::piston
                                  ? U * wet
                                  : U * wet * wet / (2 * c.depth);
          EXPECT_NEAR(rate, inflow, 1e-12 * std::abs(inflow) + 1e-14) << "step " << s;
          tank.step();
        }
    }
}

// Moving-paddle geometry (design notes §1.3, `moving`): the water between the paddle face
// x = X(t) and the far wall keeps its volume, int_X^L (eta + h) dx = L h, while the piston pushes
// a volume X h into the surface (the ALE rates d eta_j/dt = eta_t + x_j' eta_x on columns that
// move with the paddle). The piston stroke here (0.3 m in a 1 m depth) is large; the
// consistent flux (Mx eta_t = r_Gamma on the current nodes) keeps the volume to round-off.
TEST(FnptWavemaker, MovingPistonConservesTheWaterVolume)
{
  FnptConfig c;
  c.length = 6;
  c.depth = 1;
  c.cells_x = 30;
  c.cells_z = 4;
  c.time_step = 0.02;
  c.wavemaker.type = WavemakerType::piston;
  c.wavemaker.geometry = PaddleGeometry::moving;
  c.wavemaker.mapping_length = 3;
  class Push : public hyflume::waves::PaddleMotion
  {
  public: // X = 0.15 (1 - cos t): from rest, 0.3 m forward at t = pi
    double position(double t) const override { return 0.15 * (1 - std::cos(t)); }
    double velocity(double t) const override { return 0.15 * std::sin(t); }
    double acceleration(double t) const override { return 0.15 * std::cos(t); }
  };
  auto paddle = std::make_shared<Push>();
  NumericalWaveTank tank(c, paddle);
  const double V0 = c.length * c.depth;
  double worst = 0;
  while (tank.time() < M_PI)
    {
      tank.step();
      const double V = tank.volume() + tank.still_water_volume();
      worst = std::max(worst, std::abs(V - V0));
      // The paddle face is the first surface node.
      ASSERT_NEAR(tank.x().front(), paddle->position(tank.time()), 1e-12);
    }
  // The displaced volume is 0.3 m^3; the mean-position condition would "lose" it entirely.
  EXPECT_LT(worst, 1e-9 * V0) << "volume drift " << worst;
  EXPECT_GT(tank.volume(), 0.29); // the surface rose by the pushed volume
}
