#ifndef spall_study_compare_h
#define spall_study_compare_h

#include <spall/run/run.h>
#include <spall/study/variant_runs.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace Spall
{
  /** The peak of a signal's magnitude and when the signal first nears it. */
  struct PeakArrival
  {
    /** max_i |signal_i|, in the signal's units; 0 for an empty signal. */
    double peak = 0;
    /**
     * The first time at which |signal| reaches peak / 2, linearly
     * interpolated between the two samples around it, in the units of the
     * time samples; false in has_arrival if the peak is 0 (or not finite).
     */
    double arrival     = 0;
    bool   has_arrival = false;
  };

  /**
   * Peak of |@p signal| and its arrival (first time at half the peak) over
   * the samples (@p time[i], @p signal[i]). Non-finite samples are skipped.
   * The two vectors must have the same length.
   */
  PeakArrival peak_and_arrival(const std::vector<double> &time,
                               const std::vector<double> &signal);

  /** One of the three runs of a comparison. */
  struct ComparedRun
  {
    /** "coupled", "efg" or "fe". */
    std::string discretization;
    /**
     * How it ended: as run_scene() returned, or status "failed" with the
     * message of the input error (file:line: entry: what) or exception
     * that stopped it; output_directory is where its output went or would
     * have gone.
     */
    RunResult result;
  };

  /** What a comparison ran and wrote. */
  /** What a comparison ran and wrote; the runs in the order run: coupled,
   * efg, fe. */
  struct CompareResult : Study::DriverResult<ComparedRun>
  {};

  /**
   * `spall compare`: run the scene @p scene_file with the overrides
   * @p overrides three times, with Discretization = coupled, efg and fe in
   * this order, each into `<Output directory>/<discretization>/` (a normal
   * run each, with its own summary.json, statistics.csv, probes.csv, ...),
   * then write `<Output directory>/compare.csv` and `compare.md` (cost and
   * quantity of interest of each run against the coupled one) and, with
   * scripts/plot_compare.py run by an interpreter that has matplotlib (see
   * Output::python_candidates()), `compare.png`; without one, says so on
   * @p err.
   *
   * All three are checked first (run_scene() with RunMode::validate). If the
   * scene cannot be parsed, @p overrides set Discretization (compare sets
   * it), or no discretisation is valid, throws
   * InputError before anything is written, its message already located
   * ("file:line: entry: what", with one more line for each further,
   * different error) and its entry empty. A discretisation that is not
   * valid, or whose run fails, is reported as failed and the others still
   * run. Progress and the runs' own output go to @p out. Throws
   * std::runtime_error if compare.csv or compare.md cannot be written or the
   * plot script fails.
   */
  CompareResult compare_scene(const std::string              &scene_file,
                              const std::vector<std::string> &overrides,
                              std::ostream                   &out,
                              std::ostream                   &err);
} // namespace Spall

#endif
