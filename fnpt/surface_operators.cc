#include "fnpt/surface_operators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hyflume::fnpt {

void gauss_legendre_01(unsigned int n, std::vector<double> &points, std::vector<double> &weights)
{
  // Newton iteration on the Legendre polynomial P_n from Chebyshev-like initial guesses.
  points.assign(n, 0.0);
  weights.assign(n, 0.0);
  for (unsigned int i = 0; i < n; ++i)
    {
      double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it)
        {
          double p0 = 1, p1 = 0;
          for (unsigned int k = 1; k <= n; ++k)
            {
              const double p2 = p1;
              p1 = p0;
              p0 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p2) / k;
            }
          dp = n * (z * p0 - p1) / (z * z - 1);
          const double dz = p0 / dp;
          z -= dz;
          if (std::abs(dz) < 1e-16) break;
        }
      points[n - 1 - i] = 0.5 * (z + 1);
      weights[n - 1 - i] = 1.0 / ((1 - z * z) * dp * dp); // 2/((1-z^2) P'^2) on [-1,1], halved
    }
}

SurfaceOperators::SurfaceOperators(std::vector<double> x, unsigned int degree) : x_(std::move(x)), p_(degree)
{
  if (p_ < 1 || x_.size() < p_ + 1 || (x_.size() - 1) % p_ != 0)
    throw std::invalid_argument("SurfaceOperators: node count must be n_elements * degree + 1");
  for (std::size_t i = 1; i < x_.size(); ++i)
    if (!(x_[i] > x_[i - 1])) throw std::invalid_argument("SurfaceOperators: nodes must increase");
  n_elements_ = (x_.size() - 1) / p_;
  const unsigned int nl = p_ + 1;
  xi_nodes_.resize(n_elements_ * nl);
  element_M_.assign(n_elements_ * nl * nl, 0.0);
  element_C_.assign(n_elements_ * nl * nl, 0.0);
  dx_element_ = length() / n_elements_;
  uniform_ = true;
  for (std::size_t e = 0; e < n_elements_; ++e)
    {
      const double x0 = x_[e * p_], x1 = x_[e * p_ + p_];
      if (std::abs((x1 - x0) - dx_element_) > 1e-12 * dx_element_) uniform_ = false;
      for (unsigned int k = 0; k < nl; ++k) xi_nodes_[e * nl + k] = (x_[e * p_ + k] - x0) / (x1 - x0);
    }

  // Element matrices with p + 2 Gauss points (exact for the degree-2p integrands).
  std::vector<double> qp, qw;
  gauss_legendre_01(p_ + 2, qp, qw);
  std::vector<double> N(nl), dN(nl);
  for (std::size_t e = 0; e < n_elements_; ++e)
    {
      const double h = x_[e * p_ + p_] - x_[e * p_];
      for (std::size_t q = 0; q < qp.size(); ++q)
        {
          basis(e, qp[q], N.data(), dN.data());
          for (unsigned int i = 0; i < nl; ++i)
            for (unsigned int j = 0; j < nl; ++j)
              {
                element_M_[(e * nl + i) * nl + j] += N[i] * N[j] * qw[q] * h;
                element_C_[(e * nl + i) * nl + j] += N[i] * dN[j] * qw[q] * h;
              }
        }
    }

  // Over-integration of the nonlinear terms: 2p + 1 points (Engsig-Karup et al. 2016).
  {
    std::vector<double> gp, gw;
    gauss_legendre_01(2 * p_ + 1, gp, gw);
    const std::size_t nq = gp.size();
    qN_.resize(n_elements_ * nq * nl);
    qdN_.resize(n_elements_ * nq * nl);
    qw_.resize(n_elements_ * nq);
    for (std::size_t e = 0; e < n_elements_; ++e)
      {
        const double h = x_[e * p_ + p_] - x_[e * p_];
        for (std::size_t q = 0; q < nq; ++q)
          {
            basis(e, gp[q], &qN_[(e * nq + q) * nl], &qdN_[(e * nq + q) * nl]);
            qw_[e * nq + q] = gw[q] * h;
          }
      }
  }

  // Global Mx in band storage: band_[i * (p + 1) + d] = M(i, i - d), d = 0..p.
  const std::size_t n = x_.size();
  band_.assign(n * nl, 0.0);
  weights_.assign(n, 0.0);
  for (std::size_t e = 0; e < n_elements_; ++e)
    for (unsigned int i = 0; i < nl; ++i)
      for (unsigned int j = 0; j <= i; ++j)
        band_[(e * p_ + i) * nl + (i - j)] += element_M_[(e * nl + i) * nl + j];
  for (std::size_t e = 0; e < n_elements_; ++e)
    for (unsigned int i = 0; i < nl; ++i)
      for (unsigned int j = 0; j < nl; ++j) weights_[e * p_ + i] += element_M_[(e * nl + i) * nl + j];
  // Banded Cholesky Mx = L L^T in place.
  for (std::size_t i = 0; i < n; ++i)
    {
      for (unsigned int d = std::min<std::size_t>(p_, i); d >= 1; --d)
        {
          const std::size_t j = i - d; // L(i, j)
          double s = band_[i * nl + d];
          for (std::size_t k = (i >= p_ ? i - p_ : 0); k < j; ++k)
            if (j - k <= p_) s -= band_[i * nl + (i - k)] * band_[j * nl + (j - k)];
          band_[i * nl + d] = s / band_[j * nl];
        }
      double s = band_[i * nl];
      for (std::size_t k = (i >= p_ ? i - p_ : 0); k < i; ++k) s -= band_[i * nl + (i - k)] * band_[i * nl + (i - k)];
      if (!(s > 0)) throw std::runtime_error("SurfaceOperators: mass matrix not positive definite");
      band_[i * nl] = std::sqrt(s);
    }
}

