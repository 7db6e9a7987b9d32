#ifndef spall_study_driver_tools_h
#define spall_study_driver_tools_h

#include <spall/run/run.h>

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
     * What the study drivers that run a scene several times (`spall
     * compare`, `spall sweep`) share: refusing the entries they set
     * themselves, locating the messages of their runs, running one variant
     * so that its failure is reported and the others continue, CSV cells,
     * and the plot script.
     */

    /**
     * Throws InputError (entry empty, message "--set 'o': @p why") if one of
     * @p overrides sets @p entry ("Sub/Entry" or a top-level name).
     */
    void refuse_override(const std::vector<std::string> &overrides,
                         const std::string              &entry,
                         const std::string              &why);

    /**
     * Where a driver speaks under MPI: rank 0 of MPI_COMM_WORLD on the
     * stream it is given, the other ranks nowhere (they say only which runs
     * they compute, on the stream itself).
     */
    struct DriverOutput
    {
      explicit DriverOutput(std::ostream &out);

      const unsigned int rank, n_ranks;
      const bool         root;
      /** Writes nothing. */
      std::ostream silent;
      /** Rank 0's stream, silent on the others. */
      std::ostream &talk;
    };

    /** Whether a run got to its end: status "completed" or "step limit". */
    bool finished(const RunResult &result);

    /**
     * The shortest text of @p value that reads back to the same double
     * (std::to_chars), as --set gets a value a driver sets: "0.0025",
     * "5.6055194162559934", "1e-05".
     */
    std::string exact_text(const double value);

    /**
     * The shortest fixed-point text of @p value that reads back to it
     * ("350", not "3.5e+02"): for directory names.
     */
    std::string fixed_text(const double value);

    /**
     * Throws InputError naming the entry (Effects/Contact, Projectile/
     * Prescribed path) unless @p scene has a projectile free to slow down,
     * which a driver that varies the striking velocity (@p command, "spall
     * sweep") needs.
     */
    void require_free_projectile(const Scene       &scene,
                                 const std::string &command);

    /**
     * The scene's Output/Output directory, the parent of the runs'
     * directories; throws InputError, located in @p scene, if it is empty.
     */
    std::string parent_output_directory(const Scene &scene);

    /**
     * The message of an input error of one run of a driver, "where: entry:
     * what": where is @p set_by_driver's description if the driver set the
     * entry (e.g. "Discretization" -> "spall compare (Discretization =
     * fe)"), else its location in @p base, the scene with the user's
     * overrides only. An error without an entry is its message alone.
     */
    std::string
    located(const Scene                              &base,
            const InputError                         &error,
            const std::map<std::string, std::string> &set_by_driver);

    /**
     * Run @p scene (a normal run into @p directory, on @p communicator,
     * talking on @p out) and return how it ended; an InputError (located by
     * @p locate) or any other exception ("internal error: ...") that stops
     * it becomes status "failed" with that message, so that a driver's
     * other runs still go. output_directory is @p directory in every case.
     */
    template <typename Locate>
    RunResult
    run_variant(const Scene       &scene,
                const std::string &directory,
                std::ostream      &out,
                const MPI_Comm     communicator,
                const Locate      &locate)
    {
      RunResult result{"failed", "", directory};
      try
        {
          result = run_scene(scene, RunMode::run, out, communicator);
          result.output_directory = directory;
        }
      catch (const InputError &e)
        {
          result.message = locate(e);
        }
      catch (const std::exception &e)
        {
          result.message = std::string("internal error: ") + e.what();
        }
      return result;
    }

    /** A CSV file of spall (statistics.csv, probes.csv) by column name. */
    using CsvColumns = std::map<std::string, std::vector<double>>;

    /**
     * The columns of the CSV file @p filename by name, without the " [unit]"
     * part; empty if the file cannot be read. Reading stops at a row with
     * another number of cells (a row cut off by a crash).
     */
    CsvColumns read_csv_columns(const std::string &filename);

    /**
     * A number as a CSV cell: ten digits as statistics.csv ("%.9e"), or
     * without decimals if @p integer; empty if not known or not finite.
     */
    std::string csv_number(const std::optional<double> &value,
                           const bool                   integer = false);

    /** @p text as one CSV cell (RFC 4180 quoting) on one line. */
    std::string csv_string(std::string text);

    /**
     * Run the plot script @p script (a path) with @p arguments by the first
     * interpreter of Output::python_candidates() that has matplotlib, and
     * return true. Without one, say so on @p err ("@p command: NO PLOT MADE:
     * ... @p written are written ...", with the command that makes the plot
     * later) and return false. Throws std::runtime_error if the script
     * fails.
     */
    bool run_plot_script(const std::string              &command,
                         const std::string              &script,
                         const std::vector<std::string> &arguments,
                         const std::string              &written,
                         std::ostream                   &out,
                         std::ostream                   &err);
  } // namespace Study
} // namespace Spall

#endif
