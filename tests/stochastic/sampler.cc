// The sampler of `spall ensemble` (no runs): the distributions' quantiles
// against their cumulative distribution functions, Kolmogorov-Smirnov at
// the 1 % level on 1,000 Monte Carlo draws per distribution (and a shifted
// reference that the same test must reject), the Latin hypercube's strata,
// sample i a function of (seed, i) only, and the refusals of bad input;
// the random fields' correlation length and one-point distribution.
#include <gtest/gtest.h>

#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>
#include <spall/stochastic/distribution.h>
#include <spall/stochastic/parameters.h>
#include <spall/stochastic/random_field.h>
#include <spall/stochastic/sampler.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  using Spall::Stochastic::Distribution;
  using Spall::Stochastic::Sampler;
  using Spall::Stochastic::Sampling;

  /**
   * The Kolmogorov-Smirnov statistic sup |F_n(x) - F(x)| of @p values
   * against @p cdf.
   */
  double
  ks_statistic(std::vector<double>                        values,
               const std::function<double(const double)> &cdf)
  {
    std::sort(values.begin(), values.end());
    const double n = values.size();
    double       d = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
      {
        const double f = cdf(values[i]);
        d              = std::max({d, (i + 1) / n - f, f - i / n});
      }
    return d;
  }

  /**
   * The critical value of the statistic at the 1 % level for n draws:
   * the asymptotic 1.6276 / sqrt(n) (Kolmogorov's distribution; at n =
   * 1000 it is within 0.5 % of the exact one).
   */
  double
  ks_critical_1_percent(const std::size_t n)
  {
    return 1.6276 / std::sqrt(static_cast<double>(n));
  }

  /** The first @p n Monte Carlo draws of parameter 0 of @p d. */
  std::vector<double>
  draws(const Distribution &d, const unsigned int n, const std::uint64_t seed)
  {
    const Sampler       sampler(seed, n, 1, Sampling::monte_carlo);
    std::vector<double> values;
    for (unsigned int i = 0; i < n; ++i)
      values.push_back(d.quantile(sampler.point(i)[0]));
    return values;
  }

  const std::vector<std::string> distributions = {
    "normal(434, 5)",
    "lognormal(3.53e6, 0.18)",
    "uniform(-2, 3)",
    "weibull(4e6, 12)",
    "truncated(normal(0, 1), -0.5, 2)",
    "truncated(lognormal(90, 0.3), 60, 200)"};
} // namespace



TEST(Sampler, InverseNormalCdfInvertsErfc)
{
  // Through the lower tail and into the upper one: Acklam's approximation
  // (1e-9) is refined to about machine precision by the Halley step. Beyond
  // x = 5 a double u near 1 no longer holds 1 - u to better than 1e-16
  // absolute, so x itself is not defined more finely than that allows.
  for (double x = -8; x <= 5; x += 0.125)
    {
      const double u = 0.5 * std::erfc(-x / std::sqrt(2.));
      EXPECT_NEAR(Spall::Stochastic::inverse_normal_cdf(u),
                  x,
                  1e-9 * (1 + std::abs(x)))
        << "x = " << x;
    }
}



TEST(Sampler, QuantileInvertsCdf)
{
  for (const std::string &text : distributions)
    {
      const Distribution d = Distribution::parse(text);
      for (double u = 0.01; u < 1; u += 0.01)
        EXPECT_NEAR(d.cdf(d.quantile(u)), u, 1e-9) << text << " at " << u;
    }
  // The lognormal's median is its first argument.
  EXPECT_DOUBLE_EQ(Distribution::parse("lognormal(3.53e6, 0.18)").median(),
                   3.53e6);
}



