#include <spall/base/config.h>
#include <spall/base/input_error.h>
#include <spall/stochastic/random_field.h>
#include <spall/stochastic/sampler.h>

#include <cmath>

namespace Spall
{
  namespace Stochastic
  {
    Correlation
    parse_correlation(const std::string &name)
    {
      if (name == "exponential")
        return Correlation::exponential;
      if (name == "gaussian")
        return Correlation::gaussian;
      throw InputError("Stochastic/Correlation function",
                       "'" + name + "' (allowed: exponential, gaussian)");
    }



    template <int dim>
    RandomField<dim>::RandomField(const Distribution &distribution,
                                  const double        length,
                                  const Correlation   correlation,
                                  const std::uint64_t seed,
                                  const std::uint64_t sample,
                                  const std::uint64_t field,
                                  const unsigned int  n_modes)
      : distribution(distribution)
      , wave_vector(n_modes)
      , phase(n_modes)
      , amplitude(std::sqrt(2.0 / n_modes))
    {
      AssertThrow(length > 0 && n_modes > 0,
                  dealii::ExcMessage("a random field needs a correlation "
                                     "length > 0 and at least one mode"));
      // Streams 1, 2, ... of (seed, sample, field): dim + 2 numbers a mode
      // (stream 0 is the scalar samples').
      const auto draw = [&](const unsigned int m, const unsigned int k) {
        return counter_uniform(seed, sample, field, 1 + m * (dim + 2) + k);
      };
      for (unsigned int m = 0; m < n_modes; ++m)
        {
          dealii::Tensor<1, dim> z;
          for (unsigned int d = 0; d < dim; ++d)
            z[d] = inverse_normal_cdf(draw(m, d));
          // The spectral density of exp(-r/l) is a multivariate Cauchy
          // distribution of scale 1/l (a normal vector over |normal|), that
          // of exp(-(r/l)^2) a normal of standard deviation sqrt(2)/l.
          const double scale =
            correlation == Correlation::exponential
              ? 1.0 / (length * std::abs(inverse_normal_cdf(draw(m, dim))))
              : std::sqrt(2.0) / length;
          wave_vector[m] = scale * z;
          phase[m]       = 2 * M_PI * draw(m, dim + 1);
        }
    }



    template <int dim>
    double
    RandomField<dim>::gaussian(const dealii::Point<dim> &x) const
    {
      double z = 0;
      for (std::size_t m = 0; m < phase.size(); ++m)
        z += std::cos(wave_vector[m] * x + phase[m]);
      return amplitude * z;
    }



    template <int dim>
    double
    RandomField<dim>::value(const dealii::Point<dim> &x) const
    {
      // Phi(z), kept inside (0, 1) where the tails round to 0 or 1.
      const double u = 0.5 * std::erfc(-gaussian(x) / std::sqrt(2.0));
      return distribution.quantile(std::min(std::max(u, 1e-16), 1 - 1e-16));
    }



#define INSTANTIATE(dim) template class RandomField<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Stochastic
} // namespace Spall
