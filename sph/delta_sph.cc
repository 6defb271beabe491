#include "sph/delta_sph.h"

#include "sph/interactions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace hyflume::sph {

namespace {

/// The shifting operator of ShiftingTerm linearised on a square lattice of spacing dp. With
/// grad C_i = sum_j c(r_ij) r_ij, c = (1 + 0.2 (W/W(dp))^4) F V_j (ShiftingTerm::pair_weight), a
/// displacement field xi changes it by sum_j J(r_ij) (xi_i - xi_j), J = c I + c'(r) r r^T / r.
/// For the lattice mode xi_j = e cos(k . r_j) that is M(k) e, with the symmetric 2 x 2 matrix
/// M(k) = sum_j J(r_j) (1 - cos(k . r_j)). The shift dr = -K grad C maps the mode's amplitude to
/// (1 - K mu) times itself, mu an eigenvalue of M(k): it overshoots (flips the mode) where
/// K mu > 1 and amplifies it where K mu > 2. Returns the largest mu over k in the Brillouin zone
/// [0, pi/dp]^2 (the lattice is symmetric in +-k and in the two axes).
template <class Kernel>
double lattice_shifting_stiffness(const Kernel &K, double dp)
{
  const double inv_w_dp = 1.0 / K.W(dp), vol = dp * dp;
  const auto c = [&](double r) { return ShiftingTerm::pair_weight(K.W(r) * inv_w_dp) * K.F(r) * vol; };
  struct Offset
  {
    double x, z, jxx, jxz, jzz;
  };
  std::vector<Offset> offsets;
  const int n = static_cast<int>(std::ceil(K.radius / dp));
  const double e = 1e-6 * dp;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      {
        const double x = a * dp, z = b * dp, r = std::hypot(x, z);
        if ((a == 0 && b == 0) || r >= K.radius) continue;
        const double cr = c(r), dc = (c(std::min(r + e, K.radius)) - c(r - e)) / (std::min(r + e, K.radius) - r + e);
        offsets.push_back({x, z, cr + dc * x * x / r, dc * x * z / r, cr + dc * z * z / r});
      }
  constexpr int modes = 32;
  double mu_max = 0;
  for (int p = 0; p <= modes; ++p)
    for (int q = 0; q <= p; ++q)
      {
        const double kx = M_PI / dp * p / modes, kz = M_PI / dp * q / modes;
        double mxx = 0, mxz = 0, mzz = 0;
        for (const Offset &o : offsets)
          {
            const double f = 1.0 - std::cos(kx * o.x + kz * o.z);
            mxx += f * o.jxx;
            mxz += f * o.jxz;
            mzz += f * o.jzz;
          }
        const double mean = 0.5 * (mxx + mzz), diff = 0.5 * (mxx - mzz);
        mu_max = std::max(mu_max, mean + std::sqrt(diff * diff + mxz * mxz));
      }
  return mu_max;
}

} // namespace

DeltaSphScheme::DeltaSphScheme(const SphConfig &config)
  : config_(config), eos_(config.rho0, config.sound_speed, config.gamma),
    h_(config.smoothing_length()), radius_(config.support_radius()),
    shifting_stiffness_(with_kernel(config.kernel, config.smoothing_length(), [&](const auto &K) {
      return lattice_shifting_stiffness(K, config.dp);
    }))
{
  // The default's (2h)^2 mu_max over this set-up's: with the same kernel and h the same numbers,
  // so the factor is exactly 1 and the default's shifts stay bit for bit Sun et al.'s.
  const double h_ref = 2.0 * config.dp;
  const double reference = h_ref * h_ref * lattice_shifting_stiffness(WendlandC2(h_ref), config.dp);
  shifting_scale_ = reference / (h_ * h_ * shifting_stiffness_);
}

