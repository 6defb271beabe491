// Feasibility benchmark: the two fluid sweeps of the SPH step with their pair arithmetic in single
// precision, against the double-precision sweeps of sph/interactions.h, on the frozen Zhou state
// (AVX-512 builds only; docs/performance.md, "Stop 20").
//
// The float sweeps select each particle's neighbours exactly as the double ones do
// (select_within on the double positions), pad the list to 16 with the particle itself, load 16
// neighbours' 32-byte float records per vector (x, z relative to the tank corner, +-V, rho - rho0
// and four more fields), transpose them in registers and accumulate in 16 float lanes; each
// particle's lanes are summed in double. Threads take contiguous runs with fed-back shares, as in
// the double sweeps. The program prints the medians of both versions, timed in turn, and how far
// the float rates are from the double ones (relative L2 over the fluid): the continuity sweep's
// density rate and the momentum sweep's pressure + viscous acceleration. The float momentum sweep
// computes the same sums as the double one (density gradient, shifting, momentum with the laminar
// term and XSPH); only the acceleration is compared. Nothing of it is used by hyflume: it measures
// what single precision would gain before the solver is changed. Its float terms are hand copies
// of those of sph/interactions.h (which take double scalars and cannot be instantiated with float
// lanes as they are); a change to a term there must be made here too, or the comparison of the
// rates printed at the end shows it.
//
//   build/bench/single_precision_sweeps [--spacing 0.005] [--at 0.5] [--reps 40] [--threads 2]
//   (bad options: exit code 2 with CLI11's message)
#include "bench/frozen_zhou.h"
#include "sph/interactions.h"

#include <CLI/CLI.hpp>

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#if defined(__AVX512F__)
// GCC 12 warns that the unused upper lanes of its AVX-512 intrinsics' internal temporaries are
// uninitialised (a false positive; sph/interactions.h uses masked forms instead, which here cost
// an extra shuffle per record pair).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
namespace {
using namespace hyflume::sph;
using hyflume::bench::FrozenState;

typedef float vf __attribute__((vector_size(64))); // 16 floats
vf from(__m512 a)
{
  vf r;
  std::memcpy(&r, &a, sizeof r);
  return r;
}
__m512 to(vf a)
{
  __m512 r;
  std::memcpy(&r, &a, sizeof r);
  return r;
}
/// The 16 lanes summed in double (vector adds: a scalar loop over the lanes cost a fifth of the
/// float momentum sweep).
double lane_sum(vf s)
{
  const __m512 m = to(s);
  return _mm512_reduce_add_pd(_mm512_add_pd(_mm512_cvtps_pd(_mm512_castps512_ps256(m)),
                                            _mm512_cvtps_pd(_mm512_extractf32x8_ps(m, 1))));
}

/// Loads the 16 records rec[j[0..15]] (8 floats each) transposed: lane l of f[k] is field k of
/// record j[l]. Records l and l + 8 share a register (low and high half); in-lane unpacks and
/// shuffles transpose each 128-bit block, two-source permutes gather the blocks: 8 inserts and
/// 24 shuffles for 16 records (the double sweeps: 8 inserts and 24 shuffles for 8).
inline void load_transposed16(const float *rec, const std::uint32_t *j, __m512 f[8])
{
  __m512 a[8], t[8], u[8];
  for (int m = 0; m < 8; ++m)
    a[m] = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_load_ps(rec + 8 * std::size_t(j[m]))),
                              _mm256_load_ps(rec + 8 * std::size_t(j[m + 8])), 1);
  for (int p = 0; p < 4; ++p)
    {
      t[2 * p] = _mm512_unpacklo_ps(a[2 * p], a[2 * p + 1]);
      t[2 * p + 1] = _mm512_unpackhi_ps(a[2 * p], a[2 * p + 1]);
    }
  for (int q = 0; q < 2; ++q)
    {
      u[4 * q + 0] = _mm512_shuffle_ps(t[4 * q + 0], t[4 * q + 2], 0x44);
      u[4 * q + 1] = _mm512_shuffle_ps(t[4 * q + 0], t[4 * q + 2], 0xEE);
      u[4 * q + 2] = _mm512_shuffle_ps(t[4 * q + 1], t[4 * q + 3], 0x44);
      u[4 * q + 3] = _mm512_shuffle_ps(t[4 * q + 1], t[4 * q + 3], 0xEE);
    }
  const __m512i lo = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
  const __m512i hi = _mm512_setr_epi32(4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
  for (int k = 0; k < 4; ++k)
    {
      f[k] = _mm512_permutex2var_ps(u[k], lo, u[k + 4]);
      f[k + 4] = _mm512_permutex2var_ps(u[k], hi, u[k + 4]);
    }
}

