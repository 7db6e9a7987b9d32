#ifndef spall_checkpoint_parameters_h
#define spall_checkpoint_parameters_h

#include <deal.II/base/parameter_handler.h>

namespace Spall
{
  namespace Checkpoint
  {
    /**
     * Parameters of subsection "Checkpoint": how often a run saves its
     * whole state, so that `spall SCENE.prm --resume` can continue it after
     * an interruption (doc/user-guide.md, "Checkpoints and restart").
     */
    struct Parameters
    {
      /** A checkpoint every this many steps (0: not by steps). */
      unsigned int step_interval = 0;
      /** A checkpoint when this much wall time has passed since the last
       * one, or since the loop started (0: not by time). Units: s. */
      double wall_time_interval = 1800;

      static void declare_parameters(dealii::ParameterHandler &prm);
      void        parse_parameters(dealii::ParameterHandler &prm);

      /** Whether any checkpoint is written. */
      bool
      enabled() const
      {
        return step_interval > 0 || wall_time_interval > 0;
      }
    };
  } // namespace Checkpoint
} // namespace Spall

#endif
