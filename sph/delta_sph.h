// The delta-SPH scheme (Antuono et al. 2010, Marrone et al. 2011; seed thesis §3.6, eq. 3.38) on
// dummy-particle walls: each function is one step of a right-hand-side evaluation, so that the
// integrators can order them as their scheme needs.
#pragma once

#include "sph/config.h"
#include "sph/equation_of_state.h"
#include "sph/neighbour_search.h"
#include "sph/particles.h"

namespace hyflume::sph {

class DeltaSphScheme
{
public:
  explicit DeltaSphScheme(const SphConfig &config);

  const TaitEquationOfState &eos() const { return eos_; }
  double smoothing_length() const { return h_; }
  double support_radius() const { return radius_; }
  /// Largest eigenvalue [1/m^2] of the linearised shifting operator, grad C_i as a function of
  /// the particle displacements, over the modes of a square lattice of spacing dp: a shift
  /// dr = -K grad C multiplies a lattice mode by 1 - K mu(k) per step (see the .cc file).
  double shifting_stiffness() const { return shifting_stiffness_; }
  /// The factor on Sun et al.'s shifting coefficient CFL Ma (2h)^2 that gives the shift of this
  /// kernel and h/dp the strength relative to its lattice stiffness, (2h)^2 mu_max, that it has
  /// with the Wendland C2 kernel at h/dp = 2 (the default, on which every validation runs):
  /// exactly 1 there, 0.75 at h/dp = 1.5, 0.62 at 1.33 (docs/theory.md, Particle shifting).
  double shifting_scale() const { return shifting_scale_; }

  /// p = p(rho) for fluid particles (eq. 3.30); walls keep theirs until wall_boundary().
  void equation_of_state(ParticleSet &ps) const;

  /// Dummy-particle walls: pressure extrapolated from the fluid with the wall acceleration
  /// (Adami, Hu & Adams 2012, eq. 27) and density from the inverse equation of state; velocity
  /// interpolated at the point mirrored across the wall surface (Marrone et al. 2013) and mirrored
  /// to give no slip or free slip in the viscous term and free slip in the artificial viscosity;
  /// the divergence uses the wall's own velocity (Adami et al. 2012), so that the continuity
  /// density follows the particle geometry at walls too.
  /// `nl` lists the fluid around each wall particle, `mirror` the fluid around its mirror point.
  /// What a sweep needs of the walls: the momentum sweep everything; the continuity sweep only
  /// their density and volume (from the pressure) and their own velocity, so `for_continuity`
  /// skips the velocity interpolation and leaves the mirrored velocities of the last full update.
  void wall_boundary(ParticleSet &ps, const NeighbourList &nl, const NeighbourList &mirror,
                     bool for_continuity = false) const;

  // The sweeps return the number of particle-neighbour interactions they evaluated.
  /// Renormalised density gradient and momentum equation in one sweep.
  std::size_t density_gradient_and_momentum(ParticleSet &ps, const CellGrid &grid) const;
  /// Continuity only (needs the density gradient of a previous sweep).
  std::size_t continuity(ParticleSet &ps, const CellGrid &grid) const;

  /// Pressure at a point (a wall probe), extrapolated from the fluid exactly as for a wall
  /// particle (Adami et al. 2012), with (ax, az) the acceleration of the wall the probe sits on.
  /// Returns false, with p = 0, if no fluid particle lies within the kernel support or its wetted
  /// fraction (below) is below min_wetted (a dry point). If wetted is given, it receives that
  /// fraction: the share of the support outside the walls that the fluid fills,
  /// sum_fluid V_j W_ij / (1 - sum_wall V_j W_ij), 1 when covered (at a flat wall and in a corner
  /// alike; in the open fluid too), 0 dry. Ghost walls have no wall particles of their own: at
  /// them the wall is taken as flat, 2 sum_fluid V_j W_ij.
  bool pressure_at(const ParticleSet &ps, const CellGrid &grid, double x, double z, double ax,
                   double az, double &p, double min_wetted = 0.0, double *wetted = nullptr) const;

private:
  SphConfig config_;
  TaitEquationOfState eos_;
  double h_, radius_, shifting_stiffness_, shifting_scale_;
};

} // namespace hyflume::sph
