#include <deal.II/base/mpi.h>

#include <spall/base/deterministic_sum.h>
#include <spall/base/input_error.h>
#include <spall/base/point_string.h>
#include <spall/checkpoint/archive.h>
#include <spall/time/central_difference.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace Spall
{
  namespace Time
  {
    template <int dim>
    CentralDifference<dim>::CentralDifference(
      Model<dim>                   &model,
      const Parameters             &parameters,
      const dealii::Tensor<1, dim> *gravity_acceleration,
      dealii::TimerOutput          &timer)
      : model(model)
      , parameters(parameters)
      , has_gravity(gravity_acceleration != nullptr)
      , has_external(model.boundary_conditions().has_pressure() ||
                     gravity_acceleration != nullptr)
      , timer(timer)
    {
      if (has_gravity)
        gravity = *gravity_acceleration;
      time.end_time  = parameters.end_time;
      time.max_steps = parameters.max_steps;
      // Subcycling: the levels are the model's (a resumed loop, which
      // skips start(), needs them as much).
      top   = model.top_level();
      level = model.node_levels();
      AssertThrow(top == 0 || level.size() == model.n_nodes(),
                  dealii::ExcInternalError());
      level_step_to.assign(top + 1, 0.0);
      level_weight.assign(top + 1, 1.0);
      advancing_now = advancing_next = top;
    }



    template <int dim>
    void
    CentralDifference<dim>::choose_time_step()
    {
      {
        dealii::TimerOutput::Scope scope(timer, "stable time step");
        lambda_max =
          model.max_eigenvalue_estimate(parameters.eigenvalue_iterations);
      }
      if (!(lambda_max > 0) || !std::isfinite(lambda_max))
        throw InputError("",
                         "could not estimate the stable time step "
                         "(largest eigenvalue " +
                           std::to_string(lambda_max) + ")");
      const double omega = std::sqrt(lambda_max);
      const double xi    = parameters.mass_damping / (2 * omega);
      stable_time_step   = 2 / omega * (std::sqrt(1 + xi * xi) - xi);
      if (parameters.fixed_time_step > 0)
        {
          if (parameters.fixed_time_step > stable_time_step)
            {
              std::ostringstream message;
              message << "the time step " << parameters.fixed_time_step
                      << " s is above the stable time step " << stable_time_step
                      << " s of this model (2/sqrt(lambda_max), lambda_max = "
                      << lambda_max
                      << " 1/s^2 by power iteration); use at most "
                      << parameters.safety_factor * stable_time_step
                      << " s, or leave it empty for the automatic step";
              throw InputError("Time/Time step", message.str());
            }
          time.dt = parameters.fixed_time_step;
        }
      else
        time.dt = parameters.safety_factor * stable_time_step;

      // Subcycling: the nodes of level l advance by 2^l dt, the finer ones
      // held; that step must be stable for them too (the levels come from
      // a per-cell estimate). Else the global step shrinks until it is.
      subcycling_stable_steps.clear();
      for (unsigned int l = 1; l <= model.top_level(); ++l)
        {
          double lambda_l = 0;
          {
            dealii::TimerOutput::Scope scope(timer, "stable time step");
            lambda_l =
              model.max_eigenvalue_estimate(parameters.eigenvalue_iterations,
                                            l);
          }
          const double stable_l = lambda_l > 0
                                    ? 2 / std::sqrt(lambda_l)
                                    : std::numeric_limits<double>::infinity();
          subcycling_stable_steps.push_back(stable_l);
          if (std::ldexp(time.dt, l) <= parameters.safety_factor * stable_l)
            continue;
          if (parameters.fixed_time_step > 0)
            {
              std::ostringstream message;
              message << "with Time/Subcycling, the FE nodes of level " << l
                      << " advance by " << (1u << l)
                      << " times the fixed step, " << std::ldexp(time.dt, l)
                      << " s, above their stable step " << stable_l
                      << " s times the safety factor; use a step of at most "
                      << parameters.safety_factor * stable_l / (1u << l)
                      << " s, or set Time/Subcycling = false";
              throw InputError("Time/Time step", message.str());
            }
          time.dt = parameters.safety_factor * stable_l / (1u << l);
        }
    }



    template <int dim>
    void
    CentralDifference<dim>::external_force(const double t)
    {
      if (!has_external)
        return;
      const unsigned int n = model.n_nodes();
      const auto        &m = model.mass();
      f_ext.assign(n, dealii::Tensor<1, dim>());
      model.boundary_conditions().add_pressure_load(t, f_ext);
      if (has_gravity)
        for (unsigned int i = 0; i < n; ++i)
          f_ext[i] += m[i] * gravity;
    }



    template <int dim>
    void
    CentralDifference<dim>::start()
    {
      const unsigned int n = model.n_nodes();
      const auto        &m = model.mass();
      const auto        &v = model.velocity;
      f_int.resize(n);
      a.resize(n);
      dv.resize(n);
      cycling       = top > 0;
      advancing_now = advancing_next = top;
      {
        dealii::TimerOutput::Scope scope(timer, "internal forces");
        energy.stabilization = model.compute_forces(time.dt, f_int);
        energy.hourglass     = model.hourglass_energy();
      }
      external_force(0);
      for (unsigned int i = 0; i < n; ++i)
        {
          a[i] = f_int[i];
          if (has_external)
            a[i] += f_ext[i];
          a[i] /= m[i];
        }
      energy.kinetic = deterministic_sum(
        n,
        [&](const unsigned int i) { return 0.5 * m[i] * v[i].norm_square(); },
        model.get_communicator());
      energy.initial_energy = energy.kinetic;
      dt_0                  = time.dt;
      wave_speed_0          = model.max_wave_speed();
      double fastest        = 0;
      for (unsigned int i = 0; i < n; ++i)
        fastest = std::max(fastest, v[i].norm());
      fastest = dealii::Utilities::MPI::max(fastest, model.get_communicator());
      speed_limit_ =
        parameters.speed_limit >= 0
          ? parameters.speed_limit
          : Parameters::automatic_speed_limit(fastest, wave_speed_0);
    }



    template <int dim>
    void
    CentralDifference<dim>::begin_level()
    {
      final_level = time.at_end();
      // The stable step scales with the inverse of the largest wave speed:
      // every 10 steps (an impact stiffens the
      // crushed material within tens of steps) it is checked against the one at
      // the start and the step shrinks (never grows) with it. While the
      // loop cycles, the step changes at the start of a cycle only (the
      // first multiple of the cycle from 10 steps on).
      const unsigned int cycle = 1u << top;
      const unsigned int check_every =
        cycling ? cycle * ((10 + cycle - 1) / cycle) : 10;
      if (time.step > 0 && time.step % check_every == 0 &&
          parameters.fixed_time_step == 0)
        {
          dealii::Point<dim> where;
          const double       c_now = model.max_wave_speed(&where);
          if (c_now > wave_speed_0)
            time.dt = std::min(time.dt, dt_0 * wave_speed_0 / c_now);
          const double fraction = parameters.min_time_step_fraction;
          if (fraction > 0 && time.dt < fraction * dt_0 && collapse.empty())
            {
              std::ostringstream s;
              s << "time step collapsed: the step fell to " << time.dt
                << " s, below Time/Minimum time step fraction = " << fraction
                << " of the step at the start, " << dt_0 << " s, at time "
                << time.t << " s (step " << time.step
                << "): the largest P-wave speed is " << c_now << " m/s at "
                << point_string(where) << " (" << wave_speed_0
                << " m/s at the start): the material there has stiffened "
                   "(crushed, compacted) beyond what the run can follow";
              collapse = s.str();
            }
        }
      h                  = time.next_step();
      const double h_avg = 0.5 * (time.h_prev + h);
      // v^{n-1/2} -> v^{n+1/2} (for the final level, v^{n-1/2} -> v^n).
      const double c = parameters.mass_damping;
      step_to        = final_level ? 0.5 * time.h_prev : h_avg;
      d1             = 1 - 0.5 * c * step_to;
      d2             = 1 / (1 + 0.5 * c * step_to);
      if (top == 0)
        return;
      // Subcycling: at the start of a cycle, the loop goes on cycling if
      // the whole cycle fits before the end at this step (so no step of it
      // is shortened); otherwise every node takes every step from here.
      const bool cycled = cycling;
      const bool start  = time.step % cycle == 0;
      if (cycling && start &&
          !(time.t + cycle * time.dt < time.end_time * (1 - 1e-12) &&
            std::uint64_t(time.step) + cycle <= time.max_steps))
        cycling = false;
      advancing_now = cycled && !start ? advancing_at(time.step) : top;
      for (unsigned int l = 0; l <= top; ++l)
        {
          level_step_to[l] = 0;
          level_weight[l]  = 1;
          if (l > advancing_now)
            continue;
          // The interval that ends at t^n and the one that starts there.
          const double before = (cycled ? 1u << l : 1u) * time.h_prev;
          const double after  = (cycling ? 1u << l : 1u) * h;
          level_step_to[l] =
            final_level ? 0.5 * before : 0.5 * (before + after);
          if (level_step_to[l] > 0)
            level_weight[l] = 0.5 * before / level_step_to[l];
        }
    }



    template <int dim>
    unsigned int
    CentralDifference<dim>::advancing_at(const unsigned int n) const
    {
      // The levels l with 2^l dividing n.
      unsigned int l = 0;
      while (l < top && n % (2u << l) == 0)
        ++l;
      return l;
    }



    template <int dim>
    void
    CentralDifference<dim>::update_velocity()
    {
      dealii::TimerOutput::Scope scope(timer, "time integration");
      auto                      &v = model.velocity;
      if (top > 0)
        {
          // Subcycling (no damping): the nodes that advance now, each with
          // its level's step.
          tbb::parallel_for(tbb::blocked_range<unsigned int>(0,
                                                             model.n_nodes(),
                                                             4096),
                            [&](const tbb::blocked_range<unsigned int> &r) {
                              for (unsigned int i = r.begin(); i < r.end(); ++i)
                                v[i] += level_step_to[level[i]] * a[i];
                            });
          return;
        }
      tbb::parallel_for(tbb::blocked_range<unsigned int>(0,
                                                         model.n_nodes(),
                                                         4096),
                        [&](const tbb::blocked_range<unsigned int> &r) {
                          for (unsigned int i = r.begin(); i < r.end(); ++i)
                            v[i] = (d1 * v[i] + step_to * a[i]) * d2;
                        });
    }



    template <int dim>
    void
    CentralDifference<dim>::apply_constraints()
    {
      dealii::TimerOutput::Scope scope(timer, "velocity constraints");
      model.constraints().apply(model.velocity,
                                time.t + 0.5 * h,
                                dv,
                                constrained);
    }



    template <int dim>
    void
    CentralDifference<dim>::advance()
    {
      dealii::TimerOutput::Scope scope(timer, "time integration");
      const unsigned int         n            = model.n_nodes();
      auto                      &u            = model.displacement;
      const auto                &v            = model.velocity;
      const MPI_Comm             communicator = model.get_communicator();
      work_int                                = deterministic_sum(
        n,
        [&](const unsigned int i) {
          const dealii::Tensor<1, dim> du = h * v[i];
          u[i] += du;
          return du * f_int[i];
        },
        communicator);
      work_ext = 0;
      if (has_external)
        work_ext = deterministic_sum(
          n,
          [&](const unsigned int i) { return h * v[i] * f_ext[i]; },
          communicator);
      time.t += h;
      ++time.step;
      time.h_prev = h;
    }



    template <int dim>
    void
    CentralDifference<dim>::compute_forces()
    {
      dealii::TimerOutput::Scope scope(timer, "internal forces");
      // Subcycling: the levels that advance at t^{n+1}, in the mode of the
      // step just taken (a cycle's start has them all).
      advancing_next = top;
      if (top > 0 && cycling && time.step % (1u << top) != 0)
        advancing_next = advancing_at(time.step);
      energy.stabilization =
        model.compute_forces(h, f_int, false, advancing_next);
      energy.hourglass = model.hourglass_energy();
    }



    template <int dim>
    void
    CentralDifference<dim>::complete_step()
    {
      if (top > 0)
        {
          complete_subcycled_step();
          return;
        }
      external_force(time.t);
      dealii::TimerOutput::Scope scope(timer, "time integration");
      const unsigned int         n            = model.n_nodes();
      const auto                &m            = model.mass();
      const auto                &v            = model.velocity;
      const MPI_Comm             communicator = model.get_communicator();
      work_int += deterministic_sum(
        n,
        [&](const unsigned int i) {
          a[i] = f_int[i];
          if (has_external)
            a[i] += f_ext[i];
          a[i] /= m[i];
          return h * v[i] * f_int[i];
        },
        communicator);
      if (has_external)
        work_ext += deterministic_sum(
          n,
          [&](const unsigned int i) { return h * v[i] * f_ext[i]; },
          communicator);
      energy.internal_work -= 0.5 * work_int;
      energy.external_work += 0.5 * work_ext;
    }



    template <int dim>
    void
    CentralDifference<dim>::complete_subcycled_step()
    {
      // The level's provisional second halves (complete_energies()) give
      // way to the real ones.
      energy.internal_work += subcycling_work_int;
      energy.external_work -= subcycling_work_ext;
      subcycling_work_int = subcycling_work_ext = 0;
      // The nodes that advance at t^{n+1} take its forces; the others
      // hold theirs (and the external forces they had) until they do.
      if (has_external)
        {
          f_ext.swap(f_ext_new);
          external_force(time.t);
          f_ext.swap(f_ext_new);
        }
      dealii::TimerOutput::Scope scope(timer, "time integration");
      const unsigned int         n            = model.n_nodes();
      const auto                &m            = model.mass();
      const auto                &v            = model.velocity;
      const MPI_Comm             communicator = model.get_communicator();
      const unsigned int         E            = advancing_next;
      // The second half of the work over the interval each advancing node
      // has just completed, 2^level h (h once the loop stops cycling).
      auto interval = [&](const unsigned int i) {
        return cycling ? std::ldexp(h, level[i]) : h;
      };
      work_int += deterministic_sum(
        n,
        [&](const unsigned int i) {
          if (level[i] > E)
            return 0.0;
          if (has_external)
            f_ext[i] = f_ext_new[i];
          a[i] = f_int[i];
          if (has_external)
            a[i] += f_ext[i];
          a[i] /= m[i];
          return interval(i) * v[i] * f_int[i];
        },
        communicator);
      if (has_external)
        work_ext += deterministic_sum(
          n,
          [&](const unsigned int i) {
            return level[i] > E ? 0.0 : interval(i) * v[i] * f_ext[i];
          },
          communicator);
      energy.internal_work -= 0.5 * work_int;
      energy.external_work += 0.5 * work_ext;
    }



    template <int dim>
    void
    CentralDifference<dim>::checkpoint(Checkpoint::Archive &archive)
    {
      archive.section("time integrator");
      archive(time, energy, final_level, h, step_to, d1, d2, dt_0);
      archive(wave_speed_0, speed_limit_, max_speed_now, max_speed_run);
      archive(fastest_node, fastest_here, collapse, finite_time);
      archive(finite_energy, f_int, f_ext, a, dv, constrained);
      archive(pending_reaction_work, pending_damping_work, later, work_int);
      archive(work_ext, stable_time_step, lambda_max);
      archive(cycling, advancing_now, advancing_next, level_step_to);
      archive(level_weight, subcycling_work_int, subcycling_work_ext);
    }



#define INSTANTIATE(dim) template class CentralDifference<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Time
} // namespace Spall
