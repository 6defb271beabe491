#include "waves/time_series.h"

#include "waves/wavemaker.h"

#include <algorithm>
#include <stdexcept>

namespace hyflume::waves {

TabulatedSignal::TabulatedSignal(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y))
{
  if (t_.size() < 2 || y_.size() != t_.size())
    throw std::invalid_argument("a time series needs at least two samples, each with a time and a value");
  for (std::size_t i = 1; i < t_.size(); ++i)
    if (!(t_[i] > t_[i - 1])) throw std::invalid_argument("time series: times must increase");
}

void TabulatedSignal::evaluate(double t, double &v, double &d1, double &d2) const
{
  const std::size_t n = t_.size();
  if (t <= t_.front() || t >= t_.back())
    {
      v = t <= t_.front() ? y_.front() : y_.back();
      d1 = d2 = 0;
      return;
    }
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double t0 = t_[i], t1 = t_[i + 1], h = t1 - t0, q = (t - t0) / h;
  // Cubic Hermite on [t0, t1] with Catmull-Rom (finite-difference) tangents.
  auto slope = [&](std::size_t k) {
    if (k == 0) return (y_[1] - y_[0]) / (t_[1] - t_[0]);
    if (k == n - 1) return (y_[n - 1] - y_[n - 2]) / (t_[n - 1] - t_[n - 2]);
    return (y_[k + 1] - y_[k - 1]) / (t_[k + 1] - t_[k - 1]);
  };
  const double m0 = slope(i) * h, m1 = slope(i + 1) * h, y0 = y_[i], y1 = y_[i + 1];
  const double q2 = q * q, q3 = q2 * q;
  v = (2 * q3 - 3 * q2 + 1) * y0 + (q3 - 2 * q2 + q) * m0 + (-2 * q3 + 3 * q2) * y1 + (q3 - q2) * m1;
  d1 = ((6 * q2 - 6 * q) * y0 + (3 * q2 - 4 * q + 1) * m0 + (-6 * q2 + 6 * q) * y1 + (3 * q2 - 2 * q) * m1) / h;
  d2 = ((12 * q - 6) * y0 + (6 * q - 4) * m0 + (-12 * q + 6) * y1 + (6 * q - 2) * m1) / (h * h);
}

double TabulatedSignal::value(double t) const
{
  double v, d1, d2;
  evaluate(t, v, d1, d2);
  return v;
}

namespace {
class TabulatedPaddle : public PaddleMotion
{
public:
  explicit TabulatedPaddle(TabulatedSignal s) : s_(std::move(s)) {}
  double position(double t) const override { return s_.value(t); }
  double velocity(double t) const override
  {
    double v, d1, d2;
    s_.evaluate(t, v, d1, d2);
    return d1;
  }
  double acceleration(double t) const override
  {
    double v, d1, d2;
    s_.evaluate(t, v, d1, d2);
    return d2;
  }

private:
  TabulatedSignal s_;
};
} // namespace

std::unique_ptr<PaddleMotion> make_tabulated_paddle(std::vector<double> t, std::vector<double> x)
{
  return std::make_unique<TabulatedPaddle>(TabulatedSignal(std::move(t), std::move(x)));
}

} // namespace hyflume::waves