void DeltaSphScheme::equation_of_state(ParticleSet &ps) const
{
  const std::size_t n = ps.size();
  const ParticleKind *kind = ps.kind.data();
  const double *rho = ps.rho.data(), *mass = ps.mass.data();
  double *p = ps.p.data(), *vol = ps.vol.data(), *prho2 = ps.prho2.data(), *push = ps.prho2_push.data();
  const TaitEquationOfState eos = eos_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == ParticleKind::fluid)
      {
        p[i] = eos.pressure(rho[i]);
        vol[i] = mass[i] / rho[i];
        prho2[i] = p[i] / (rho[i] * rho[i]);
        push[i] = std::max(p[i], 0.0) / (rho[i] * rho[i]);
      }
}

namespace {

/// Kernel-weighted sums over the fluid particles of one wall particle's list that lie within the
/// support of the point (px, pz): add(sums, W, dx, dz, p, rho, u, w) for each (a vector of 8 at a
/// time with AVX-512, from the records written by extrapolate_walls; one at a time otherwise).
/// About 40 % of a list lies outside the support (radius R (1 + skin)): the vector form zeroes
/// their W, the scalar form skips them.
template <class Kernel, class Sums, class Add>
void sum_over_list([[maybe_unused]] const ParticleSet &ps, [[maybe_unused]] const double *rec, const std::uint32_t *nb,
                   std::uint32_t cnt, double px, double pz, const Kernel &K, Sums &sums, Add &&add)
{
  const double R2 = K.radius * K.radius;
#if HYFLUME_NEIGHBOUR_RECORDS
  std::array<lanes::vec, std::tuple_size_v<Sums>> vs{};
  const __m512d zero = _mm512_setzero_pd(), r2max = _mm512_set1_pd(R2);
  for (std::uint32_t k = 0; k < cnt; k += 8)
    {
      const std::uint32_t live = std::min<std::uint32_t>(8, cnt - k);
      std::uint32_t idx[8];
#pragma GCC unroll 8
      for (std::uint32_t l = 0; l < 8; ++l) idx[l] = nb[k + (l < live ? l : 0)];
      __m512d r[8];
      detail::load_transposed(rec, idx, r);
      const lanes::vec dx = px - r[0], dz = pz - r[1], r2 = dx * dx + dz * dz;
      const __mmask8 inside = _mm512_cmp_pd_mask(r2, r2max, _CMP_LT_OQ) & static_cast<__mmask8>((1u << live) - 1u);
      lanes::vec F, W; // only W is needed
      detail::kernel_values<false, true>(K, _mm512_mask_sqrt_pd(zero, 0xFF, r2), F, W);
      W = _mm512_maskz_mov_pd(inside, W);
      add(vs, W, dx, dz, lanes::vec(r[2]), lanes::vec(r[3]), lanes::vec(r[4]), lanes::vec(r[5]));
    }
  for (std::size_t s = 0; s < vs.size(); ++s) sums[s] = lanes::sum(vs[s]);
#else
  for (std::uint32_t k = 0; k < cnt; ++k)
    {
      const std::uint32_t j = nb[k];
      const double dx = px - ps.x[j], dz = pz - ps.z[j], r2 = dx * dx + dz * dz;
      if (r2 >= R2) continue;
      add(sums, K.W(std::sqrt(r2)), dx, dz, ps.p[j], ps.rho[j], ps.u[j], ps.w[j]);
    }
#endif
}

template <class Kernel>
void extrapolate_walls(ParticleSet &ps, const NeighbourList &nl, const NeighbourList &mirror,
                       const Kernel &K, const TaitEquationOfState &eos, double gravity,
                       bool no_slip, bool with_velocity)
{
  const std::size_t n = ps.size();
  const double *rec = nullptr;
#if HYFLUME_NEIGHBOUR_RECORDS
  // The fluid's x, z, p, rho, u, w in one 64-byte line each (the fluid sweeps' records, which
  // rewrite them before they run), for the vector sums of sum_over_list.
  ps.sweep.records.resize(n);
  {
    double *lines = ps.sweep.records.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.kind[i] == ParticleKind::fluid)
        {
          double *line = lines + NeighbourRecords::width * i;
          line[0] = ps.x[i];
          line[1] = ps.z[i];
          line[2] = ps.p[i];
          line[3] = ps.rho[i];
          line[4] = ps.u[i];
          line[5] = ps.w[i];
        }
    rec = lines;
  }
#endif
  // Adami et al. (2012) eq. 27: sum_f W, sum_f p_f W, sum_f rho_f r_wf W (x and z).
  auto pressure_sums = [](auto &s, const auto &W, const auto &dx, const auto &dz, const auto &p,
                          const auto &rho, const auto &, const auto &) {
    s[0] += W;
    s[1] += p * W;
    s[2] += rho * dx * W;
    s[3] += rho * dz * W;
  };
  // Marrone et al. (2013): sum_f W, sum_f u_f W, sum_f w_f W.
  auto velocity_sums = [](auto &s, const auto &W, const auto &, const auto &, const auto &, const auto &,
                          const auto &u, const auto &w) {
    s[0] += W;
    s[1] += u * W;
    s[2] += w * W;
  };
  // Contiguous runs of wall particles, one per thread, balanced by the threads' timings (the cost
  // of a wall particle ranges from nothing, dry, to two full neighbour sums).
  for_each_balanced_run(ps.kind.data(), n, ParticleKind::wall,
                        with_velocity ? ps.sweep.wall_balance : ps.sweep.wall_density_balance,
                        [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i)
      {
        if (ps.kind[i] != ParticleKind::wall || ps.ghost_of[i] >= 0) continue; // ghosts: Simulation
        // Pressure: Adami et al. (2012) eq. 27, sum over the fluid around the wall particle.
        std::array<double, 4> ps_sums{};
        sum_over_list(ps, rec, nl.neighbours(i), nl.count(i), ps.x[i], ps.z[i], K, ps_sums, pressure_sums);
        const double sw = ps_sums[0], spw = ps_sums[1], srx = ps_sums[2], srz = ps_sums[3];
        const double wu = ps.wall_u[i], ww = ps.wall_w[i];
        if (sw <= 0.0)
          {
            ps.p[i] = 0.0;
            ps.rho[i] = eos.rho0;
            ps.vol[i] = ps.mass[i] / eos.rho0;
            ps.prho2[i] = ps.prho2_push[i] = 0.0;
            ps.u[i] = ps.uv[i] = ps.u_div[i] = wu;
            ps.w[i] = ps.wv[i] = ps.w_div[i] = ww;
            continue;
          }
        // (g - a_wall) . sum rho_f r_wf W_wf, with g = (0, -gravity).
        const double body = -ps.wall_ax[i] * srx + (-gravity - ps.wall_az[i]) * srz;
        const double pw = (spw + body) / sw;
        ps.p[i] = pw;
        // The density the fluid sees in the delta-SPH diffusion is that of the pushing pressure:
        // below a lid or a jet leaving a wall the extrapolated pressure is negative, and a wall
        // density below rho0 would keep draining the adjacent fluid's density until it explodes in
        // tension (SPHERIC 10: a particle in the lid corner at rho = 274 kg/m^3, 23 m/s).
        ps.rho[i] = eos.density(std::max(pw, 0.0));
        ps.vol[i] = ps.mass[i] / ps.rho[i];
        // Walls only push: a wall neighbour exerts its positive pressure.
        ps.prho2[i] = ps.prho2_push[i] = std::max(pw, 0.0) / (ps.rho[i] * ps.rho[i]);
        // The divergence (continuity) sees the wall particle's own velocity, that of the wall
        // (Adami et al. 2012): the dummies move with the wall, so the continuity density follows
        // the particle geometry, sum_j m_j W_ij, as it does between fluid particles. The mirrored
        // velocity there, with its normal part reversed, doubled the compression of fluid
        // approaching a wall without the dummies moving; in violent sloshing the first fluid row
        // then sank onto the wall surface (13 000 wall crossings in 10 s; docs/theory.md, "Walls").
        ps.u_div[i] = wu;
        ps.w_div[i] = ww;
        // The continuity sweep reads nothing else of a wall particle: the velocity
        // interpolation below (half the cost of a wet wall particle) is for the momentum sweep.
        if (!with_velocity) continue;

        // Velocity: Marrone et al. (2013): interpolate the fluid velocity at the interpolation
        // point mirrored across the surface, r_I = 2 r_s - r_w, then mirror it.
        const double xI = 2.0 * ps.xs[i] - ps.x[i], zI = 2.0 * ps.zs[i] - ps.z[i];
        std::array<double, 3> v_sums{};
        sum_over_list(ps, rec, mirror.neighbours(i), mirror.count(i), xI, zI, K, v_sums, velocity_sums);
        const double sv = v_sums[0], su = v_sums[1], sww = v_sums[2];
        double uI = wu, wI = ww;
        if (sv > 0.0) { uI = su / sv; wI = sww / sv; }
        double nx = ps.xs[i] - ps.x[i], nz = ps.zs[i] - ps.z[i];
        const double nn = std::sqrt(nx * nx + nz * nz);
        nx /= nn;
        nz /= nn;
        // Free slip: keep the tangential part, reflect the normal part about the wall's. The
        // artificial viscosity sees this mirror, so that it damps the approach to a wall and puts
        // no friction on the flow along it (with the wall's own velocity it acted as a no-slip
        // viscosity alpha h c0 / 8, 700 times water's in the Zhou dam break at H/dp = 50, and damped
        // linear sloshing by 3-7 %).
        const double un = (uI - wu) * nx + (wI - ww) * nz;
        const double uf = uI - 2.0 * un * nx, wf = wI - 2.0 * un * nz;
        ps.u[i] = uf;
        ps.w[i] = wf;
        if (no_slip)
          {
            ps.uv[i] = 2.0 * wu - uI;
            ps.wv[i] = 2.0 * ww - wI;
          }
        else
          {
            ps.uv[i] = uf;
            ps.wv[i] = wf;
          }
      }
    return std::size_t{0};
  });
}

} // namespace

