// The thread shares of the sweeps: kind_partition honours them, ThreadBalance moves them to the
// threads' measured rates, and for_each_balanced_run visits every particle of the kind once.
#include "sph/interactions.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <random>

using namespace hyflume::sph;

namespace {

std::vector<ParticleKind> random_kinds(std::size_t n, double wall_fraction, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<ParticleKind> kind(n);
  for (auto &k : kind) k = u01(gen) < wall_fraction ? ParticleKind::wall : ParticleKind::fluid;
  return kind;
}

} // namespace

TEST(ThreadBalance, PartitionHoldsTheShares)
{
  const auto kind = random_kinds(10000, 0.3, 4);
  std::size_t total = 0;
  for (auto k : kind) total += k == ParticleKind::fluid;
  const std::vector<double> share{0.1, 0.25, 0.65};
  const auto part = kind_partition(kind.data(), kind.size(), ParticleKind::fluid, share);
  ASSERT_EQ(part.size(), 4u);
  EXPECT_EQ(part.front(), 0u);
  EXPECT_EQ(part.back(), kind.size());
  for (std::size_t t = 0; t < share.size(); ++t)
    {
      ASSERT_LE(part[t], part[t + 1]);
      std::size_t count = 0;
      for (std::size_t i = part[t]; i < part[t + 1]; ++i) count += kind[i] == ParticleKind::fluid;
      EXPECT_NEAR(static_cast<double>(count), share[t] * static_cast<double>(total), 1.0) << "run " << t;
    }
}

TEST(ThreadBalance, SharesMoveToTheMeasuredRates)
{
  // Thread 0 runs twice as fast as thread 1 on uniform work: the shares go to 2/3 and 1/3.
  ThreadBalance b;
  const double speed[2] = {2.0, 1.0};
  for (int sweep = 0; sweep < 30; ++sweep)
    {
      const auto &s = b.shares(2);
      for (std::size_t t = 0; t < 2; ++t) b.record(t, s[t] / speed[t]);
      b.update();
    }
  EXPECT_NEAR(b.shares(2)[0], 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(b.shares(2)[1], 1.0 / 3.0, 1e-6);
  // A thread held up once (1000 times slower) loses share, but never below a tenth of an equal share.
  b.record(0, b.shares(2)[0] / 2.0);
  b.record(1, 1000.0);
  b.update();
  EXPECT_GE(b.shares(2)[1], 0.1 / 2.0 / 1.01);
  EXPECT_NEAR(b.shares(2)[0] + b.shares(2)[1], 1.0, 1e-12);
  // A timing of zero (an empty run) leaves the shares as they are.
  const double before = b.shares(2)[0];
  b.record(0, 0.0);
  b.record(1, 1.0);
  b.update();
  EXPECT_EQ(b.shares(2)[0], before);
  // Another team size starts from equal shares.
  EXPECT_EQ(b.shares(3), std::vector<double>(3, 1.0 / 3.0));
}

TEST(ThreadBalance, RunsVisitEveryParticleOfTheKindOnce)
{
  const auto kind = random_kinds(5000, 0.2, 5);
  ThreadBalance b;
  std::vector<int> visits(kind.size(), 0);
  std::size_t expected = 0;
  for (auto k : kind) expected += k == ParticleKind::wall;
  for (int sweep = 0; sweep < 5; ++sweep)
    {
      std::vector<int> threads_with_work(static_cast<std::size_t>(omp_get_max_threads()), 0);
      const std::size_t counted = for_each_balanced_run(kind.data(), kind.size(), ParticleKind::wall, b,
                                                        [&](std::size_t first, std::size_t last) {
                                                          std::size_t c = 0;
                                                          for (std::size_t i = first; i < last; ++i)
                                                            if (kind[i] == ParticleKind::wall)
                                                              {
                                                                ++visits[i];
                                                                ++c;
                                                              }
                                                          threads_with_work[static_cast<std::size_t>(omp_get_thread_num())] = c > 0;
                                                          return c;
                                                        });
      EXPECT_EQ(counted, expected);
      for (int w : threads_with_work) EXPECT_EQ(w, 1) << "a thread of the team got no particles";
    }
  for (std::size_t i = 0; i < kind.size(); ++i) EXPECT_EQ(visits[i], kind[i] == ParticleKind::wall ? 5 : 0);
}
