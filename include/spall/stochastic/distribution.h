#ifndef spall_stochastic_distribution_h
#define spall_stochastic_distribution_h

#include <optional>
#include <string>

namespace Spall
{
  namespace Stochastic
  {
    /**
     * A probability distribution of one scalar scene entry, sampled by its
     * inverse cumulative distribution function (quantile()) from a uniform
     * number in (0, 1), so that Monte Carlo and Latin-hypercube sampling
     * both draw from it (doc/user-guide.md, subsection Stochastic).
     *
     * Written as text, in the units of the entry it is given to:
     * - `normal(mean, sd)`: Gaussian, sd > 0;
     * - `lognormal(median, cov)`: ln x Gaussian with mean ln(median) and
     *   standard deviation sqrt(ln(1 + cov^2)), so that the median is
     *   @p median and the coefficient of variation (sd/mean of x) is cov;
     *   median > 0, cov > 0;
     * - `uniform(a, b)`: a < b;
     * - `weibull(scale, shape)`: F(x) = 1 - exp(-(x/scale)^shape), x >= 0,
     *   scale > 0, shape > 0;
     * - `truncated(D, lo, hi)`: D restricted to [lo, hi] (lo < hi, D not
     *   itself truncated, a positive probability in between).
     */
    class Distribution
    {
    public:
      /**
       * The distribution that @p text describes. Throws InputError (entry
       * empty) with a message that says what is wrong (unknown name, wrong
       * number of arguments, an argument that is not a finite number or out
       * of range).
       */
      static Distribution parse(const std::string &text);

      /**
       * The value whose cumulative probability is @p u, 0 < u < 1; for a
       * truncated distribution, u is spread over [F(lo), F(hi)].
       */
      double quantile(const double u) const;

      /** The cumulative distribution function at @p x (truncation included). */
      double cdf(const double x) const;

      /** The median (quantile(0.5)). */
      double
      median() const
      {
        return quantile(0.5);
      }

      /** The text it was parsed from, normalised ("lognormal(4e+06, 0.15)"). */
      std::string description() const;

    private:
      enum class Kind
      {
        normal,
        lognormal,
        uniform,
        weibull
      };

      Kind   kind = Kind::uniform;
      double p1 = 0, p2 = 1;
      /** The truncation interval, if any. */
      std::optional<double> lower, upper;

      double base_quantile(const double u) const;
      double base_cdf(const double x) const;
    };

    /**
     * The inverse of the standard normal cumulative distribution function
     * at @p u, 0 < u < 1 (Acklam's rational approximation refined by one
     * Halley step: about 1e-15 relative).
     */
    double inverse_normal_cdf(const double u);
  } // namespace Stochastic
} // namespace Spall

#endif
