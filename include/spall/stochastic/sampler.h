#ifndef spall_stochastic_sampler_h
#define spall_stochastic_sampler_h

#include <cstdint>
#include <vector>

namespace Spall
{
  namespace Stochastic
  {
    /**
     * A number in (0, 1), a pure function of (@p seed, @p sample,
     * @p parameter, @p stream): splitmix64's finaliser applied to the four
     * in turn (a counter-based generator, as Random123's), so that any rank
     * or thread computes the same number for the same sample without a
     * shared generator state. Its 53 bits are those of a double; 0 and 1 are
     * never returned.
     */
    double counter_uniform(const std::uint64_t seed,
                           const std::uint64_t sample,
                           const std::uint64_t parameter,
                           const std::uint64_t stream = 0);

    /** How the samples cover the unit cube of the parameters. */
    enum class Sampling
    {
      /** Independent uniform numbers per sample and parameter. */
      monte_carlo,
      /**
       * McKay's Latin hypercube: in each parameter the n samples fall one
       * into each of the n strata [k/n, (k+1)/n), in an order that is a
       * random permutation per parameter, at a uniform point inside it.
       */
      latin_hypercube
    };

    /**
     * The unit-cube points of an ensemble of @p n_samples samples of
     * @p n_parameters parameters, seeded by @p seed. Sample i depends only
     * on (seed, i) for Monte Carlo and only on (seed, i, n_samples) for a
     * Latin hypercube (whose strata are those of n_samples), never on the
     * number of ranks or threads or on the order in which samples are
     * asked for.
     */
    class Sampler
    {
    public:
      Sampler(const std::uint64_t seed,
              const unsigned int  n_samples,
              const unsigned int  n_parameters,
              const Sampling      sampling);

      /** The point of sample @p i < n_samples: n_parameters numbers in (0, 1).
       */
      std::vector<double> point(const unsigned int i) const;

    private:
      std::uint64_t seed;
      unsigned int  n_samples, n_parameters;
      Sampling      sampling;
      /** Latin hypercube: the stratum of sample i in parameter j. */
      std::vector<std::vector<unsigned int>> strata;
    };
  } // namespace Stochastic
} // namespace Spall

#endif