void SurfaceOperators::solve_mass(std::vector<double> &b) const
{
  const std::size_t n = x_.size();
  const unsigned int nl = p_ + 1;
  for (std::size_t i = 0; i < n; ++i)
    {
      double s = b[i];
      for (std::size_t k = (i >= p_ ? i - p_ : 0); k < i; ++k) s -= band_[i * nl + (i - k)] * b[k];
      b[i] = s / band_[i * nl];
    }
  for (std::size_t ii = n; ii-- > 0;)
    {
      double s = b[ii];
      for (std::size_t k = ii + 1; k <= std::min(n - 1, ii + p_); ++k) s -= band_[k * nl + (k - ii)] * b[k];
      b[ii] = s / band_[ii * nl];
    }
}

std::vector<double> SurfaceOperators::mass_times(const std::vector<double> &v) const
{
  const unsigned int nl = p_ + 1;
  std::vector<double> out(x_.size(), 0.0);
  for (std::size_t e = 0; e < n_elements_; ++e)
    for (unsigned int i = 0; i < nl; ++i)
      {
        double s = 0;
        for (unsigned int j = 0; j < nl; ++j) s += element_M_[(e * nl + i) * nl + j] * v[e * p_ + j];
        out[e * p_ + i] += s;
      }
  return out;
}

std::vector<double> SurfaceOperators::derivative(const std::vector<double> &v) const
{
  const unsigned int nl = p_ + 1;
  std::vector<double> out(x_.size(), 0.0);
  for (std::size_t e = 0; e < n_elements_; ++e)
    for (unsigned int i = 0; i < nl; ++i)
      {
        double s = 0;
        for (unsigned int j = 0; j < nl; ++j) s += element_C_[(e * nl + i) * nl + j] * v[e * p_ + j];
        out[e * p_ + i] += s;
      }
  solve_mass(out);
  return out;
}

double SurfaceOperators::integral(const std::vector<double> &v) const
{
  // Sum in the order of the nodes; the weights are exact row sums.
  double s = 0;
  for (std::size_t i = 0; i < v.size(); ++i) s += weights_[i] * v[i];
  return s;
}

double SurfaceOperators::mass_product(const std::vector<double> &a, const std::vector<double> &b) const
{
  const auto Mb = mass_times(b);
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * Mb[i];
  return s;
}

void SurfaceOperators::locate(double x, std::size_t &element, double &xi) const
{
  if (uniform_)
    {
      const double s = (x - x_.front()) / dx_element_;
      const double fl = std::floor(s);
      long e = static_cast<long>(fl);
      e = std::clamp<long>(e, 0, static_cast<long>(n_elements_) - 1);
      element = static_cast<std::size_t>(e);
      xi = std::clamp(s - static_cast<double>(e), 0.0, 1.0);
      return;
    }
  // Non-uniform: binary search over element end points.
  std::size_t lo = 0, hi = n_elements_;
  while (hi - lo > 1)
    {
      const std::size_t mid = (lo + hi) / 2;
      if (x >= x_[mid * p_]) lo = mid;
      else hi = mid;
    }
  element = lo;
  const double x0 = x_[lo * p_], x1 = x_[lo * p_ + p_];
  xi = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
}

