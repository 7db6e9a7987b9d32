#ifndef spall_study_accuracy_cost_h
#define spall_study_accuracy_cost_h

#include <spall/study/convergence.h>
#include <spall/study/variant_runs.h>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace Spall
{
  namespace Study
  {
    /** One run of an accuracy-cost study. */
    struct StudyRun : VariantRun
    {
      /** The index of its series in AccuracyCostResult::series. */
      unsigned int series = 0;
      /** The value of Study/Resolution entry. Units: m. */
      double spacing = 0;
      /** Its summary.json. */
      RunSummary summary;
      /** The quantity of interest, if the run finished and has it. */
      std::optional<double> quantity;
      /** quantity - reference (the analytic value or the series' own
       * Richardson extrapolation); none if either is unknown. */
      std::optional<double> error;
      /** On the Pareto front of (wall time, |error|) over all runs. */
      bool pareto = false;
    };

    /** One discretisation (and, coupled, one zone) over the spacings. */
    struct StudySeries
    {
      /** "efg", "fe", "coupled" or "coupled, zone 2". */
      std::string name;
      std::string discretization;
      /** The value of Study/Zone entry; empty: the scene's. */
      std::string zone;
      /** From its three finest finished runs. */
      std::optional<Richardson> richardson;
      /** The least-squares order of its errors against the spacing. */
      std::optional<double> fitted_order;
    };

    /** What a study ran and found. */
    struct AccuracyCostResult : DriverResult<StudyRun>
    {
      std::vector<StudySeries> series;
    };

    /**
     * `spall study`: run the scene @p scene_file with the overrides
     * @p overrides once per series (Study/Discretizations; coupled once per
     * Study/Zone values) and spacing (Study/Spacings, set into Study/
     * Resolution entry), each into `<Output directory>/<series>/h<spacing>`,
     * spread over the MPI ranks as `spall sweep` does and, when run again,
     * not recomputing finished runs; then measure each run's quantity of
     * interest (Study/Quantity of interest), its error against
     * Study/Analytic value or else its series' Richardson extrapolation of
     * the three finest runs, and write in the Output directory study.csv
     * (one row per run: spacing, quantity, error, wall time, peak memory,
     * Pareto front), study.json (per series: the Richardson value, order
     * and finest error estimate, the fitted order) and, with
     * scripts/plot_study.py and matplotlib, study.png (log-log error
     * against wall time, the Pareto front marked).
     *
     * Input errors (the study's own entries, --set of an entry the study
     * sets, a scene that is not valid for a series) throw InputError before
     * anything runs, located ("file:line: entry: what"), the entry empty.
     */
    AccuracyCostResult
    accuracy_cost_study(const std::string              &scene_file,
                        const std::vector<std::string> &overrides,
                        std::ostream                   &out,
                        std::ostream                   &err);
  } // namespace Study
} // namespace Spall

#endif