void DeltaSphScheme::wall_boundary(ParticleSet &ps, const NeighbourList &nl,
                                   const NeighbourList &mirror, bool for_continuity) const
{
  // Fluid particles see their own velocity in the viscous term and the divergence.
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == ParticleKind::fluid)
      {
        ps.u_div[i] = ps.u[i];
        ps.w_div[i] = ps.w[i];
        if (!for_continuity)
          {
            ps.uv[i] = ps.u[i];
            ps.wv[i] = ps.w[i];
          }
      }
  with_kernel(config_.kernel, h_, [&](const auto &K) {
    extrapolate_walls(ps, nl, mirror, K, eos_, config_.gravity,
                      config_.wall_condition == WallVelocityCondition::no_slip, !for_continuity);
  });
}

namespace {
DensityGradientTerm gradient_term(ParticleSet &ps)
{
  return DensityGradientTerm{ps.rho.data(), ps.gx.data(), ps.gz.data(), ps.lambda.data()};
}
template <class Kernel>
ShiftingTerm shifting_term(ParticleSet &ps, const Kernel &K, double dp)
{
  return ShiftingTerm{ps.lambda.data(), ps.shift_x.data(), ps.shift_z.data(),
                      1.0 / K.W(dp)};
}
template <bool laminar>
MomentumTerm<laminar> momentum_term(ParticleSet &ps, const SphConfig &c, double h)
{
  return MomentumTerm<laminar>{ps.rho.data(), ps.prho2.data(), ps.prho2_push.data(), ps.u.data(),
                               ps.w.data(), ps.uv.data(), ps.wv.data(), ps.ax.data(), ps.az.data(),
                               ps.xsph_u.data(), ps.xsph_w.data(), h, c.sound_speed, c.alpha, c.beta,
                               c.kinematic_viscosity, c.xsph_epsilon, c.gravity};
}
ContinuityTerm continuity_term(ParticleSet &ps, const SphConfig &c, double h)
{
  return ContinuityTerm{ps.rho.data(), ps.u_div.data(), ps.w_div.data(), ps.gx.data(), ps.gz.data(),
                        ps.drho.data(), c.delta * h * c.sound_speed};
}

/// Calls f(momentum term) with the laminar viscous term compiled in or out.
template <class F>
std::size_t with_momentum(ParticleSet &ps, const SphConfig &c, double h, F &&f)
{
  if (c.kinematic_viscosity > 0) return f(momentum_term<true>(ps, c, h));
  return f(momentum_term<false>(ps, c, h));
}
} // namespace

