#ifndef spall_stochastic_random_field_h
#define spall_stochastic_random_field_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/stochastic/distribution.h>

#include <cstdint>
#include <string>
#include <vector>

namespace Spall
{
  namespace Stochastic
  {
    /** The correlation of a random field at distance r. */
    enum class Correlation
    {
      /** rho(r) = exp(-r / l): rough, the usual model of concrete's
       * strength (Markov). */
      exponential,
      /** rho(r) = exp(-(r / l)^2): smooth. */
      gaussian
    };

    /** "exponential" or "gaussian"; throws InputError otherwise. */
    Correlation parse_correlation(const std::string &name);

    /**
     * A random field in space with a given one-point distribution and
     * correlation length (doc/user-guide.md §12, "Random fields"): the
     * translation X(x) = F^-1(Phi(Z(x))) of a homogeneous, isotropic
     * Gaussian field Z of zero mean, unit variance and correlation rho(|r|),
     * so that every point's value has the distribution F and nearby points
     * are alike. The correlation length is that of Z (for a lognormal F of
     * moderate spread that of X is within a few per cent of it).
     *
     * Z is a sum of random Fourier modes (the spectral representation,
     * Shinozuka and Deodatis 1991),
     *   Z(x) = sqrt(2 / M) sum_m cos(k_m . x + phi_m),
     * with the wave vectors k_m drawn from the spectral density of rho (for
     * the exponential correlation a multivariate Cauchy distribution of
     * scale 1/l, for the Gaussian one a normal of standard deviation
     * sqrt(2)/l) and phases uniform in [0, 2 pi). It is defined at every
     * point, so particles and quadrature points of any discretisation, on
     * any number of ranks, see the same field; the modes are pure functions
     * of (seed, sample, field) by the counter-based generator
     * (counter_uniform()), never of the rank or thread.
     */
    template <int dim>
    class RandomField
    {
    public:
      /**
       * The field of sample @p sample of field number @p field (a stream of
       * its own), with one-point distribution @p distribution, correlation
       * length @p length (units: m, > 0), correlation @p correlation and
       * @p n_modes Fourier modes.
       */
      RandomField(const Distribution &distribution,
                  const double        length,
                  const Correlation   correlation,
                  const std::uint64_t seed,
                  const std::uint64_t sample,
                  const std::uint64_t field,
                  const unsigned int  n_modes = 1024);

      /** Z(x): standard normal at each point. */
      double gaussian(const dealii::Point<dim> &x) const;

      /** X(x) = F^-1(Phi(Z(x))), in the distribution's units. */
      double value(const dealii::Point<dim> &x) const;

    private:
      Distribution                        distribution;
      std::vector<dealii::Tensor<1, dim>> wave_vector;
      std::vector<double>                 phase;
      double                              amplitude;
    };
  } // namespace Stochastic
} // namespace Spall

#endif
