// Paddle motions of the FNPT wavemaker: the signals come from waves/ (shared with the SPH
// wavemaker); a user formula is differentiated here.
#include "fnpt/wavemaker.h"
#include "waves/time_series.h"

#include "waves/wavemaker.h"

#include <cmath>
#include <stdexcept>

namespace hyflume::fnpt {

namespace {

/// X(t) from a formula; U and U' by fourth-order central differences (step 1e-3 s: truncation
/// ~1e-12 relative for periods of seconds, round-off ~1e-10 m/s^2).
class FormulaPaddle : public waves::PaddleMotion
{
public:
  explicit FormulaPaddle(std::function<double(double)> x) : x_(std::move(x)) {}
  double position(double t) const override { return x_(t); }
  double velocity(double t) const override
  {
    const double h = 1e-3;
    return (-x_(t + 2 * h) + 8 * x_(t + h) - 8 * x_(t - h) + x_(t - 2 * h)) / (12 * h);
  }
  double acceleration(double t) const override
  {
    const double h = 1e-3;
    return (-x_(t + 2 * h) + 16 * x_(t + h) - 30 * x_(t) + 16 * x_(t - h) - x_(t - 2 * h)) / (12 * h * h);
  }

private:
  std::function<double(double)> x_;
};

} // namespace

std::shared_ptr<const waves::PaddleMotion> make_paddle_motion(const WavemakerConfig &c, double depth, double gravity)
{
  if (c.type == WavemakerType::none) return nullptr;
  const waves::PaddleType type = c.type == WavemakerType::flap ? waves::PaddleType::flap : waves::PaddleType::piston;
  switch (c.signal)
    {
    case PaddleSignal::regular:
      {
        waves::RegularWaveSpec s;
        s.height = c.height;
        s.period = c.period;
        s.depth = depth;
        s.paddle = type;
        s.hinge_above_bed = c.hinge_above_bed;
        s.order = c.order;
        s.second_order_theory =
          c.second_order_long_wave ? waves::SecondOrderTheory::long_wave : waves::SecondOrderTheory::full;
        s.ramp_time = c.ramp_time;
        s.gravity = gravity;
        return waves::make_regular_paddle(s);
      }
    case PaddleSignal::sinusoidal:
      return waves::make_sinusoidal_paddle(c.stroke, c.omega, c.ramp_time);
    case PaddleSignal::irregular:
      {
        waves::IrregularWaveSpec s;
        s.spectrum = c.spectrum == SpectrumShape::bretschneider ? waves::SpectrumType::bretschneider
                                                                 : waves::SpectrumType::jonswap;
        s.significant_height = c.significant_height;
        s.peak_period = c.peak_period;
        s.gamma = c.gamma;
        s.f_min_over_fp = c.f_min_over_fp;
        s.f_max_over_fp = c.f_max_over_fp;
        s.components = c.components;
        s.seed = c.seed;
        s.depth = depth;
        s.paddle = type;
        s.hinge_above_bed = c.hinge_above_bed;
        s.ramp_time = c.ramp_time;
        s.gravity = gravity;
        return waves::make_irregular_paddle(s);
      }
    case PaddleSignal::solitary:
      return waves::make_goring_solitary_paddle(c.height, depth, gravity,
                                                c.solitary_third_order ? waves::SolitaryTheory::third_order
                                                                       : waves::SolitaryTheory::first_order);
    case PaddleSignal::time_series:
      return waves::make_tabulated_paddle(c.series_t, c.series_x);
    case PaddleSignal::formula:
      if (!c.formula) throw std::invalid_argument("wavemaker formula missing");
      return std::make_shared<FormulaPaddle>(c.formula);
    }
  return nullptr;
}

} // namespace hyflume::fnpt
