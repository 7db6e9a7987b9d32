#ifndef spall_stochastic_parameters_h
#define spall_stochastic_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <spall/stochastic/distribution.h>
#include <spall/stochastic/random_field.h>
#include <spall/stochastic/sampler.h>

#include <cstdint>
#include <string>
#include <vector>

namespace Spall
{
  namespace Stochastic
  {
    /** One scene entry that an ensemble samples. */
    struct SampledEntry
    {
      /** "Subsection/Entry", as --set names it. */
      std::string entry;
      /** Its distribution, in the entry's units. */
      Distribution distribution;
    };

    /** A material parameter that varies in space (a random field). */
    struct FieldEntry
    {
      /** "Material/<Model name>/<Entry>". */
      std::string entry;
      /** The distribution of its value at each point, in its units. */
      Distribution distribution;
      /** The correlation length. Units: m. */
      double length;
    };

    /**
     * Parameters of subsection "Stochastic": what `spall ensemble` samples
     * and how (doc/user-guide.md). A normal run accepts and ignores them.
     *
     * Declared below scene/ (the scene declares every entry a scene file may
     * hold, and study/, where the ensemble lives, is above scene/).
     */
    struct Parameters
    {
      /** The sampled entries, in the order given; none: not an ensemble. */
      std::vector<SampledEntry> entries;
      /** The random fields, in the order given (field j is stream j). */
      std::vector<FieldEntry> fields;
      /** Their correlation function. */
      Correlation correlation = Correlation::exponential;
      /**
       * The sample whose realisation of the fields a run applies; -1: none
       * (the scene as written; spall ensemble sets it per sample).
       */
      int field_sample = -1;

      /** Number of samples per striking velocity, >= 1. */
      unsigned int n_samples = 32;
      /** The seed; sample i depends only on it and i. */
      std::uint64_t seed = 1;
      /** Monte Carlo or Latin hypercube. */
      Sampling sampling = Sampling::monte_carlo;
      /** Whether the ensemble also runs the scene as written (no sampling). */
      bool deterministic_run = true;
      /**
       * At most this many runs computed by one invocation (0: no limit);
       * the others are left for the next (a resume).
       */
      unsigned int run_limit = 0;

      static void declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read subsection "Stochastic" of @p prm. Throws InputError naming
       * the entry (Stochastic/Parameters for a list item that is not
       * "Sub/Entry: distribution", an unknown or ill-formed distribution,
       * or an entry given twice).
       */
      void parse_parameters(dealii::ParameterHandler &prm);

      /**
       * The values of the samples 0, ..., n_samples - 1, one per entry
       * each: each distribution's quantile at the sampler's point.
       */
      std::vector<std::vector<double>> samples() const;
    };
  } // namespace Stochastic
} // namespace Spall

#endif