void SurfaceOperators::basis(std::size_t element, double xi, double *N, double *dNdx) const
{
  const unsigned int nl = p_ + 1;
  const double *xn = &xi_nodes_[element * nl];
  const double h = x_[element * p_ + p_] - x_[element * p_];
  for (unsigned int i = 0; i < nl; ++i)
    {
      double v = 1, d = 0;
      for (unsigned int j = 0; j < nl; ++j)
        {
          if (j == i) continue;
          const double den = xn[i] - xn[j];
          d = d * (xi - xn[j]) / den + v / den;
          v *= (xi - xn[j]) / den;
        }
      N[i] = v;
      if (dNdx) dNdx[i] = d / h;
    }
}

double SurfaceOperators::interpolate(const std::vector<double> &v, double x) const
{
  std::size_t e;
  double xi;
  locate(x, e, xi);
  double N[16];
  basis(e, xi, N);
  double s = 0;
  for (unsigned int k = 0; k <= p_; ++k) s += N[k] * v[e * p_ + k];
  return s;
}

void SurfaceOperators::at_quadrature(const std::vector<double> &v, std::vector<double> &value,
                                     std::vector<double> &dvdx) const
{
  const unsigned int nl = p_ + 1;
  const std::size_t nq = qw_.size() / n_elements_;
  value.resize(qw_.size());
  dvdx.resize(qw_.size());
  for (std::size_t e = 0; e < n_elements_; ++e)
    for (std::size_t q = 0; q < nq; ++q)
      {
        const double *N = &qN_[(e * nq + q) * nl], *dN = &qdN_[(e * nq + q) * nl];
        double a = 0, b = 0;
        for (unsigned int k = 0; k < nl; ++k)
          {
            a += N[k] * v[e * p_ + k];
            b += dN[k] * v[e * p_ + k];
          }
        value[e * nq + q] = a;
        dvdx[e * nq + q] = b;
      }
}

void SurfaceOperators::quadrature_load(const std::vector<double> &f, std::vector<double> &b) const
{
  const unsigned int nl = p_ + 1;
  const std::size_t nq = qw_.size() / n_elements_;
  b.assign(x_.size(), 0.0);
  for (std::size_t e = 0; e < n_elements_; ++e)
    for (std::size_t q = 0; q < nq; ++q)
      {
        const double *N = &qN_[(e * nq + q) * nl];
        const double fw = f[e * nq + q] * qw_[e * nq + q];
        for (unsigned int k = 0; k < nl; ++k) b[e * p_ + k] += N[k] * fw;
      }
}

void SurfaceOperators::smooth_lhc(std::vector<double> &v, bool preserve_integral) const
{
  const std::size_t n = v.size();
  if (n < 5) return;
  const double before = preserve_integral ? integral(v) : 0.0;
  // F v_j = v_j - d4_j / 16 with d4_j = v_{j-2} - 4 v_{j-1} + 6 v_j - 4 v_{j+1} + v_{j+2}: the
  // (-1, 4, 10, 4, -1)/16 filter. At the two end nodes on each side the difference centred at
  // the nearest interior node c is used with the sign of the 2dx mode, (-1)^(j - c): the
  // closure still removes the sawtooth exactly and, like the interior, leaves cubics unchanged
  // (a wavemaker end has eta_x != 0, so a mirror image would put a kink there).
  auto d4 = [&](std::size_t c) { return v[c - 2] - 4 * v[c - 1] + 6 * v[c] - 4 * v[c + 1] + v[c + 2]; };
  std::vector<double> out(n);
  for (std::size_t j = 2; j + 2 < n; ++j) out[j] = v[j] - d4(j) / 16.0;
  const double left = d4(2) / 16.0, right = d4(n - 3) / 16.0;
  out[0] = v[0] - left;
  out[1] = v[1] + left;
  out[n - 2] = v[n - 2] + right;
  out[n - 1] = v[n - 1] - right;
  v.swap(out);
  if (preserve_integral)
    {
      const double shift = (before - integral(v)) / length();
      for (double &a : v) a += shift;
    }
}

double SurfaceOperators::high_frequency_content(const std::vector<double> &v)
{
  double high = 0;
  for (std::size_t j = 2; j + 2 < v.size(); ++j)
    high = std::max(high, std::abs(v[j - 2] - 4 * v[j - 1] + 6 * v[j] - 4 * v[j + 1] + v[j + 2]) / 16.0);
  return high;
}

double SurfaceOperators::sawtooth(const std::vector<double> &v)
{
  double peak = 0;
  for (std::size_t j = 0; j < v.size(); ++j) peak = std::max(peak, std::abs(v[j]));
  return peak > 0 ? high_frequency_content(v) / peak : 0.0;
}

} // namespace hyflume::fnpt
