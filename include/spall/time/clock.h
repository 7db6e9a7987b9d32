#ifndef spall_time_clock_h
#define spall_time_clock_h

#include <algorithm>

namespace Spall
{
  namespace Time
  {
    /**
     * Where the explicit loop is: time, step count, the step in use and the
     * one last taken, and when it ends. Everything a restart needs to know
     * of the loop's progress is here (as Lethe's SimulationControl).
     */
    struct Clock
    {
      /** Time of the current level t^n. Units: s. */
      double t = 0;
      /** Steps taken so far (n). */
      unsigned int step = 0;
      /** The step in use, the stable step times the safety factor or the
       * fixed step; it only shrinks during a run. Units: s. */
      double dt = 0;
      /** The step last taken, t^n - t^{n-1} (0 before the first). Units: s. */
      double h_prev = 0;
      /** Time at which the run ends. Units: s. */
      double end_time = 0;
      /** Steps after which the run ends in any case. */
      unsigned int max_steps = 0;

      /** Whether t^n is the last level: the end time or the step limit. */
      bool
      at_end() const
      {
        return !before_end_time() || step >= max_steps;
      }

      /** Whether t^n lies before the end time (to a relative 1e-12). */
      bool
      before_end_time() const
      {
        return t < end_time * (1 - 1e-12);
      }

      /** The next step from t^n, shortened to land on the end time. */
      double
      next_step() const
      {
        return at_end() ? 0.0 : std::min(dt, end_time - t);
      }
    };
  } // namespace Time
} // namespace Spall

#endif
