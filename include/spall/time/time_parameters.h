#ifndef spall_time_time_parameters_h
#define spall_time_time_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <spall/base/plausibility.h>

#include <algorithm>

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
      /** Guard: the automatic step may not shrink below this fraction of
       * the step at the start (0: off). */
      double min_time_step_fraction = 0.01;
      /** Guard: no node may move faster. Units: m/s. Negative: automatic
       * (automatic_speed_limit()), 0: off. */
      double speed_limit = -1;
      /**
       * Subcycling (doc/theory.md, "Subcycling"): the FE cells advance in
       * groups by their own stable step, powers of two of the global step
       * up to 2^subcycling_levels; 0: off (every node takes every step).
       */
      unsigned int subcycling_levels = 0;

      /**
       * The automatic speed limit: the larger of 3 times the fastest node
       * at the start (@p initial_speed, units m/s: a striking velocity or
       * an initial velocity) and the P-wave speed @p wave_speed (units:
       * m/s) of the undeformed material, which a material velocity could
       * only pass at a strain beyond 1.
       */
      static double
      automatic_speed_limit(const double initial_speed, const double wave_speed)
      {
        return std::max(3 * initial_speed, wave_speed);
      }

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
