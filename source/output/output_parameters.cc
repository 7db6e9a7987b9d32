#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/output/output_parameters.h>

#include <cmath>

namespace Spall
{
  namespace Output
  {
    void
    Parameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Output");
      {
        prm.declare_entry("Output directory",
                          "spall-output",
                          dealii::Patterns::Anything(),
                          "Directory for all output of the run (created if "
                          "missing; files of an earlier run are "
                          "overwritten). Nothing is written there before "
                          "the scene has been checked.");
        prm.declare_entry("Output interval",
                          "0",
                          dealii::Patterns::Double(0),
                          "Simulated time between two particle outputs "
                          "(VTU files in the .pvd series); 0 writes the "
                          "first and last state only. Units: s.");
        prm.declare_entry("Statistics interval",
                          "10",
                          dealii::Patterns::Integer(1),
                          "Steps between two rows of statistics.csv and "
                          "probes.csv (the first and last step are always "
                          "written).");
        prm.declare_entry("Write particles",
                          "true",
                          dealii::Patterns::Bool(),
                          "Write the particles as VTU files with a .pvd "
                          "time series.");
        prm.declare_entry("Write FE mesh",
                          "true",
                          dealii::Patterns::Bool(),
                          "Write the FE mesh (fe and coupled runs) as VTU "
                          "files (PVTU under MPI) in the same .pvd time "
                          "series.");
        prm.declare_entry("Probe points",
                          "",
                          dealii::Patterns::Anything(),
                          "Points where displacement, velocity (MLS "
                          "interpolated) and stress (MLS interpolant of the "
                          "particle stresses) are written to probes.csv every "
                          "statistics interval: 'x, y, z; x, y, z; ...' "
                          "(dim values each). Units: m.");
        prm.declare_entry("Test mode",
                          "false",
                          dealii::Patterns::Bool(),
                          "Suppress wall-clock dependent output (timers, "
                          "progress) so that the printed numbers can be "
                          "compared across machines.");
        prm.declare_entry("Strict",
                          "false",
                          dealii::Patterns::Bool(),
                          "Make every plausibility warning an error: a "
                          "material constant outside the usual range of "
                          "concrete, fewer than 10 steps to the end time, a "
                          "load duration resolved by fewer than 10 steps. "
                          "With false they are printed (stderr, "
                          "summary.json) and the run goes on; with true the "
                          "first one stops it as invalid input (exit "
                          "status 1, nothing written).");
      }
      prm.leave_subsection();
    }



    void
    Parameters::parse_parameters(dealii::ParameterHandler &prm,
                                 const unsigned int        dim)
    {
      prm.enter_subsection("Output");
      {
        directory = prm.get("Output directory");
        if (directory.empty())
          throw InputError("Output/Output directory",
                           "the output directory must not be empty");
        output_interval  = prm.get_double("Output interval");
        statistics_every = prm.get_integer("Statistics interval");
        write_particles  = prm.get_bool("Write particles");
        write_fe_mesh    = prm.get_bool("Write FE mesh");
        test_mode        = prm.get_bool("Test mode");
        strict           = prm.get_bool("Strict");
        probe_points.clear();
        for (const std::string &p :
             dealii::Utilities::split_string_list(prm.get("Probe points"), ';'))
          {
            if (p.empty())
              continue;
            const auto parts = dealii::Utilities::split_string_list(p, ',');
            if (parts.size() != dim)
              throw InputError("Output/Probe points",
                               "probe point '" + p + "' has " +
                                 std::to_string(parts.size()) +
                                 " coordinates, expected " +
                                 std::to_string(dim));
            std::array<double, 3> x = {{0, 0, 0}};
            for (unsigned int d = 0; d < dim; ++d)
              {
                try
                  {
                    x[d] = dealii::Utilities::string_to_double(parts[d]);
                  }
                catch (...)
                  {
                    throw InputError("Output/Probe points",
                                     "'" + parts[d] + "' is not a number");
                  }
                if (!std::isfinite(x[d]))
                  throw InputError("Output/Probe points",
                                   "coordinates must be finite");
              }
            probe_points.push_back(x);
          }
      }
      prm.leave_subsection();
    }
  } // namespace Output
} // namespace Spall
