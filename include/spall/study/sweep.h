#ifndef spall_study_sweep_h
#define spall_study_sweep_h

#include <spall/run/run.h>
#include <spall/study/ballistic_fit.h>
#include <spall/study/variant_runs.h>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace Spall
{
  namespace Study
  {
    /** A measured shot, from a CSV file a user supplies. */
    struct ExperimentalPoint
    {
      /** Units: m/s. */
      double striking_velocity = 0;
      /** Units: m/s. */
      double residual_velocity = 0;
      /** Where the point comes from. */
      std::string citation;
    };

    /**
     * The points of the CSV file @p filename: a header line naming the
     * columns striking_velocity, residual_velocity and citation (in any
     * order, each name optionally followed by " [unit]", other columns
     * ignored), then one point per line; cells may be quoted as RFC 4180
     * has it (a citation with commas); blank lines and lines starting with
     * '#' are skipped. Throws InputError (entry empty) with the message
     * "FILE:LINE: what" for a file that cannot be read, a missing column, a
     * line with the wrong number of cells, a velocity that is not a finite
     * number (striking > 0, residual >= 0), an empty citation, or a file
     * without points.
     */
    std::vector<ExperimentalPoint>
    read_experimental_points(const std::string &filename);

    /** One run of a sweep. */
    struct SweepRun
    {
      /** As Sweep/Striking velocities gives it. Units: m/s. */
      double striking_velocity = 0;
      /**
       * How it ended, as run_scene() returned, or status "failed" with the
       * message of the error that stopped it; output_directory is
       * `<Output directory>/v<velocity>`.
       */
      RunResult result;
      /**
       * From the run's summary.json (projectile.striking_velocity,
       * projectile.residual_velocity, projectile.perforated,
       * projectile.max_penetration, wall_time); empty if it has none.
       */
      std::optional<double> summary_striking_velocity, residual_velocity,
        max_penetration, wall_time;
      std::optional<bool> perforated;

      /** Whether the run got to its end (completed or step limit). */
      bool finished() const;
    };

    /** What a sweep ran and found. */
    struct SweepResult : DriverResult<SweepRun>
    {
      /** The fit of the finished runs; none with fewer than two perforating. */
      std::optional<RechtIpsonFit> fit;
      /** The bracket of the finished runs. */
      BallisticBracket bracket;
      /** The ballistic limit reported in sweep.json. */
      BallisticLimit limit;
    };

    /**
     * `spall sweep`: run the scene @p scene_file with the overrides
     * @p overrides once per velocity V of Sweep/Striking velocities, with
     * Projectile/Striking velocity = V, into `<Output directory>/v<V>/` (a
     * normal run each, with its own summary.json); then write, in the Output
     * directory, sweep.csv (one row per velocity), sweep.json (the
     * Recht–Ipson fit of the finished runs, the ballistic limit and its
     * uncertainty, the bracket; see fit_recht_ipson() and
     * ballistic_limit()) and, with scripts/plot_sweep.py run by an
     * interpreter that has matplotlib, sweep.png (without one, says so on
     * @p err).
     *
     * Under mpirun with K ranks, rank r runs the velocities r, r + K, ...,
     * each on MPI_COMM_SELF, and rank 0 writes the tables once all are
     * done. Before anything runs or is written, the scene is checked
     * (run_scene() with RunMode::validate, for the first velocity), and so is
     * the experimental CSV file; a scene that cannot be parsed or is not
     * valid, @p overrides that set Projectile/Striking velocity, a scene
     * without velocities, without a projectile (Effects/Contact) or with a
     * prescribed path, or a bad CSV file throw InputError with the message
     * already located ("file:line: entry: what") and its entry empty. A run
     * that fails is reported as failed and the others still run. Throws
     * std::runtime_error if a table cannot be written or the plot script
     * fails.
     */
    SweepResult sweep_scene(const std::string              &scene_file,
                            const std::vector<std::string> &overrides,
                            std::ostream                   &out,
                            std::ostream                   &err);
  } // namespace Study
} // namespace Spall

#endif