TEST(Sampler, KolmogorovSmirnovAtOnePercent)
{
  constexpr unsigned int n = 1000;
  for (const std::string &text : distributions)
    {
      const Distribution d      = Distribution::parse(text);
      const auto         values = draws(d, n, 2024);
      const double       ks =
        ks_statistic(values, [&](const double x) { return d.cdf(x); });
      EXPECT_LT(ks, ks_critical_1_percent(n)) << text;
      // Truncated draws stay inside (cdf 0 below lo, 1 above hi, so a draw
      // outside would sit at F = 0 or 1 and fail the test above anyway;
      // this says so directly).
      for (const double v : values)
        {
          EXPECT_GT(d.cdf(v), 0) << text << ": " << v;
          EXPECT_LT(d.cdf(v), 1) << text << ": " << v;
        }
    }
  // The same test rejects a wrong reference: the draws of normal(434, 5)
  // against normal(435, 5), 0.2 sd off (the expected statistic is about
  // 0.08, far above the critical 0.051).
  const Distribution d     = Distribution::parse("normal(434, 5)");
  const Distribution wrong = Distribution::parse("normal(435, 5)");
  EXPECT_GT(ks_statistic(draws(d, n, 2024),
                         [&](const double x) { return wrong.cdf(x); }),
            ks_critical_1_percent(n));
}



TEST(Sampler, LognormalMomentsAreMedianAndCov)
{
  // The mean of lognormal(m, cov) is m sqrt(1 + cov^2) and its sd cov
  // times the mean; 20,000 Latin-hypercube draws hold both to 0.5 %.
  const Distribution  d = Distribution::parse("lognormal(90, 0.3)");
  const unsigned int  n = 20000;
  const Sampler       sampler(7, n, 1, Sampling::latin_hypercube);
  std::vector<double> x;
  double              sum = 0;
  for (unsigned int i = 0; i < n; ++i)
    {
      x.push_back(d.quantile(sampler.point(i)[0]));
      sum += x.back();
    }
  const double mean    = sum / n;
  double       squares = 0;
  for (const double v : x)
    squares += (v - mean) * (v - mean);
  const double sd = std::sqrt(squares / (n - 1));
  EXPECT_NEAR(mean, 90 * std::sqrt(1 + 0.09), 0.005 * mean);
  EXPECT_NEAR(sd / mean, 0.3, 0.01 * 0.3);
}



TEST(Sampler, LatinHypercubeStratifies)
{
  // Each parameter's n samples fall one into each stratum [k/n, (k+1)/n).
  const unsigned int n = 50, n_parameters = 3;
  const Sampler      lhs(11, n, n_parameters, Sampling::latin_hypercube);
  for (unsigned int j = 0; j < n_parameters; ++j)
    {
      std::vector<int> count(n, 0);
      for (unsigned int i = 0; i < n; ++i)
        ++count[static_cast<unsigned int>(lhs.point(i)[j] * n)];
      for (unsigned int k = 0; k < n; ++k)
        EXPECT_EQ(count[k], 1) << "parameter " << j << ", stratum " << k;
    }
  // Monte Carlo does not: with 50 draws some stratum is empty (with
  // probability 1 - 50!/50^50, i.e. always).
  const Sampler    mc(11, n, 1, Sampling::monte_carlo);
  std::vector<int> count(n, 0);
  for (unsigned int i = 0; i < n; ++i)
    ++count[static_cast<unsigned int>(mc.point(i)[0] * n)];
  EXPECT_NE(std::count(count.begin(), count.end(), 1), static_cast<long>(n));
  // The parameters are not stratified in the same order.
  unsigned int same = 0;
  for (unsigned int i = 0; i < n; ++i)
    same += static_cast<unsigned int>(lhs.point(i)[0] * n) ==
            static_cast<unsigned int>(lhs.point(i)[1] * n);
  EXPECT_LT(same, 5u);
}



