#ifndef spall_time_time_parameters_h
#define spall_time_time_parameters_h

#include <deal.II/base/parameter_handler.h>

namespace Spall
{
  namespace Time
  {
    /** Parameters of subsection "Time". */
    struct Parameters
    {
      double       end_time              = 1e-4;
      double       fixed_time_step       = 0;
      double       safety_factor         = 0.9;
      unsigned int max_steps             = 100000000;
      double       energy_error_bound    = 0.05;
      double       mass_damping          = 0;
      unsigned int eigenvalue_iterations = 40;

      static void declare_parameters(dealii::ParameterHandler &prm);
      void        parse_parameters(dealii::ParameterHandler &prm);
    };
  } // namespace Time
} // namespace Spall

#endif
