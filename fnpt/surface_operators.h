// One-dimensional finite-element operators on the free surface, in the x-projection.
//
// The surface nodes of the sigma mesh never move horizontally (semi-Eulerian form), so the
// surface is a fixed 1D mesh in x: element e carries nodes e p ... e p + p (Gauss-Lobatto
// positions, as the top faces of FE_Q(p)), and eta(x, t), phi~(x, t) are the 1D Lagrange
// interpolants of their nodal values. On it (design notes §1.2):
//   Mx_ij = int N_i N_j dx          (constant in time: factorised once)
//   Cx_ij = int N_i N_j' dx
//   d/dx by L2 projection:  v_x = Mx^-1 Cx v
// The consistent-flux kinematic condition reads Mx eta_t = r_Gamma, with r_Gamma the weak
// normal flux from the Laplace residual.
//
// No deal.II here: this is plain banded linear algebra on a few thousand nodes.
#pragma once

#include <cstddef>
#include <vector>

namespace hyflume::fnpt {

class SurfaceOperators
{
public:
  /// `x`: the ordered surface node positions (size n_elements p + 1); `degree`: p.
  SurfaceOperators(std::vector<double> x, unsigned int degree);

  std::size_t size() const { return x_.size(); }
  std::size_t n_elements() const { return n_elements_; }
  unsigned int degree() const { return p_; }
  const std::vector<double> &x() const { return x_; }
  double length() const { return x_.back() - x_.front(); }

  /// b <- Mx^-1 b (banded Cholesky factor computed once).
  void solve_mass(std::vector<double> &b) const;
  /// Mx v.
  std::vector<double> mass_times(const std::vector<double> &v) const;
  /// v_x = Mx^-1 Cx v: the L2 projection of the derivative of the interpolant.
  std::vector<double> derivative(const std::vector<double> &v) const;
  /// int v dx = 1^T Mx v.
  double integral(const std::vector<double> &v) const;
  /// a^T Mx b = int a b dx.
  double mass_product(const std::vector<double> &a, const std::vector<double> &b) const;
  /// int_0^L N_i dx: the row sums of Mx (quadrature weights of the nodes).
  const std::vector<double> &node_weights() const { return weights_; }

  /// The element holding x (clamped to the surface) and the local coordinate xi in [0, 1].
  void locate(double x, std::size_t &element, double &xi) const;
  /// Values (and derivatives with respect to x, if dN is given) of the p + 1 basis functions of
  /// `element` at local coordinate xi.
  void basis(std::size_t element, double xi, double *N, double *dNdx = nullptr) const;
  /// The interpolant of nodal values v at x.
  double interpolate(const std::vector<double> &v, double x) const;

  /// Over-integration rule for nonlinear surface terms: 2p + 1 Gauss points per element.
  std::size_t n_quadrature_points() const { return qw_.size(); }
  /// Interpolant of v and its exact x-derivative at every quadrature point (element-major).
  void at_quadrature(const std::vector<double> &v, std::vector<double> &value, std::vector<double> &dvdx) const;
  /// Galerkin load b_i = int N_i f dx from f at the quadrature points; Mx^-1 b is the L2
  /// projection of f (exact for f in the FE space).
  void quadrature_load(const std::vector<double> &f, std::vector<double> &b) const;

  /// 5-point Longuet-Higgins & Cokelet (1976) smoothing (-1, 4, 10, 4, -1)/16 on the node
  /// sequence, which removes the 2dx (sawtooth) mode exactly and leaves a wave of 16 nodes per
  /// wavelength 0.9986 of its amplitude (design notes §1.8). At the two end nodes the nearest
  /// centred difference is used, so the filter removes the sawtooth and keeps cubics exactly at
  /// every node (no mirror condition, which a wavemaker end with eta_x != 0 would violate).
  /// When `preserve_integral`, a constant restores int v dx (the filter must neither create nor
  /// destroy water).
  void smooth_lhc(std::vector<double> &v, bool preserve_integral) const;

  /// Sawtooth (2dx) content: the largest part of v the LH&C filter would remove,
  /// max_j |v_{j-2} - 4 v_{j-1} + 6 v_j - 4 v_{j+1} + v_{j+2}| / 16. Its gain is sin^4(k dx/2):
  /// 1 for a pure 2dx mode, 1.4e-3 for a smooth wave of 16 nodes per wavelength, 9e-5 at 32.
  /// (The alternating sum |sum (-1)^j v_j| of the design notes §4 picks up the end values of
  /// smooth data.)
  static double high_frequency_content(const std::vector<double> &v);
  /// The same over max_j |v_j|.
  static double sawtooth(const std::vector<double> &v);

private:
  std::vector<double> x_;
  unsigned int p_;
  std::size_t n_elements_;
  std::vector<double> xi_nodes_;   // local node coordinates of each element, (p + 1) per element
  std::vector<double> element_M_;  // (p + 1)^2 per element
  std::vector<double> element_C_;  // (p + 1)^2 per element, C_ij = int N_i N_j' dx
  std::vector<double> band_;       // Cholesky factor of Mx, band storage, (p + 1) per row
  std::vector<double> weights_;
  std::vector<double> qN_, qdN_, qw_; // basis values, x-derivatives (per element) and weights x length
  bool uniform_ = false;
  double dx_element_ = 0;
};

/// Gauss-Legendre points and weights on [0, 1].
void gauss_legendre_01(unsigned int n, std::vector<double> &points, std::vector<double> &weights);

} // namespace hyflume::fnpt
