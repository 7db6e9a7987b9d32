#ifndef spall_output_output_parameters_h
#define spall_output_output_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <string>
#include <vector>

namespace Spall
{
  namespace Output
  {
    /** Parameters of subsection "Output". */
    struct Parameters
    {
      std::string  directory        = "spall-output";
      double       output_interval  = 0;
      unsigned int statistics_every = 10;
      bool         write_particles  = true;
      bool         write_fe_mesh    = true;
      bool         test_mode        = false;
      /** Whether plausibility warnings are errors (entry "Strict"). */
      bool                               strict = false;
      std::vector<std::array<double, 3>> probe_points;

      static void declare_parameters(dealii::ParameterHandler &prm);
      void        parse_parameters(dealii::ParameterHandler &prm,
                                   const unsigned int        dim);
    };
  } // namespace Output
} // namespace Spall

#endif