/// 8 floats per particle, 32-byte aligned.
class FloatRecords
{
public:
  float *line(std::size_t i) { return data_ + 8 * i; }
  const float *data() const { return data_; }
  void resize(std::size_t n)
  {
    storage_.assign(8 * n + 8, 0.f);
    const auto addr = reinterpret_cast<std::uintptr_t>(storage_.data());
    data_ = storage_.data() + ((32 - addr % 32) % 32) / sizeof(float);
  }

private:
  std::vector<float> storage_;
  float *data_ = nullptr;
};

/// Calls body(i, list, padded) for every fluid particle i: its neighbours within R selected as the
/// double sweeps select them, padded with i to a multiple of 16. Threads take contiguous runs
/// of the fed-back shares in `balance`. Returns the number of pairs.
template <class Body>
std::size_t for_each_neighbour_list(const FrozenState &s, double R, ThreadBalance &balance, Body &&body)
{
  const ParticleSet &ps = s.ps;
  const std::size_t n = ps.size();
  const double R2 = R * R, *x = ps.x.data(), *z = ps.z.data();
  std::vector<std::size_t> part;
  std::size_t pairs = 0;
#pragma omp parallel reduction(+ : pairs)
  {
#pragma omp single
    part = kind_partition(ps.kind.data(), n, ParticleKind::fluid, balance.shares(std::size_t(omp_get_num_threads())));
    const std::size_t t = std::size_t(omp_get_thread_num());
    const double started = omp_get_wtime();
    std::vector<std::uint32_t> list(1024);
    for (std::size_t i = part[t]; i < part[t + 1]; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid) continue;
        std::size_t c = 0;
        s.grid.for_each_candidate_range(x[i], z[i], [&](std::uint32_t lo, std::uint32_t hi) {
          if (c + (hi - lo) + 16 > list.size()) list.resize(2 * (c + (hi - lo) + 16));
          c = select_within(x, z, lo, hi, x[i], z[i], R2, std::uint32_t(i), list.data(), c);
        });
        pairs += c;
        const std::size_t padded = (c + 15) & ~std::size_t(15);
        std::fill(list.begin() + std::ptrdiff_t(c), list.begin() + std::ptrdiff_t(padded), std::uint32_t(i));
        body(i, list.data(), padded);
      }
    balance.record(t, omp_get_wtime() - started);
  }
  balance.update();
  return pairs;
}

/// The Wendland C2 kernel's F = W'/r and W in float (sph/kernels.h, WendlandC2).
struct FloatWendland
{
  float inv_h, half_inv_h, c_F, alpha;
  explicit FloatWendland(const WendlandC2 &K)
    : inv_h(float(K.inv_h)), half_inv_h(float(0.5 * K.inv_h)), c_F(float(-5.0 * K.alpha * K.inv_h * K.inv_h)),
      alpha(float(K.alpha))
  {}
  void values(vf r2, vf &F, vf &W) const
  {
    const vf r = from(_mm512_sqrt_ps(to(r2)));
    const vf t = 1.f - half_inv_h * r, t2 = t * t;
    F = c_F * t2 * t;
    W = alpha * t2 * t2 * (2.f * inv_h * r + 1.f);
  }
};

/// 16 pairs of particle i: the neighbours' transposed records (f[k]: field k), the geometry, the
/// kind and the kernel.
struct FloatPairs
{
  __m512 f[8];
  vf dx, dz, r2, fluid, vol, F, W;
  vf field(int k) const { return from(f[k]); }
};