TEST(Sampler, SampleDependsOnSeedAndIndexOnly)
{
  // Monte Carlo: sample 7 is the same whatever the number of samples or
  // the order asked; another seed gives another point.
  const Sampler a(42, 10, 2, Sampling::monte_carlo);
  const Sampler b(42, 1000, 2, Sampling::monte_carlo);
  EXPECT_EQ(a.point(7), b.point(7));
  b.point(999);
  EXPECT_EQ(a.point(7), b.point(7));
  const Sampler c(43, 10, 2, Sampling::monte_carlo);
  EXPECT_NE(a.point(7), c.point(7));
  EXPECT_NE(a.point(7), a.point(8));
  // A Latin hypercube is a function of (seed, n).
  EXPECT_EQ(Sampler(42, 10, 2, Sampling::latin_hypercube).point(3),
            Sampler(42, 10, 2, Sampling::latin_hypercube).point(3));
  EXPECT_NE(Sampler(42, 10, 2, Sampling::latin_hypercube).point(3),
            Sampler(43, 10, 2, Sampling::latin_hypercube).point(3));
  // Every number lies in (0, 1).
  for (unsigned int i = 0; i < 1000; ++i)
    for (const double u : b.point(i))
      {
        EXPECT_GT(u, 0);
        EXPECT_LT(u, 1);
      }
}



TEST(Sampler, BadDistributionsRefused)
{
  const std::vector<std::pair<std::string, std::string>> bad = {
    {"gauss(1, 2)", "unknown distribution 'gauss'"},
    {"normal(1, -2)", "the standard deviation sd = -2 must be > 0"},
    {"normal(1)", "normal takes 2 arguments"},
    {"normal(1, x)", "'x' is not a finite number"},
    {"lognormal(-1, 0.1)", "the median = -1 must be > 0"},
    {"lognormal(1, 0)", "the coefficient of variation cov = 0 must be > 0"},
    {"uniform(3, 2)", "a = 3 must be below b = 2"},
    {"weibull(1, 0)", "the shape = 0 must be > 0"},
    {"truncated(normal(0, 1), 2, 1)", "lo = 2 must be below hi = 1"},
    {"truncated(lognormal(1, 0.1), -3, -1)", "has no probability between"},
    {"truncated(truncated(normal(0, 1), -1, 1), 0, 1)",
     "truncate a "
     "distribution once"},
    {"434", "is not a distribution"}};
  for (const auto &[text, message] : bad)
    {
      try
        {
          Distribution::parse(text);
          ADD_FAILURE() << text << " was accepted";
        }
      catch (const Spall::InputError &e)
        {
          EXPECT_NE(std::string(e.what()).find(message), std::string::npos)
            << text << ": " << e.what();
        }
    }
}



namespace
{
  /**
   * Each (list, message) of @p bad, given to @p parse, throws an InputError
   * naming @p entry whose text contains the message.
   */
  template <typename Parse>
  void
  expect_refused(const Parse                                            &parse,
                 const std::vector<std::pair<std::string, std::string>> &bad,
                 const std::string                                      &entry)
  {
    for (const auto &[list, message] : bad)
      {
        try
          {
            parse(list);
            ADD_FAILURE() << list << " was accepted";
          }
        catch (const Spall::InputError &e)
          {
            EXPECT_EQ(e.entry(), entry);
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos)
              << list << ": " << e.what();
          }
      }
  }

  /** Subsection Stochastic parsed with the entries @p entries set. */
  Spall::Stochastic::Parameters
  parse_stochastic(
    const std::vector<std::pair<std::string, std::string>> &entries)
  {
    dealii::ParameterHandler prm;
    Spall::Stochastic::Parameters::declare_parameters(prm);
    prm.enter_subsection("Stochastic");
    for (const auto &[entry, value] : entries)
      prm.set(entry, value);
    prm.leave_subsection();
    Spall::Stochastic::Parameters p;
    p.parse_parameters(prm);
    return p;
  }
} // namespace



