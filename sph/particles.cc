#include "sph/particles.h"

#include <algorithm>

namespace hyflume::sph {

const std::vector<double> &ThreadBalance::shares(std::size_t nt)
{
  if (share_.size() != nt)
    {
      share_.assign(nt, 1.0 / static_cast<double>(nt));
      seconds_.assign(nt, 0.0);
    }
  return share_;
}

void ThreadBalance::update()
{
  const std::size_t nt = share_.size();
  if (nt < 2) return;
  double total = 0;
  for (std::size_t t = 0; t < nt; ++t)
    {
      // An empty run or a timer too coarse to tell says nothing: keep the shares.
      if (!(seconds_[t] > 1e-7) || !(share_[t] > 0)) return;
      total += share_[t] / seconds_[t];
    }
  // Half-way toward shares proportional to the rates, and no thread below a tenth of an equal
  // share (a thread held up once by the system must not be starved for many sweeps after).
  const double floor = 0.1 / static_cast<double>(nt);
  double sum = 0;
  for (std::size_t t = 0; t < nt; ++t)
    {
      share_[t] = std::max(floor, 0.5 * share_[t] + 0.5 * (share_[t] / seconds_[t]) / total);
      sum += share_[t];
    }
  for (double &s : share_) s /= sum;
}

void ParticleSet::resize(std::size_t n)
{
  for (auto *v : {&x, &z, &u, &w, &rho, &mass, &xs, &zs, &x_rest, &z_rest, &xs_rest, &zs_rest, &x0, &z0, &p, &vol, &prho2, &prho2_push, &uv, &wv, &u_div, &w_div, &ax, &az, &drho,
                  &gx, &gz, &xsph_u, &xsph_w, &lambda, &shift_x, &shift_z, &wall_u, &wall_w, &wall_ax, &wall_az})
    v->resize(n, 0.0);
  kind.resize(n, ParticleKind::fluid);
  fluid.resize(n, 1.0);
  id.resize(n, 0);
  body.resize(n, -1);
  ghost_of.resize(n, -1);
  ghost_mirror.resize(n, 0);
}

std::size_t ParticleSet::add(ParticleKind k, double px, double pz, double pu, double pw, double prho,
                             double m)
{
  const std::size_t i = size();
  resize(i + 1);
  kind[i] = k;
  fluid[i] = k == ParticleKind::fluid ? 1.0 : 0.0;
  x[i] = px;
  z[i] = pz;
  u[i] = pu;
  w[i] = pw;
  uv[i] = u_div[i] = pu;
  wv[i] = w_div[i] = pw;
  rho[i] = prho;
  mass[i] = m;
  id[i] = static_cast<std::uint32_t>(i);
  xs[i] = xs_rest[i] = px;
  zs[i] = zs_rest[i] = pz;
  x_rest[i] = px;
  z_rest[i] = pz;
  return i;
}

void ParticleSet::count_kinds()
{
  n_fluid = static_cast<std::size_t>(std::count(kind.begin(), kind.end(), ParticleKind::fluid));
  n_wall = size() - n_fluid;
}

namespace {
template <class T>
void permute(std::vector<T> &v, const std::vector<std::uint32_t> &perm, std::vector<T> &tmp)
{
  tmp.resize(v.size());
  const std::size_t n = perm.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    tmp[i] = v[perm[i]];
  v.swap(tmp);
}
} // namespace

void ParticleSet::reorder(const std::vector<std::uint32_t> &perm)
{
  // Only the state that lives across steps moves; derived fields are recomputed before use.
  // The pressure moves too, though each step recomputes it: the probes and snapshots of a step
  // that ends in a sort (a spill taken out, a checkpoint) read it after the sort.
  for (auto *v : {&x, &z, &u, &w, &rho, &mass, &fluid, &xs, &zs, &x_rest, &z_rest, &xs_rest, &zs_rest,
                  &drho, &xsph_u, &xsph_w, &lambda, &wall_u, &wall_w, &wall_ax, &wall_az, &p})
    permute(*v, perm, scratch_);
  std::vector<ParticleKind> tk;
  permute(kind, perm, tk);
  std::vector<std::uint32_t> ti;
  permute(id, perm, ti);
  std::vector<std::int32_t> tb;
  permute(body, perm, tb);
  permute(ghost_of, perm, tb);
  std::vector<std::uint8_t> tm;
  permute(ghost_mirror, perm, tm);
}

} // namespace hyflume::sph
