#ifndef spall_study_ensemble_h
#define spall_study_ensemble_h

#include <spall/study/variant_runs.h>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace Spall
{
  namespace Study
  {
    /** Summary statistics of a set of values (in their units). */
    struct SampleStatistics
    {
      unsigned int n = 0;
      /** The mean and the (n - 1) standard deviation (0 for n = 1). */
      double mean = 0, sd = 0;
      double min = 0, max = 0;
      /**
       * The 5, 50 and 95 % percentiles: linear between the order
       * statistics (Hyndman and Fan's type 7, numpy's default).
       */
      double p5 = 0, p50 = 0, p95 = 0;
      /**
       * The 95 % confidence interval of the mean, mean -+ t sd / sqrt(n)
       * with Student's t of n - 1 degrees of freedom; 0 for n = 1.
       */
      double ci95_half_width = 0;

      /** The statistics of @p values (none: n = 0, the rest 0). */
      static SampleStatistics of(const std::vector<double> &values);
    };

    /**
     * The p quantile (0 <= p <= 1) of @p sorted (ascending, not empty),
     * linear between the order statistics (type 7).
     */
    double percentile(const std::vector<double> &sorted, const double p);

    /**
     * The 97.5 % quantile of Student's t with @p nu >= 1 degrees of
     * freedom (exact for 1 and 2, a Cornish-Fisher expansion in 1/nu to
     * 1e-3 beyond).
     */
    double student_t_975(const unsigned int nu);

    /** One run of an ensemble. */
    struct EnsembleRun : VariantRun
    {
      /** The velocity of the Sweep it belongs to; none without a sweep. */
      std::optional<double> nominal_velocity;
      /** The sample's index; none for the deterministic run. */
      std::optional<unsigned int> sample;
      /** The sampled values, one per Stochastic/Parameters entry. */
      std::vector<double> values;
      /** Its summary.json. */
      RunSummary summary;
    };

    /** What an ensemble ran and found. */
    struct EnsembleResult : DriverResult<EnsembleRun>
    {
      /** Whether a run was left for a later invocation (Run limit). */
      bool
      incomplete() const
      {
        return any_with_status("not run");
      }
    };

    /**
     * `spall ensemble`: run the scene @p scene_file with the overrides
     * @p overrides once per sample of subsection Stochastic (each sampled
     * entry set as --set does) and per velocity of Sweep/Striking velocities
     * (Projectile/Striking velocity set to it; the scene's own velocity if
     * there are none), and, with Stochastic/Deterministic run, the scene as
     * written at each velocity; each into
     * `<Output directory>/[v<V>/]sample-<i>` (`deterministic`), spread over
     * the MPI ranks, one serial run (MPI_COMM_SELF) per rank at a time. A
     * run whose directory holds a finished run of the same scene and
     * overrides is not recomputed (a resume). Then rank 0 writes in the
     * Output directory samples.csv (one row per sample), ensemble.json
     * (per velocity: the statistics of the residual velocity, the
     * deterministic run), running_mean.csv (the mean and its 95 %
     * confidence interval against the number of samples) and, with
     * scripts/plot_ensemble.py run by an interpreter that has matplotlib,
     * ensemble-band.png and running-mean.png.
     *
     * Input errors (no sampled entry, an entry the scene does not have or
     * that --set also sets, a bad distribution, a sweep without a
     * projectile, a scene that is not valid) throw InputError before
     * anything runs, the message located ("file:line: entry: what") and the
     * entry empty. A run that fails is reported and the others still run.
     */
    EnsembleResult ensemble_scene(const std::string              &scene_file,
                                  const std::vector<std::string> &overrides,
                                  std::ostream                   &out,
                                  std::ostream                   &err);
  } // namespace Study
} // namespace Spall

#endif