TEST(Sampler, ParametersParsedAndRefused)
{
  const auto parse = [](const std::string &list) {
    return parse_stochastic({{"Parameters", list},
                             {"Number of samples", "5"},
                             {"Sampling", "latin hypercube"}});
  };
  const auto p = parse("Material / Viscous damage / Tensile strength: "
                       "lognormal(3.53e6, 0.18); Projectile/Striking "
                       "velocity: normal(434, 5);");
  ASSERT_EQ(p.entries.size(), 2u);
  EXPECT_EQ(p.entries[0].entry, "Material/Viscous damage/Tensile strength");
  EXPECT_EQ(p.entries[1].entry, "Projectile/Striking velocity");
  EXPECT_EQ(p.entries[1].distribution.description(), "normal(434, 5)");
  const auto values = p.samples();
  ASSERT_EQ(values.size(), 5u);
  EXPECT_EQ(values[3].size(), 2u);

  const std::vector<std::pair<std::string, std::string>> bad = {
    {"Projectile/Striking velocity normal(434, 5)",
     "parameter 1 'Projectile/Striking velocity normal(434, 5)': expected "
     "'Sub/Entry: distribution'"},
    {"A/B: normal(1, 1); A/B: uniform(0, 1)", "'A/B' is sampled twice"},
    {"A/B: normal(1, 1); A/C: normal(1, -1)",
     "parameter 2 'A/C: normal(1, -1)': 'normal(1, -1)': the standard "
     "deviation"}};
  expect_refused(parse, bad, "Stochastic/Parameters");
}



namespace
{
  using Spall::Stochastic::Correlation;
  using Spall::Stochastic::RandomField;

  /**
   * The correlation length that a field's samples show: for each of
   * @p n_samples realisations, @p n_pairs pairs of points a distance r apart
   * (random places and directions in a box of 200 lengths) give the
   * correlation rho(r) = E[Z(x) Z(x + r)], for r = 0.5, 1 and 1.5 lengths;
   * each rho is inverted for the length (r / -ln rho, exponential; r /
   * sqrt(-ln rho), Gaussian), and the three are averaged.
   */
  template <int dim>
  double
  sampled_length(const Correlation correlation, const double length)
  {
    constexpr unsigned int    n_samples = 10, n_pairs = 1500;
    const Distribution        normal   = Distribution::parse("normal(0, 1)");
    double                    estimate = 0;
    const std::vector<double> lags     = {0.5, 1.0, 1.5};
    for (const double lag : lags)
      {
        double zz = 0, z2 = 0;
        for (unsigned int s = 0; s < n_samples; ++s)
          {
            const RandomField<dim> field(normal, length, correlation, 7, s, 0);
            for (unsigned int k = 0; k < n_pairs; ++k)
              {
                dealii::Point<dim>     x;
                dealii::Tensor<1, dim> e;
                for (unsigned int d = 0; d < dim; ++d)
                  {
                    x[d] = 200 * length *
                           Spall::Stochastic::counter_uniform(99, s, k, d);
                    e[d] = Spall::Stochastic::inverse_normal_cdf(
                      Spall::Stochastic::counter_uniform(98, s, k, d));
                  }
                const double a = field.gaussian(x);
                const double b =
                  field.gaussian(x + lag * length * e / e.norm());
                zz += a * b;
                z2 += 0.5 * (a * a + b * b);
              }
          }
        const double rho = zz / z2;
        estimate += correlation == Correlation::exponential
                      ? lag * length / -std::log(rho)
                      : lag * length / std::sqrt(-std::log(rho));
      }
    return estimate / lags.size();
  }
} // namespace



TEST(RandomField, SampledCorrelationLengthIsTheRequestedOne)
{
  // The must-show: within 10 % of the requested length, for both
  // correlations, in 2D and 3D (measured: see the output).
  for (const auto correlation :
       {Correlation::exponential, Correlation::gaussian})
    {
      const double l2 = sampled_length<2>(correlation, 0.05);
      const double l3 = sampled_length<3>(correlation, 0.05);
      std::cout << (correlation == Correlation::exponential ? "exponential"
                                                            : "gaussian")
                << ": sampled length 2D " << l2 << ", 3D " << l3
                << " m for 0.05 m requested\n";
      EXPECT_NEAR(l2 / 0.05, 1, 0.1);
      EXPECT_NEAR(l3 / 0.05, 1, 0.1);
    }
}



