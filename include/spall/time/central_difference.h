#ifndef spall_time_central_difference_h
#define spall_time_central_difference_h

#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>

#include <spall/base/config.h>
#include <spall/model/model.h>
#include <spall/time/clock.h>
#include <spall/time/time_parameters.h>

#include <string>
#include <vector>

namespace Spall
{
  namespace Checkpoint
  {
    class Archive;
  }

  namespace Time
  {
    /**
     * The energies of the body at the current level t^n and their balance
     * kinetic + internal + damping - external - initial = 0, which the
     * loop keeps to O(dt^2). Units: J (error: relative, dimensionless).
     */
    struct EnergyBalance
    {
      double kinetic = 0;
      /** Work of the internal forces, stabilisation included. */
      double internal_work = 0;
      /** Energy stored in the stabilisation (pair penalty). */
      double stabilization = 0;
      /** Hourglass energy of reduced FE integration (stored or
       * dissipated). */
      double hourglass = 0;
      /** Work of pressure, gravity and reaction forces. */
      double external_work = 0;
      /** Work done against the mass damping. */
      double damping_work = 0;
      /** Kinetic energy at t = 0. */
      double initial_energy = 0;
      /** |balance| / the largest term at t^n, and its maximum after the
       * first ten steps (where the energies are round-off). */
      double error = 0, max_error = 0;

      /** Internal energy without the stabilisation and hourglass. */
      double
      internal() const
      {
        return internal_work - stabilization - hourglass;
      }
    };



    /**
     * The explicit loop of a model (doc/design.md §6): (damped) central
     * differences with lumped masses, v^{n+1/2} = v^{n-1/2} + dt a^n,
     * velocity constraints after each velocity update, u^{n+1} = u^n +
     * dt v^{n+1/2}, forces at t^{n+1}; and the energy bookkeeping of each
     * level. A run calls the phases of one level in this order:
     * begin_level(), update_velocity(), apply_constraints(),
     * complete_energies(), guard(), then (unless at_end()) advance(),
     * compute_forces(), complete_step().
     *
     * Implemented in source/time/central_difference.cc, the energy
     * bookkeeping and the guards in source/time/energy_balance.cc.
     */
    template <int dim>
    class CentralDifference
    {
    public:
      using Vector = std::vector<dealii::Tensor<1, dim>>;

      /**
       * The loop of @p model with the end time, steps and damping of
       * @p parameters; gravity (body force m g) if @p gravity is non-null.
       * Phases are timed in @p timer.
       */
      CentralDifference(Model<dim>                   &model,
                        const Parameters             &parameters,
                        const dealii::Tensor<1, dim> *gravity,
                        dealii::TimerOutput          &timer);

      /**
       * The stable step 2/omega (sqrt(1 + xi^2) - xi) from the largest
       * eigenvalue omega^2 of M^-1 K (power iteration) and the damping
       * ratio xi of the highest mode; the step in use is the safety factor
       * times it, or the fixed step. Throws InputError if the estimate
       * fails or the fixed step is above the stable one. With subcycling,
       * the step is also at most the safety factor times the stable step
       * of the nodes of level l (the finer ones held) over 2^l, for each
       * level l (a fixed step above it is refused).
       */
      void choose_time_step();

      /** Forces, accelerations and kinetic energy at t = 0. */
      void start();

      /**
       * The loop's state between two levels (after complete_step(), or
       * after start()) into or from @p archive: clock, energies, guards,
       * forces and accelerations. A loaded loop goes on with
       * begin_level(), instead of start().
       */
      void checkpoint(Checkpoint::Archive &archive);

      /** Start level t^n: the step from it, the step's damping factors. */
      void begin_level();
      /** v^{n-1/2} -> v^{n+1/2} (at the last level, -> v^n). */
      void update_velocity();
      /** Velocity constraints at t^n + h/2, as reaction impulses. */
      void apply_constraints();
      /**
       * The energies of t^n, reaction and damping work included, and the
       * balance error. Implemented in energy_balance.cc.
       */
      void complete_energies();
      /**
       * "" while the run is sound; otherwise why it must stop, naming the
       * time, the step, the place and the quantity: non-finite values; a
       * node faster than Time/Speed limit; an automatic step that has
       * collapsed below Time/Minimum time step fraction of the first; an
       * energy error above Time/Energy error bound. Implemented in
       * energy_balance.cc.
       */
      std::string guard() const;
      /** Whether the energies of this level are finite (the non-finite
       * guard has not tripped). */
      bool level_is_finite() const;
      /**
       * After the non-finite guard: the clock and energies of the last
       * level whose energies were finite, so that what is reported (the
       * summary) is consistent with what was written before.
       */
      void rewind_to_last_finite_level();
      /** Whether t^n is the last level (end time or step limit). */
      bool
      at_end() const
      {
        return final_level;
      }
      /** u^n -> u^{n+1}, t^n -> t^{n+1}, the first half of the works. */
      void advance();
      /**
       * Internal forces at t^{n+1} after a material update over the step;
       * throws std::runtime_error if the material fails.
       */
      void compute_forces();
      /** External forces and accelerations at t^{n+1}, the works' second
       * half. */
      void complete_step();