std::size_t DeltaSphScheme::density_gradient_and_momentum(ParticleSet &ps, const CellGrid &grid) const
{
  return with_kernel(config_.kernel, h_, [&](const auto &K) {
    return with_momentum(ps, config_, h_, [&](const auto &momentum) {
      if (config_.shifting)
        return for_each_fluid_pair(ps, ps.sweep, grid, K, gradient_term(ps), shifting_term(ps, K, config_.dp),
                                   momentum);
      if (config_.delta > 0)
        return for_each_fluid_pair(ps, ps.sweep, grid, K, gradient_term(ps), momentum);
      return for_each_fluid_pair(ps, ps.sweep, grid, K, momentum);
    });
  });
}

std::size_t DeltaSphScheme::continuity(ParticleSet &ps, const CellGrid &grid) const
{
  return with_kernel(config_.kernel, h_, [&](const auto &K) {
    return for_each_fluid_pair(ps, ps.sweep, grid, K, continuity_term(ps, config_, h_));
  });
}

bool DeltaSphScheme::pressure_at(const ParticleSet &ps, const CellGrid &grid, double x, double z,
                                 double ax, double az, double &p, double min_wetted,
                                 double *wetted) const
{
  const bool want_wetted = min_wetted > 0.0 || wetted; // the default does no extra work
  return with_kernel(config_.kernel, h_, [&](const auto &K) {
    double sw = 0, spw = 0, srx = 0, srz = 0, svw = 0, svw_wall = 0;
    grid.for_each_near(ps.x, ps.z, x, z, K.radius, [&](std::uint32_t j, double dx, double dz, double r2) {
      if (ps.kind[j] != ParticleKind::fluid)
        {
          // a dummy wall particle's volume is its lattice cell, mass / rho0 (ghosts mirror fluid)
          if (want_wetted && ps.ghost_of[j] < 0) svw_wall += ps.mass[j] / config_.rho0 * K.W(std::sqrt(r2));
          return;
        }
      const double W = K.W(std::sqrt(r2));
      sw += W;
      if (want_wetted) svw += ps.mass[j] / ps.rho[j] * W;
      spw += ps.p[j] * W;
      srx += ps.rho[j] * dx * W;
      srz += ps.rho[j] * dz * W;
    });
    // The kernel sums to 1 over a covered support: what the walls do not take, the fluid fills.
    // Ghost walls have no particles of their own: there the wall is taken as flat (half the support).
    const bool walls_counted = config_.wall_model == WallModel::dummy || svw_wall > 0.0;
    const double phi = walls_counted ? svw / std::max(1.0 - svw_wall, 1e-6) : 2.0 * svw;
    if (wetted) *wetted = phi;
    if (sw <= 0.0 || phi < min_wetted) { p = 0.0; return false; }
    p = (spw - ax * srx + (-config_.gravity - az) * srz) / sw;
    return true;
  });
}

} // namespace hyflume::sph
