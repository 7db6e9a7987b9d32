#include <spall/checkpoint/parameters.h>

namespace Spall
{
  namespace Checkpoint
  {
    void
    Parameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Checkpoint");
      {
        prm.declare_entry(
          "Step interval",
          "0",
          dealii::Patterns::Integer(0),
          "Write a checkpoint (the whole state of the run, into "
          "<Output directory>/checkpoint/) every this many steps; 0: not by "
          "steps. `spall SCENE.prm --resume` continues an interrupted run "
          "from its last checkpoint. Only the last complete checkpoint is "
          "kept; one being written never replaces it before it is whole.");
        prm.declare_entry(
          "Wall time interval",
          "1800",
          dealii::Patterns::Double(0),
          "Write a checkpoint when this much wall time has passed since the "
          "last one (or since the step loop started); 0: not by time. A run "
          "shorter than this writes none, and costs nothing for it. Units: "
          "s.");
      }
      prm.leave_subsection();
    }



    void
    Parameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Checkpoint");
      step_interval      = prm.get_integer("Step interval");
      wall_time_interval = prm.get_double("Wall time interval");
      prm.leave_subsection();
    }
  } // namespace Checkpoint
} // namespace Spall
