#ifndef spall_run_run_h
#define spall_run_run_h

#include <spall/scene/scene.h>

#include <iosfwd>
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

  /**
   * Build and run the scene: set-up (particles, shape functions, boundary
   * conditions, stable time step), then the explicit time loop with output.
   * With @p validate_only everything up to the first step is built and
   * checked, but nothing is written. Input errors throw InputError (before
   * anything is written); a run that fails during the time loop (NaN,
   * energy guard) returns status "failed" after writing its summary.
   */
  RunResult
  run_scene(const Scene &scene, const bool validate_only, std::ostream &out);
} // namespace Spall

#endif
