#ifndef spall_study_variant_runs_h
#define spall_study_variant_runs_h

#include <deal.II/base/mpi.h>

#include <spall/run/run.h>

#include <algorithm>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace Spall
{
  namespace Study
  {
    /**
     * @file
     * The driver that `spall sweep`, `spall ensemble` and `spall study`
     * share (doc/design.md §2, "studies are drivers around runs"): a list of
     * scene variants, each the user's scene with some entries set, run one
     * after the other or spread over the MPI ranks, each into its own
     * directory with its own summary.json, optionally skipping the ones an
     * earlier invocation completed; the drivers then make their tables and
     * plots from the runs' summaries.
     */

    /** One run of a driver: the scene with some entries set. */
    struct Variant
    {
      /** How the log names it, e.g. "Vs = 434 m/s" or "sample 3". */
      std::string label;
      /**
       * The entries the driver sets ("Sub/Entry=value"), applied after the
       * user's --set; Output/Output directory = directory is added last.
       */
      std::vector<std::string> overrides;
      /** The run's output directory. */
      std::string directory;
      /**
       * How messages name what this variant sets, by entry, e.g.
       * "Discretization" -> "spall compare (Discretization = fe)" (see
       * located()); with VariantOptions::set_by_driver.
       */
      std::map<std::string, std::string> set_by = {};
    };

    /** How a driver runs its variants. */
    struct VariantOptions
    {
      /** "spall sweep": what the log lines start with. */
      std::string command;
      /**
       * true: variant k on rank k mod K of MPI_COMM_WORLD, on MPI_COMM_SELF
       * (serial runs side by side); false: each on all ranks of
       * MPI_COMM_WORLD in turn.
       */
      bool spread = true;
      /**
       * Skip a variant whose directory holds a finished run (summary.json
       * with status "completed" or "step limit") of the same parameters
       * (see finished_run_of()); the log says "LABEL: already done, not
       * recomputed".
       */
      bool resume = false;
      /**
       * At most this many variants computed (0: all); the first ones, in
       * the list's order, that are not done. The others get status "not
       * run".
       */
      unsigned int run_limit = 0;
      /**
       * How messages name the entries the driver sets in every variant
       * (see located()).
       */
      std::map<std::string, std::string> set_by_driver = {};
    };

    /** The figures of a run's summary.json that the drivers tabulate. */
    struct RunSummary
    {
      /** summary.json status, empty if it has none. */
      std::string status;
      /** projectile.*; empty without a projectile. Units: m/s, m/s, m. */
      std::optional<double> striking_velocity, residual_velocity,
        max_penetration;
      std::optional<bool> perforated;
      /** Units: s. */
      std::optional<double> wall_time;
      /** Peak resident set size. Units: MB (10^6 bytes). */
      std::optional<double> peak_memory_mb;
      std::optional<double> n_steps, n_particles, n_fe_cells;

      /**
       * The summary.json in @p directory; all empty if there is none or it
       * cannot be read.
       */
      static RunSummary read(const std::string &directory);

      /**
       * The number at @p key ("projectile.residual_velocity") of the
       * summary.json in @p directory, if it has one.
       */
      static std::optional<double> number(const std::string &directory,
                                          const std::string &key);
    };

    /** How one variant ended. */
    struct VariantRun
    {
      /**
       * As run_scene() returned, or status "failed" with the located
       * message of the error that stopped it, or "not run" (run limit);
       * output_directory is the variant's directory. On ranks other than 0
       * only their own runs are known (status "" for the others).
       */
      RunResult result;
      /** It was finished by an earlier invocation and not recomputed. */
      bool reused = false;
    };

    /**
     * What a driver ran and wrote. Run has a RunResult `result`.
     */
    template <typename Run>
    struct DriverResult
    {
      /** The parent directory: the scene's Output directory. */
      std::string output_directory;
      /**
       * In the driver's order. On rank 0 all of them; on the other ranks of
       * a driver whose runs are spread only their own are known (the
       * others have status "").
       */
      std::vector<Run> runs;
      /** Whether the plots were written (false: no matplotlib). */
      bool plotted = false;

      /** Whether any run has status @p status ("failed", "not run"). */
      bool
      any_with_status(const std::string &status) const
      {
        return std::any_of(runs.begin(), runs.end(), [&](const Run &run) {
          return run.result.status == status;
        });
      }

      /** Whether any run has status "failed". */
      bool
      any_failed() const
      {
        return any_with_status("failed");
      }
    };

    /**
     * Run the @p variants of the scene @p scene_file with the user's
     * @p overrides as @p options say, talking on @p out (rank 0 the runs'
     * own output and the driver's lines; the other ranks, when the runs are
     * spread, only which runs they compute). An input error of a run is
     * located in the user's scene, or named by the driver's descriptions
     * (VariantOptions::set_by_driver, Variant::set_by; see located()). The
     * parent directories are the callers'; every rank must call this.
     * Returns how every variant ended: on rank 0 (on every rank if the runs
     * are not spread).
     */
    std::vector<VariantRun>
    run_variants(const std::string              &scene_file,
                 const std::vector<std::string> &overrides,
                 const std::vector<Variant>     &variants,
                 const VariantOptions           &options,
                 std::ostream                   &out);

    /**
     * Check the scene of @p variant (the scene @p scene_file with the user's
     * @p overrides and the variant's) as --validate does, on MPI_COMM_SELF
     * (on MPI_COMM_WORLD if the runs are not spread), saying nothing;
     * throws InputError with the located message (entry empty) if it is not
     * valid.
     */
    void validate_variant(const std::string              &scene_file,
                          const std::vector<std::string> &overrides,
                          const Variant                  &variant,
                          const VariantOptions           &options);

    /**
     * Every entry of @p scene with its value (deal.II's ShortPRM listing),
     * without the subsections Stochastic, Sweep and Study, which a run
     * ignores: what decides a run's results. run_variants() writes it into
     * a finished run's directory as run-parameters.prm.
     */
    std::string run_parameters_text(const Scene &scene);

    /**
     * Whether @p directory holds a finished run (summary.json status
     * "completed" or "step limit") of the parameters of @p scene: its
     * run-parameters.prm equals run_parameters_text(@p scene). So another
     * seed, distribution, --set or edit of the scene recomputes a run;
     * more samples or another run limit do not.
     */
    bool finished_run_of(const Scene &scene, const std::string &directory);
  } // namespace Study
} // namespace Spall

#endif