/// Calls body(pairs) for each vector of 16 pairs of particle i, whose neighbours are j[0..m).
template <class Body>
void for_each_pair_vector(const FloatRecords &rec, std::size_t i, const std::uint32_t *j, std::size_t m,
                          const FloatWendland &kernel, Body &&body)
{
  const float *li = rec.data() + 8 * i;
  const vf xi = vf{} + li[0], zi = vf{} + li[1];
  FloatPairs p;
  for (std::size_t k = 0; k < m; k += 16)
    {
      load_transposed16(rec.data(), j + k, p.f);
      p.dx = xi - p.field(0);
      p.dz = zi - p.field(1);
      p.r2 = p.dx * p.dx + p.dz * p.dz;
      const __mmask16 fl = _mm512_cmp_ps_mask(p.f[2], _mm512_setzero_ps(), _CMP_GT_OQ);
      p.fluid = from(_mm512_maskz_mov_ps(fl, _mm512_set1_ps(1.f)));
      p.vol = from(_mm512_abs_ps(p.f[2]));
      kernel.values(p.r2, p.F, p.W);
      body(p, k);
    }
}

/// Writes every particle's float record: x, z relative to the tank corner, +-V (negative for a
/// wall particle), rho - rho0, then the four fields of `rest`.
void fill_records(const ParticleSet &ps, const SphConfig &c, std::array<const double *, 4> rest, FloatRecords &rec)
{
  const std::size_t n = ps.size();
  const Box box = domain_box(c);
  rec.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    {
      float *l = rec.line(i);
      l[0] = float(ps.x[i] - box.xmin);
      l[1] = float(ps.z[i] - box.zmin);
      l[2] = float(ps.kind[i] == ParticleKind::fluid ? ps.vol[i] : -ps.vol[i]);
      l[3] = float(ps.rho[i] - c.rho0);
      for (int f = 0; f < 4; ++f) l[4 + f] = float(rest[std::size_t(f)][i]);
    }
}

/// Continuity (sph/interactions.h, ContinuityTerm) in float; writes drho.
std::size_t continuity_float(const FrozenState &s, const SphConfig &c, const WendlandC2 &K, FloatRecords &rec,
                             ThreadBalance &balance, std::vector<double> &drho)
{
  const ParticleSet &ps = s.ps;
  const std::size_t n = ps.size();
  fill_records(ps, c, {ps.u_div.data(), ps.w_div.data(), ps.gx.data(), ps.gz.data()}, rec);
  const FloatWendland W(K);
  const float diffusion = float(c.delta * K.h * c.sound_speed), rho0 = float(c.rho0);
  drho.assign(n, 0.0);
  return for_each_neighbour_list(s, K.radius, balance, [&](std::size_t i, const std::uint32_t *j, std::size_t m) {
    const float *li = rec.data() + 8 * i;
    const float rri = li[3], ui = li[4], wi = li[5], gxi = li[6], gzi = li[7];
    vf sum{};
    for_each_pair_vector(rec, i, j, m, W, [&](const FloatPairs &p, std::size_t) {
      // A wall neighbour takes the gradient of i (ContinuityTerm).
      const vf gsx = gxi + p.fluid * p.field(6) + (1.f - p.fluid) * gxi;
      const vf gsz = gzi + p.fluid * p.field(7) + (1.f - p.fluid) * gzi;
      const vf psi = -2.f * (p.field(3) - rri) - (gsx * p.dx + gsz * p.dz);
      const vf div = (ui - p.field(4)) * p.dx + (wi - p.field(5)) * p.dz;
      sum += p.vol * ((rho0 + p.field(3)) * div + diffusion * psi) * p.F;
    });
    drho[i] = lane_sum(sum);
  });
}

/// The momentum sweep's 11 sums per particle: the density gradient's 5, the shifting's 2, the
/// acceleration (pressure + viscous, no gravity) and the XSPH correction.
constexpr std::size_t momentum_sums = 11, sum_ax = 7, sum_az = 8;