TEST(RandomField, OnePointDistributionIsTheRequestedOne)
{
  // Points 40 lengths apart are independent: 1,000 values from 50
  // realisations of 20 points follow the distribution (Kolmogorov-Smirnov at
  // 1 %), and a shifted distribution is rejected by the same test.
  const Distribution lognormal = Distribution::parse("lognormal(3.53e6, 0.18)");
  std::vector<double> values;
  for (unsigned int s = 0; s < 50; ++s)
    {
      const RandomField<3> field(
        lognormal, 0.02, Correlation::exponential, 3, s, 1);
      for (unsigned int k = 0; k < 20; ++k)
        values.push_back(field.value(dealii::Point<3>(0.8 * k, 0.1, 0.2)));
    }
  const double critical = ks_critical_1_percent(values.size());
  EXPECT_LT(ks_statistic(values,
                         [&](const double x) { return lognormal.cdf(x); }),
            critical);
  const Distribution shifted = Distribution::parse("lognormal(3.7e6, 0.18)");
  EXPECT_GT(ks_statistic(values,
                         [&](const double x) { return shifted.cdf(x); }),
            critical);
}



TEST(RandomField, DependsOnSeedSampleAndFieldOnly)
{
  const Distribution     d = Distribution::parse("normal(0, 1)");
  const dealii::Point<2> x(0.3, 0.7);
  const RandomField<2>   a(d, 0.1, Correlation::gaussian, 5, 2, 0);
  const RandomField<2>   b(d, 0.1, Correlation::gaussian, 5, 2, 0);
  EXPECT_EQ(a.gaussian(x), b.gaussian(x));
  EXPECT_NE(a.gaussian(x),
            RandomField<2>(d, 0.1, Correlation::gaussian, 6, 2, 0).gaussian(x));
  EXPECT_NE(a.gaussian(x),
            RandomField<2>(d, 0.1, Correlation::gaussian, 5, 3, 0).gaussian(x));
  EXPECT_NE(a.gaussian(x),
            RandomField<2>(d, 0.1, Correlation::gaussian, 5, 2, 1).gaussian(x));
  // Nearby points are alike, far ones are not.
  EXPECT_NEAR(a.gaussian(x),
              a.gaussian(x + dealii::Tensor<1, 2>({0.001, 0})),
              0.05);
}



TEST(RandomField, EntriesParsedAndRefused)
{
  const auto parse = [](const std::string &list) {
    return parse_stochastic({{"Random fields", list},
                             {"Correlation function", "gaussian"},
                             {"Field sample", "3"}});
  };
  const auto p = parse("Material / Viscous damage / Tensile strength: "
                       "truncated(lognormal(3.53e6, 0.18), 2e6, 6e6), 0.02");
  ASSERT_EQ(p.fields.size(), 1u);
  EXPECT_EQ(p.fields[0].entry, "Material/Viscous damage/Tensile strength");
  EXPECT_EQ(p.fields[0].length, 0.02);
  EXPECT_EQ(p.correlation, Correlation::gaussian);
  EXPECT_EQ(p.field_sample, 3);

  const std::vector<std::pair<std::string, std::string>> bad = {
    {"A/B: normal(1, 1)",
     "expected 'Material/<Model name>/<Entry>: "
     "distribution, correlation length'"},
    {"A/B: normal(1, 1), -0.1",
     "the correlation length '-0.1' is not a "
     "number > 0"},
    {"A/B: normal(1, 1), 1 cm", "the correlation length '1 cm'"},
    {"A/B: normal(1, 1), 0.1; A/B: normal(2, 1), 0.1", "'A/B' is given twice"},
    {"A/B: normal(1, -1), 0.1", "the standard deviation"}};
  expect_refused(parse, bad, "Stochastic/Random fields");
}
