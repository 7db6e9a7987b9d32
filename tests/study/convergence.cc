// The analysis of `spall study` on made-up data with known answers: the
// Richardson extrapolation (equal and unequal spacing ratios), the fitted
// order, and the Pareto front; plus the statistics of `spall ensemble`
// (percentiles, Student's t).
#include <gtest/gtest.h>

#include <spall/study/convergence.h>
#include <spall/study/ensemble.h>

#include <cmath>
#include <vector>

TEST(Convergence, RichardsonRecoversValueAndOrder)
{
  // q = 3 + 0.7 h^p for p = 2 (ratio 2) and p = 1.3 (ratios 1.5, 3).
  for (const auto &[h, p] : std::vector<std::pair<std::vector<double>, double>>{
         {{0.01, 0.02, 0.04}, 2.}, {{0.01, 0.015, 0.045}, 1.3}})
    {
      std::vector<double> q;
      for (const double x : h)
        q.push_back(3 + 0.7 * std::pow(x, p));
      const auto r = Spall::Study::richardson(h, q);
      ASSERT_TRUE(r.has_value());
      EXPECT_NEAR(r->order, p, 1e-8);
      EXPECT_NEAR(r->value, 3, 1e-10);
      EXPECT_NEAR(r->finest_error, 0.7 * std::pow(0.01, p), 1e-10);
    }
  // Oscillating differences: not in the asymptotic range, no extrapolation.
  EXPECT_FALSE(
    Spall::Study::richardson({0.01, 0.02, 0.04}, {3.0, 3.1, 2.9}).has_value());
  // Coarser runs given first are not accepted.
  EXPECT_FALSE(
    Spall::Study::richardson({0.04, 0.02, 0.01}, {3.0, 3.1, 3.3}).has_value());
}



TEST(Convergence, FittedOrderIsTheSlope)
{
  const std::vector<double> h = {0.0025, 0.005, 0.01, 0.02};
  std::vector<double>       e;
  for (const double x : h)
    e.push_back(-4 * std::pow(x, 1.7)); // the sign does not matter
  const auto p = Spall::Study::fitted_order(h, e);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(*p, 1.7, 1e-12);
  EXPECT_FALSE(Spall::Study::fitted_order({0.01}, {1.}).has_value());
}



TEST(Convergence, ParetoFront)
{
  // (cost, error): a, b, d are each best in some trade-off; c is dominated
  // by b (cheaper and more accurate), e by d (as cheap, more accurate).
  const std::vector<double> cost  = {1, 2, 3, 4, 4};
  const std::vector<double> error = {1, 0.5, 0.6, 0.1, 0.2};
  EXPECT_EQ(Spall::Study::pareto_front(cost, error),
            (std::vector<bool>{true, true, false, true, false}));
}



TEST(EnsembleStatistics, PercentilesAndConfidence)
{
  // numpy.percentile([4, 1, 3, 2, 5], [5, 50, 95]) = 1.2, 3, 4.8.
  const auto s = Spall::Study::SampleStatistics::of({4, 1, 3, 2, 5});
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 5);
  EXPECT_NEAR(s.p5, 1.2, 1e-12);
  EXPECT_NEAR(s.p50, 3, 1e-12);
  EXPECT_NEAR(s.p95, 4.8, 1e-12);
  // t(0.975, 4) = 2.776445.
  EXPECT_NEAR(s.ci95_half_width,
              2.776445 * std::sqrt(2.5) / std::sqrt(5.),
              1e-5);
  // Student's t against tables (Abramowitz and Stegun 26.10): to 1e-3.
  const std::vector<std::pair<unsigned int, double>> t = {{5, 2.5706},
                                                          {10, 2.2281},
                                                          {31, 2.0395},
                                                          {120, 1.9799}};
  for (const auto &[nu, value] : t)
    EXPECT_NEAR(Spall::Study::student_t_975(nu), value, 1e-3) << nu;
  EXPECT_EQ(Spall::Study::SampleStatistics::of({}).n, 0u);
}