/// Density gradient + shifting + momentum with the laminar term (sph/interactions.h) in float;
/// writes every particle's momentum_sums sums (all of them, so that none is optimised away).
std::size_t momentum_float(const FrozenState &s, const SphConfig &c, const WendlandC2 &K, FloatRecords &rec,
                           std::vector<float> &wv, ThreadBalance &balance, std::vector<double> &sums)
{
  const ParticleSet &ps = s.ps;
  const std::size_t n = ps.size();
  fill_records(ps, c, {ps.u.data(), ps.w.data(), ps.prho2.data(), ps.uv.data()}, rec);
  wv.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) wv[i] = float(ps.wv[i]);
  const FloatWendland W(K);
  const double h = K.h;
  const float eta2 = float(0.01 * h * h), ac = float(c.alpha * c.sound_speed), beta = float(c.beta), hf = float(h);
  const float nu4 = float(4 * c.kinematic_viscosity), xsph2 = float(2 * c.xsph_epsilon), rho0 = float(c.rho0);
  const float inv_w_dp = float(1.0 / K.W(c.dp));
  sums.assign(momentum_sums * n, 0.0);
  return for_each_neighbour_list(s, K.radius, balance, [&](std::size_t i, const std::uint32_t *j, std::size_t m) {
    const float rri = rec.data()[8 * i + 3], ri = float(ps.rho[i]), ui = float(ps.u[i]), wi = float(ps.w[i]);
    const float uvi = float(ps.uv[i]), wvi = float(ps.wv[i]), pi = float(ps.prho2[i]), pushi = float(ps.prho2_push[i]);
    vf sum[momentum_sums] = {};
    for_each_pair_vector(rec, i, j, m, W, [&](const FloatPairs &p, std::size_t k) {
      const vf rr = p.field(3), rj = rho0 + rr, uj = p.field(4), wj = p.field(5), uvj = p.field(7);
      // The viscous w of wall lanes only (a fluid neighbour's is its w), as the double sweep.
      vf wvj = wj;
      const __mmask16 walls = _mm512_cmp_ps_mask(to(p.fluid), _mm512_setzero_ps(), _CMP_EQ_OQ);
      if (walls) wvj = from(_mm512_mask_i32gather_ps(to(wj), walls, _mm512_loadu_si512(j + k), wv.data(), 4));
      // Density gradient (DensityGradientTerm).
      const vf vF = p.vol * p.F;
      sum[0] -= vF * p.dx * p.dx;
      sum[1] -= vF * p.dx * p.dz;
      sum[2] -= vF * p.dz * p.dz;
      const vf d = (rr - rri) * vF;
      sum[3] += d * p.dx;
      sum[4] += d * p.dz;
      // Shifting (ShiftingTerm).
      const vf q = p.W * inv_w_dp, q2 = q * q, cs = (1.f + 0.2f * q2 * q2) * vF;
      sum[5] += cs * p.dx;
      sum[6] += cs * p.dz;
      // Momentum (MomentumTerm<true>).
      const vf mj = p.vol * rj;
      const vf pij = p.field(6) + p.fluid * pi + (1.f - p.fluid) * pushi;
      const vf inv_rr = 1.f / (p.r2 + eta2), inv_rs = 1.f / (ri + rj);
      const vf udx = ui - uj, wdz = wi - wj, dot = udx * p.dx + wdz * p.dz;
      const vf mu = hf * (dot < 0.f ? dot : vf{}) * inv_rr;
      const vf PI = (-ac * mu + beta * mu * mu) * 2.f * inv_rs;
      const vf coeff = -mj * (pij + PI) * p.F;
      const vf visc = nu4 * mj * inv_rs * p.F * p.r2 * inv_rr;
      sum[sum_ax] += coeff * p.dx + visc * (uvi - uvj);
      sum[sum_az] += coeff * p.dz + visc * (wvi - wvj);
      const vf cx = xsph2 * p.fluid * mj * inv_rs * p.W;
      sum[9] -= cx * udx;
      sum[10] -= cx * wdz;
    });
    for (std::size_t q = 0; q < momentum_sums; ++q) sums[momentum_sums * i + q] = lane_sum(sum[q]);
  });
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Relative L2 distance over the fluid of the float values a(i) from the double ones b(i), each a
/// vector of components.
template <class A, class B>
double relative_l2(const ParticleSet &ps, A &&a, B &&b)
{
  double num = 0, den = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::fluid)
      {
        const std::vector<double> va = a(i), vb = b(i);
        for (std::size_t k = 0; k < va.size(); ++k)
          {
            num += (va[k] - vb[k]) * (va[k] - vb[k]);
            den += vb[k] * vb[k];
          }
      }
  return std::sqrt(num / den);
}
} // namespace
#pragma GCC diagnostic pop
#endif

