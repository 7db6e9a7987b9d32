#ifndef spall_run_run_h
#define spall_run_run_h

#include <deal.II/base/mpi.h>

#include <spall/scene/scene.h>

#include <iostream>
#include <string>

namespace Spall
{
  /** What a run ended with. */
  struct RunResult
  {
    /** "completed", "validated", "step limit" or "failed". */
    std::string status;
    /** Why it failed, if it did. */
    std::string message;
    /** Directory the output went to (empty for --validate). */
    std::string output_directory;
  };

  /** How run_scene() runs a scene. */
  enum class RunMode
  {
    /** Build and check everything up to the first step; write nothing. */
    validate,
    /** From the start. */
    run,
    /**
     * From the last checkpoint in the output directory (spall --resume),
     * or from the start if there is none.
     */
    resume
  };

  /**
   * Build and run the scene: set-up (particles, shape functions, boundary
   * conditions, stable time step), then the explicit time loop with output.
   * With @p mode = RunMode::validate everything up to the first step is
   * built and checked, but nothing is written; with RunMode::resume the
   * loop continues from the last checkpoint. Input errors throw InputError
   * (before anything is written); a run that fails during the time loop (NaN,
   * energy guard) returns status "failed" after writing its summary.
   *
   * The run is spread over the ranks of @p communicator (every rank of it
   * must call this); rank 0 of it talks on @p out and writes the files that
   * are not per rank. A study that runs several scenes side by side gives
   * each rank MPI_COMM_SELF.
   *
   * Plausibility warnings (a material constant outside the usual range,
   * too few steps to the end time or per load duration) go to
   * @p warnings as "spall: warning: FILE:LINE: Entry: ..." lines (rank 0
   * only) and into summary.json; with Output/Strict = true the first one
   * is thrown as an InputError instead.
   */
  RunResult run_scene(const Scene   &scene,
                      const RunMode  mode,
                      std::ostream  &out,
                      const MPI_Comm communicator = MPI_COMM_WORLD,
                      std::ostream  &warnings     = std::cerr);
} // namespace Spall

#endif
