#include <spall/stochastic/sampler.h>

#include <algorithm>
#include <numeric>
#include <utility>

namespace Spall
{
  namespace Stochastic
  {
    namespace
    {
      /** splitmix64's finaliser (Steele, Lea, Flood 2014). */
      std::uint64_t
      mix(std::uint64_t z)
      {
        z += 0x9e3779b97f4a7c15ULL;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
      }

      /** The stream that shuffles the Latin-hypercube strata. */
      constexpr std::uint64_t permutation_stream = 1;
    } // namespace



    double
    counter_uniform(const std::uint64_t seed,
                    const std::uint64_t sample,
                    const std::uint64_t parameter,
                    const std::uint64_t stream)
    {
      const std::uint64_t h =
        mix(mix(mix(mix(seed) ^ sample) ^ parameter) ^ stream);
      // The upper 53 bits, centred in their interval: in (0, 1).
      return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
    }



    Sampler::Sampler(const std::uint64_t seed,
                     const unsigned int  n_samples,
                     const unsigned int  n_parameters,
                     const Sampling      sampling)
      : seed(seed)
      , n_samples(n_samples)
      , n_parameters(n_parameters)
      , sampling(sampling)
    {
      if (sampling != Sampling::latin_hypercube)
        return;
      // Fisher-Yates with counter-based numbers: the permutation of
      // parameter j is a function of (seed, j, n_samples) alone.
      strata.resize(n_parameters);
      for (unsigned int j = 0; j < n_parameters; ++j)
        {
          std::vector<unsigned int> &order = strata[j];
          order.resize(n_samples);
          std::iota(order.begin(), order.end(), 0u);
          for (unsigned int k = n_samples; k > 1; --k)
            {
              const auto r = static_cast<unsigned int>(
                counter_uniform(seed, k, j, permutation_stream) * k);
              std::swap(order[k - 1], order[r < k ? r : k - 1]);
            }
        }
    }



    std::vector<double>
    Sampler::point(const unsigned int i) const
    {
      std::vector<double> u(n_parameters);
      for (unsigned int j = 0; j < n_parameters; ++j)
        {
          const double v = counter_uniform(seed, i, j);
          // (n - 1 + v) / n may round to 1: keep it inside (0, 1).
          u[j] = sampling == Sampling::latin_hypercube
                   ? std::min((strata[j][i] + v) / n_samples, 1 - 0x1.0p-53)
                   : v;
        }
      return u;
    }
  } // namespace Stochastic
} // namespace Spall
