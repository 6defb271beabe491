#include "sph/geometry.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace hyflume::sph {

int SphConfig::layers() const
{
  if (wall_layers > 0) return wall_layers;
  return static_cast<int>(std::ceil(support_radius() / dp - 1e-9));
}

Box domain_box(const SphConfig &c)
{
  const double t = c.layers() * c.dp;
  const double top = c.tank_closed_top ? c.tank_height + t + c.dp
                                       : c.tank_height + std::max(0.5 * c.tank_height, 4 * t);
  Box b{-t - c.dp, -t - c.dp, c.tank_length + t + c.dp, top};
  if (!c.tank_motion) return b;
  // A moving tank: the union of its boxes over the run (corners sampled along the motion).
  Box u{1e300, 1e300, -1e300, -1e300};
  const int n = 4000;
  const double horizon = c.motion_horizon > 0 ? c.motion_horizon : 0;
  for (int k = 0; k <= n; ++k)
    {
      const RigidState s = c.tank_motion->at(horizon * k / n);
      for (double cx : {b.xmin, b.xmax})
        for (double cz : {b.zmin, b.zmax})
          {
            double x, z;
            s.place(cx, cz, c.tank_pivot_x, c.tank_pivot_z, x, z);
            u.xmin = std::min(u.xmin, x);
            u.xmax = std::max(u.xmax, x);
            u.zmin = std::min(u.zmin, z);
            u.zmax = std::max(u.zmax, z);
          }
    }
  return u;
}

namespace {
/// Positions (k + 1/2) d along [a, b] with d close to dp dividing b - a exactly.
std::vector<double> lattice_1d(double a, double b, double dp)
{
  const int n = std::max(1, static_cast<int>(std::lround((b - a) / dp)));
  const double d = (b - a) / n;
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k)
    v[k] = a + (k + 0.5) * d;
  return v;
}
} // namespace

