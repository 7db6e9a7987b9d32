#include <spall/base/input_error.h>
#include <spall/time/time_parameters.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace Spall
{
  namespace Time
  {
    namespace
    {
      /**
       * The value of an entry that is a non-negative number or empty
       * (then @p if_empty); anything else is refused as @p entry with
       * "'text' " + @p refusal.
       */
      double
      optional_non_negative(const std::string &text,
                            const std::string &entry,
                            const double       if_empty,
                            const std::string &refusal)
      {
        if (text.empty())
          return if_empty;
        std::size_t used  = 0;
        double      value = 0;
        try
          {
            value = std::stod(text, &used);
          }
        catch (...)
          {
            used = 0;
          }
        if (used == 0 || used != text.size() || !std::isfinite(value) ||
            value < 0)
          throw InputError(entry, "'" + text + "' " + refusal);
        return value;
      }
    } // namespace



    void
    Parameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Time");
      {
        prm.declare_entry("End time",
                          "1e-4",
                          dealii::Patterns::Double(0),
                          "Simulated time at which the run stops. Units: s.");
        prm.declare_entry(
          "Time step",
          "",
          dealii::Patterns::Anything(),
          "Fixed time step; empty or 0 for the automatic stable step "
          "(safety factor times 2/sqrt(lambda_max) of M^-1 K, estimated by "
          "power iteration). A fixed step above the stable one is refused. "
          "Units: s.");
        prm.declare_entry("Safety factor",
                          "0.9",
                          dealii::Patterns::Double(0.01, 1.0),
                          "Fraction of the estimated stable time step used "
                          "by the automatic step. The power iteration "
                          "approaches the largest eigenvalue from below, so "
                          "keep a margin. Dimensionless.");
        prm.declare_entry("Maximum number of steps",
                          "100000000",
                          dealii::Patterns::Integer(1),
                          "The run stops (status 'step limit') after this "
                          "many steps.");
        prm.declare_entry("Energy error bound",
                          "0.05",
                          dealii::Patterns::Double(0),
                          "The run stops with an error when the energy "
                          "balance error |E_kin + W_int + W_damp - W_ext - "
                          "E_0| / max(E_kin, |W_int|, |W_ext|, E_0) exceeds "
                          "this fraction after the first 10 steps (W_int "
                          "includes the stabilisation energy). 0 disables "
                          "the guard. Dimensionless.");
        prm.declare_entry(
          "Minimum time step fraction",
          "0.01",
          dealii::Patterns::Double(0, 1),
          "The run stops (status 'failed') when the automatic step, which "
          "shrinks as the largest wave speed grows, has fallen below this "
          "fraction of the step at the start: the time step has collapsed "
          "(material stiffening without bound, e.g. crushed to a fraction "
          "of its volume), and the run would crawl on. The message names "
          "the time, the step, the wave speed and where it is largest. 0 "
          "disables the guard. Dimensionless.");
        prm.declare_entry(
          "Speed limit",
          "",
          dealii::Patterns::Anything(),
          "The run stops (status 'failed') when a node (particle, FE "
          "vertex, projectile) moves faster than this: material leaving at "
          "an unphysical speed, the sign of an instability. Empty: "
          "automatic, the larger of 3 times the fastest node at the start "
          "(the striking velocity, the initial velocity) and the P-wave "
          "speed of the undeformed material (a material velocity above it "
          "needs a strain beyond 1). 0 disables the guard. Units: m/s.");
        prm.declare_entry("Mass damping",
                          "0",
                          dealii::Patterns::Double(0),
                          "Mass-proportional damping coefficient c (force "
                          "-c m v), for dynamic relaxation towards a static "
                          "state. Its dissipated work enters the energy "
                          "balance. Units: 1/s.");
        prm.declare_entry(
          "Subcycling",
          "false",
          dealii::Patterns::Bool(),
          "Advance the FE cells in groups by their own stable step: a cell "
          "whose size over its wave speed is 2^k times the smallest cell's "
          "takes steps of 2^k times the global step (k up to Subcycling "
          "levels); particles, the overlap band, the cells next to it and "
          "the nodes a projectile can touch stay on the global step. Pays on "
          "graded far fields; the energy balance holds to second order at "
          "the end of each cycle of 2^k steps (doc/theory.md, "
          "\"Subcycling\"). Not with Time/Mass damping.");
        prm.declare_entry("Subcycling levels",
                          "3",
                          dealii::Patterns::Integer(1, 6),
                          "With Subcycling: the largest cell step is 2^this "
                          "times the global step.");
        prm.declare_entry("Eigenvalue iterations",
                          "40",
                          dealii::Patterns::Integer(1, 10000),
                          "Power iterations of the largest-eigenvalue "
                          "estimate for the stable time step.");
      }
      prm.leave_subsection();
    }



    void
    Parameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Time");
      {
        end_time = prm.get_double("End time");
        if (!(end_time > 0))
          throw InputError("Time/End time", "the end time must be positive");
        fixed_time_step = optional_non_negative(
          prm.get("Time step"),
          "Time/Time step",
          0,
          "is not a time step: give a non-negative number of seconds, or "
          "leave it empty for the automatic step");
        safety_factor          = prm.get_double("Safety factor");
        max_steps              = prm.get_integer("Maximum number of steps");
        energy_error_bound     = prm.get_double("Energy error bound");
        mass_damping           = prm.get_double("Mass damping");
        min_time_step_fraction = prm.get_double("Minimum time step fraction");
        speed_limit            = optional_non_negative(
          prm.get("Speed limit"),
          "Time/Speed limit",
          -1,
          "is not a speed: give a non-negative number of m/s (0 disables "
                     "the guard), or leave it empty for the automatic limit");
        eigenvalue_iterations = prm.get_integer("Eigenvalue iterations");
        subcycling_levels =
          prm.get_bool("Subcycling") ? prm.get_integer("Subcycling levels") : 0;
        if (subcycling_levels > 0 && mass_damping > 0)
          throw InputError("Time/Subcycling",
                           "subcycling does not take mass damping (Time/Mass "
                           "damping = " +
                             std::to_string(mass_damping) +
                             " 1/s); set one of them off");
      }
      prm.leave_subsection();
    }



    unsigned long
    Parameters::n_steps(const double dt) const
    {
      // The last step is shortened to end at the end time; a ratio within
      // round-off of an integer is that integer.
      return static_cast<unsigned long>(
        std::max(1., std::ceil(end_time / dt * (1 - 1e-12))));
    }



    Warnings
    Parameters::plausibility_warnings(const double       dt,
                                      const double       wave_speed,
                                      const unsigned int minimum_steps) const
    {
      Warnings            warnings;
      const unsigned long n = n_steps(dt);
      if (n >= minimum_steps)
        return warnings;
      std::ostringstream message;
      message << "the run reaches the end time " << end_time << " s in " << n
              << (n == 1 ? " step" : " steps") << " of " << dt
              << " s; the usual resolution is at least " << minimum_steps
              << " steps to the end time (hundreds or more). ";
      if (fixed_time_step > 0)
        message << "Set a smaller Time/Time step or a later end time";
      else
        message << "The automatic step follows from the P-wave speed "
                << wave_speed
                << " m/s and the particle or cell size: check the "
                   "material's units (density in kg/m^3, moduli in Pa) or "
                   "set a later end time";
      warnings.emplace_back(fixed_time_step > 0 ? "Time/Time step"
                                                : "Time/End time",
                            message.str());
      return warnings;
    }
  } // namespace Time
} // namespace Spall