      const Clock &
      clock() const
      {
        return time;
      }
      const EnergyBalance &
      energies() const
      {
        return energy;
      }
      /** The step last used to advance (0 at the last level). */
      double
      last_step() const
      {
        return h;
      }
      /** The stable step and the eigenvalue it came from (1/s^2). */
      double stable_time_step = 0, lambda_max = 0;
      /** Subcycling: the stable step of the nodes of each level 1, 2, ...
       * (those below held), by power iteration. Units: s. */
      std::vector<double> subcycling_stable_steps;
      /** The speed limit in force (m/s; 0: none), set by start(). */
      double
      speed_limit() const
      {
        return speed_limit_;
      }
      /** The largest node speed of this level (v^{n+1/2}, over all ranks),
       * as complete_energies() found it for the speed guard. Units: m/s. */
      double
      speed_now() const
      {
        return max_speed_now;
      }
      /** The largest node speed of any level so far. Units: m/s. */
      double
      max_speed() const
      {
        return max_speed_run;
      }

    private:
      /** Pressure and gravity at time @p t into f_ext (if there are any). */
      void external_force(const double t);

      Model<dim>            &model;
      const Parameters      &parameters;
      const bool             has_gravity;
      dealii::Tensor<1, dim> gravity;
      const bool             has_external;
      dealii::TimerOutput   &timer;

      Clock         time;
      EnergyBalance energy;
      bool          final_level = false;
      /** The step from t^n (0 at the last level), the velocity update's
       * step (h_prev + h) / 2 and its damping factors. */
      double h = 0, step_to = 0, d1 = 1, d2 = 1;
      /** The step and largest wave speed at the start. */
      double dt_0 = 0, wave_speed_0 = 0;
      /** The speed guard's limit, the largest speed of this level (over
       * all ranks) and of the run, and this rank's fastest node. Units:
       * m/s. */
      double       speed_limit_ = 0, max_speed_now = 0, max_speed_run = 0;
      unsigned int fastest_node = 0;
      bool         fastest_here = false;
      /** Why the step collapsed ("" while it has not). */
      std::string collapse;
      /** The clock and energies of the last level with finite energies. */
      Clock         finite_time;
      EnergyBalance finite_energy;

      Vector f_int, f_ext, a;
      /** Constraint corrections and the nodes they touch. */
      Vector                  dv;
      std::vector<index_type> constrained;
      /** Work of the reaction and damping forces that belongs to t^{n+1}. */
      double pending_reaction_work = 0, pending_damping_work = 0;
      /** Each node's share of the damping work of t^{n+1} (damping only). */
      std::vector<double> later;
      /** First halves of the step's internal and external work. */
      double work_int = 0, work_ext = 0;

      /**
       * Subcycling (Time/Subcycling, doc/theory.md "Subcycling"): node i
       * advances every 2^level[i] steps, at the steps that 2^level[i]
       * divides, with the velocity update v += (H_prev + H) / 2 a and its
       * own force, held (and its work counted with it) in between; its
       * displacement moves with its velocity at every step, so the
       * cells around it see it on its straight path. The loop cycles while
       * a whole cycle of 2^top steps fits before the end; from the cycle
       * that does not, every node takes every step, so that the run ends
       * with all nodes at t^n.
       */
      std::vector<unsigned char> level;
      unsigned int               top     = 0;
      bool                       cycling = false;
      /** The highest level that advances at t^n, and at t^{n+1}. */
      unsigned int advancing_now = 0, advancing_next = 0;
      /** Per level, at t^n: the velocity update's step (0: the level does
       * not advance), the weight of v^n between v^{n-1/2} and v^{n+1/2}. */
      std::vector<double> level_step_to, level_weight;
      /** External forces of t^{n+1} before the advancing nodes take them. */
      Vector f_ext_new;
      /** The provisional second halves of the internal and external work
       * of the nodes between their updates, booked at this level. */
      double subcycling_work_int = 0, subcycling_work_ext = 0;

      /** complete_step() with subcycling. */
      void complete_subcycled_step();
      /** The highest level that advances at step @p n while cycling. */
      unsigned int advancing_at(const unsigned int n) const;
    };
  } // namespace Time
} // namespace Spall

#endif