int main(int argc, char **argv)
{
  double dp = 0.005, at = 0.5;
  int reps = 40, threads = 2;
  CLI::App app{"Single- against double-precision pair arithmetic of the SPH sweeps, on a frozen Zhou state"};
  app.add_option("--spacing", dp, "particle spacing [m] (H = 0.6 m)")->check(CLI::Range(0.002, 0.1));
  app.add_option("--at", at, "time of the frozen state [s]")->check(CLI::Range(0.0, 2.0));
  app.add_option("--reps", reps, "timed repetitions of each version")->check(CLI::Range(1, 100000));
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  try
    {
      app.parse(argc, argv);
    }
  catch (const CLI::ParseError &e)
    {
      return app.exit(e) == 0 ? 0 : 2;
    }
#if defined(__AVX512F__)
  omp_set_num_threads(threads);
  const SphConfig c = hyflume::bench::zhou_config(dp);
  if (c.kernel != KernelType::wendland_c2 || c.kinematic_viscosity <= 0 || !c.shifting)
    {
      std::fprintf(stderr, "single_precision_sweeps: written for the Wendland C2 kernel, laminar viscosity and shifting\n");
      return 1;
    }
  Simulation sim(c);
  while (sim.time() < at) sim.step();
  FrozenState s(sim, c, 2);
  const WendlandC2 K(sim.scheme().smoothing_length());
  std::printf("Zhou dam break, dp = %g m, state at t = %.3f s: %zu fluid + %zu wall particles, %d threads\n", dp,
              sim.time(), s.ps.n_fluid, s.ps.n_wall, threads);

  FloatRecords rec;
  std::vector<float> wv;
  ThreadBalance balance; // one set of shares for both sweeps, as in the solver
  std::vector<double> drho, sums;
  std::vector<double> t_md, t_mf, t_cd, t_cf;
  auto seconds = [](auto &&f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::size_t pairs_d = 0, pairs_f = 0;
  for (int r = -3; r < reps; ++r)
    {
      const double md = seconds([&] { pairs_d = sim.scheme().density_gradient_and_momentum(s.ps, s.grid); });
      const double mf = seconds([&] { pairs_f = momentum_float(s, c, K, rec, wv, balance, sums); });
      const double cd = seconds([&] { sim.scheme().continuity(s.ps, s.grid); });
      const double cf = seconds([&] { continuity_float(s, c, K, rec, balance, drho); });
      if (r < 0) continue;
      t_md.push_back(md);
      t_mf.push_back(mf);
      t_cd.push_back(cd);
      t_cf.push_back(cf);
    }
  if (pairs_d != pairs_f)
    {
      std::fprintf(stderr, "single_precision_sweeps: %zu pairs in double, %zu in float\n", pairs_d, pairs_f);
      return 1;
    }
  const double nf = double(s.ps.n_fluid) * 1e-9;
  std::printf("medians, ns per fluid particle: momentum sweep double %.1f, float %.1f; continuity sweep double %.1f, float %.1f\n",
              median(t_md) / nf, median(t_mf) / nf, median(t_cd) / nf, median(t_cf) / nf);
  const ParticleSet &ps = s.ps;
  const double rate = relative_l2(ps, [&](std::size_t i) { return std::vector<double>{drho[i]}; },
                                  [&](std::size_t i) { return std::vector<double>{ps.drho[i]}; });
  // The double sweep's az includes gravity (MomentumTerm::finish).
  const double accel = relative_l2(
      ps, [&](std::size_t i) { return std::vector<double>{sums[momentum_sums * i + sum_ax], sums[momentum_sums * i + sum_az]}; },
      [&](std::size_t i) { return std::vector<double>{ps.ax[i], ps.az[i] + c.gravity}; });
  std::printf("float against double, relative L2 over the fluid: density rate %.2e, pressure + viscous acceleration %.2e\n",
              rate, accel);
  return 0;
#else
  (void)dp;
  (void)at;
  (void)reps;
  (void)threads;
  std::fprintf(stderr, "single_precision_sweeps: needs an AVX-512 build\n");
  return 1;
#endif
}