ParticleSet build_particles(const SphConfig &c, const TaitEquationOfState &eos)
{
  ParticleSet ps;
  const double dp = c.dp;

  // Fluid blocks on a lattice (spacing adjusted to tile each block exactly).
  struct Lattice { double x, z, dx, dz; };
  std::vector<Lattice> fluid;
  for (const Rectangle &b : c.fluid_blocks)
    {
      const auto xs = lattice_1d(b.x0, b.x1, dp), zs = lattice_1d(b.z0, b.z1, dp);
      const double dx = (b.x1 - b.x0) / xs.size(), dz = (b.z1 - b.z0) / zs.size();
      for (double zz : zs)
        for (double xx : xs)
          if (!c.fluid_region || c.fluid_region(xx, zz))
            fluid.push_back({xx, zz, dx, dz});
    }
  // Hydrostatic initial state that is in discrete equilibrium from the first step: each particle
  // carries the mass rho0 dx dz of its lattice cell, its pressure is the weight of the water above
  // it (p = g sum m/dx, half of its own), its density follows from the equation of state, and
  // each column is compressed so that the particle volumes m/rho tile it without gaps. The water
  // then weighs exactly rho0 g V and sits at rest at its compressed level.
  std::map<long, std::vector<std::size_t>> columns;
  for (std::size_t k = 0; k < fluid.size(); ++k)
    columns[std::lround(fluid[k].x / (0.25 * dp))].push_back(k);
  std::vector<double> pressure(fluid.size(), 0.0), density(fluid.size(), c.rho0);
  for (auto &[key, members] : columns)
    {
      std::sort(members.begin(), members.end(),
                [&](std::size_t a, std::size_t b) { return fluid[a].z > fluid[b].z; });
      double above = 0; // weight per unit width of the water above [Pa]
      for (std::size_t k : members)
        {
          const double own = c.rho0 * fluid[k].dz * c.gravity;
          pressure[k] = c.hydrostatic_initial_pressure ? above + 0.5 * own : 0.0;
          above += own;
          density[k] = eos.density(pressure[k]);
        }
      if (!c.hydrostatic_initial_pressure) continue;
      // Compress contiguous runs of the column, anchored at their lower edge.
      std::size_t r = members.size();
      while (r > 0)
        {
          std::size_t first = r - 1; // lowest particle of the run (members sorted top-down)
          std::size_t top = first;
          while (top > 0 && std::abs(fluid[members[top - 1]].z - fluid[members[top]].z -
                                     0.5 * (fluid[members[top - 1]].dz + fluid[members[top]].dz)) <
                              1e-9 * dp)
            --top;
          double edge = fluid[members[first]].z - 0.5 * fluid[members[first]].dz;
          for (std::size_t m = first + 1; m-- > top;)
            {
              Lattice &f = fluid[members[m]];
              const double h = f.dz * c.rho0 / density[members[m]];
              f.z = edge + 0.5 * h;
              edge += h;
            }
          r = top;
        }
    }
  for (std::size_t k = 0; k < fluid.size(); ++k)
    {
      const Lattice &f = fluid[k];
      double u0 = 0, w0 = 0;
      if (c.initial_velocity) c.initial_velocity(f.x, f.z, u0, w0);
      const std::size_t i =
        ps.add(ParticleKind::fluid, f.x, f.z, u0, w0, density[k], c.rho0 * f.dx * f.dz);
      ps.p[i] = pressure[k];
    }

  // Tank walls: lattice rows outside [0, L] x [0, H].
  const int nl = c.layers();
  const double L = c.tank_length, H = c.tank_height;
  std::vector<double> xs, zs;
  std::vector<double> dxs, dzs;
  for (int k = nl - 1; k >= 0; --k) { xs.push_back(-(k + 0.5) * dp); dxs.push_back(dp); }
  for (double v : lattice_1d(0, L, dp)) { xs.push_back(v); dxs.push_back(L / std::lround(L / dp)); }
  for (int k = 0; k < nl; ++k) { xs.push_back(L + (k + 0.5) * dp); dxs.push_back(dp); }
  for (int k = nl - 1; k >= 0; --k) { zs.push_back(-(k + 0.5) * dp); dzs.push_back(dp); }
  for (double v : lattice_1d(0, H, dp)) { zs.push_back(v); dzs.push_back(H / std::lround(H / dp)); }
  if (c.tank_closed_top)
    for (int k = 0; k < nl; ++k) { zs.push_back(H + (k + 0.5) * dp); dzs.push_back(dp); }
  // (With ghost walls the tank has no dummy layers: Simulation mirrors the fluid instead.)
  if (c.wall_model == WallModel::dummy)
  for (std::size_t jz = 0; jz < zs.size(); ++jz)
    for (std::size_t jx = 0; jx < xs.size(); ++jx)
      {
        const double xx = xs[jx], zz = zs[jz];
        const bool inside = xx > 0 && xx < L && zz > 0 && zz < H;
        if (inside) continue;
        const std::size_t i =
          ps.add(ParticleKind::wall, xx, zz, 0, 0, c.rho0, c.rho0 * dxs[jx] * dzs[jz]);
        ps.body[i] = 0;
        ps.xs[i] = ps.xs_rest[i] = std::clamp(xx, 0.0, L);
        ps.zs[i] = ps.zs_rest[i] = c.tank_closed_top ? std::clamp(zz, 0.0, H) : std::max(zz, 0.0);
      }
  // Wavemaker paddle: a plate of dummy particles behind the face x = x0 (body 1), from the bottom
  // (piston) or from the hinge (flap) to the top of the tank; a flap stands on a fixed pedestal
  // (part of the tank, body 0) below the hinge.
  if (c.wavemaker.type != WavemakerType::none)
    {
      const double x0 = c.wavemaker.x0;
      const double zh = c.wavemaker.type == WavemakerType::flap ? c.wavemaker.hinge_z : 0.0;
      for (double zz : lattice_1d(0, H, dp))
        for (int k = 0; k < nl; ++k)
          {
            const double xx = x0 - (k + 0.5) * dp;
            const std::size_t i = ps.add(ParticleKind::wall, xx, zz, 0, 0, c.rho0,
                                         c.rho0 * dp * H / std::lround(H / dp));
            ps.body[i] = zz < zh ? 0 : 1;
            ps.xs[i] = ps.xs_rest[i] = x0;
            ps.zs[i] = ps.zs_rest[i] = zz;
          }
    }
  ps.count_kinds();
  return ps;
}

} // namespace hyflume::sph
