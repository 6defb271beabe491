// A signal given as samples (a measured paddle stroke, a tank motion record): the cubic Hermite
// interpolant with Catmull-Rom tangents (finite differences of the neighbouring samples), so the
// value and its first derivative are continuous and the second derivative is piecewise linear (it
// jumps at the samples). Before the first sample the first value holds, after the last the last
// (derivatives zero there). Serves the SPH rigid motions from a CSV file and the FNPT paddle.
#pragma once

#include <memory>
#include <vector>

namespace hyflume::waves {

class PaddleMotion;

class TabulatedSignal
{
public:
  /// At least two samples; times strictly increasing (std::invalid_argument otherwise).
  TabulatedSignal(std::vector<double> t, std::vector<double> y);
  /// The value and its first two time derivatives at t.
  void evaluate(double t, double &value, double &rate, double &second_rate) const;
  double value(double t) const;
  double first_time() const { return t_.front(); }
  double last_time() const { return t_.back(); }

private:
  std::vector<double> t_, y_;
};

/// A paddle whose displacement X(t) at the still-water level is tabulated (TabulatedSignal).
std::unique_ptr<PaddleMotion> make_tabulated_paddle(std::vector<double> t, std::vector<double> x);

} // namespace hyflume::waves
