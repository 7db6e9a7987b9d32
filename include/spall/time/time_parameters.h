#ifndef spall_time_time_parameters_h
#define spall_time_time_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <spall/base/plausibility.h>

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

      /** Number of steps of @p dt (units: s) to the end time. */
      unsigned long n_steps(const double dt) const;

      /**
       * A warning when the step @p dt (units: s) reaches the end time in
       * fewer than @p minimum_steps steps: it names Time/Time step if the
       * step is fixed, Time/End time otherwise, and the P-wave speed
       * @p wave_speed (units: m/s) that set the stable step.
       */
      Warnings plausibility_warnings(const double       dt,
                                     const double       wave_speed,
                                     const unsigned int minimum_steps) const;
    };
  } // namespace Time
} // namespace Spall

#endif
