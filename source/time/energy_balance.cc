// CentralDifference<dim>: the energies of a level and the guards.
#include <deal.II/base/array_view.h>
#include <deal.II/base/mpi.h>

#include <spall/base/deterministic_sum.h>
#include <spall/time/central_difference.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace Spall
{
  namespace Time
  {
    template <int dim>
    void
    CentralDifference<dim>::complete_energies()
    {
      {
        dealii::TimerOutput::Scope scope(timer, "time integration");
        const unsigned int         n            = model.n_nodes();
        const auto                &m            = model.mass();
        const auto                &v            = model.velocity;
        const double               c            = parameters.mass_damping;
        const MPI_Comm             communicator = model.get_communicator();
        const double               h_prev       = time.h_prev;

        // Energies of t^n. v^n = v^{n-1/2} + w (v^{n+1/2} - v^{n-1/2}) with
        // w = (h_prev / 2) / step_to, and v^{n-1/2} recovered from the
        // update, ((v^{n+1/2} - dv) / d2 - step_to a^n) / d1. The dense
        // pass takes dv = 0; constrained nodes are corrected sparsely below.
        // With subcycling (no damping) each node has its level's step and
        // weight; a node that does not advance at t^n has v^{n-1/2} =
        // v^{n+1/2}.
        const double w_0 = step_to > 0 ? 0.5 * h_prev / step_to : 1.0;
        auto         w   = [&](const unsigned int i) {
          return top == 0 ? w_0 : level_weight[level[i]];
        };
        auto previous = [&](const unsigned int            i,
                            const dealii::Tensor<1, dim> &correction) {
          if (top > 0)
            return dealii::Tensor<1, dim>(v[i] - correction -
                                          level_step_to[level[i]] * a[i]);
          return ((v[i] - correction) / d2 - step_to * a[i]) / d1;
        };
        energy.kinetic = deterministic_sum(
          n,
          [&](const unsigned int i) {
            const dealii::Tensor<1, dim> vm = previous(i, {});
            return 0.5 * m[i] * (vm + w(i) * (v[i] - vm)).norm_square();
          },
          communicator);
        // The speed guard's pass over the velocities v^{n+1/2}.
        double fastest_square = 0;
        for (unsigned int i = 0; i < n; ++i)
          if (v[i].norm_square() > fastest_square)
            {
              fastest_square = v[i].norm_square();
              fastest_node   = i;
            }
        max_speed_now =
          dealii::Utilities::MPI::max(std::sqrt(fastest_square), communicator);
        fastest_here  = n > 0 && std::sqrt(fastest_square) == max_speed_now;
        max_speed_run = std::max(max_speed_run, max_speed_now);
        // The reaction and damping forces of t^{n-1} over du^{n-1/2}
        // belong to t^n.
        energy.external_work += pending_reaction_work;
        energy.damping_work += pending_damping_work;
        pending_reaction_work = 0;
        pending_damping_work  = 0;
        // Damping force of t^n: -c m (v^{n-1/2} + v_trial^{n+1/2}) / 2, as
        // the damped update applies it; its work over (du^{n-1/2} +
        // du^{n+1/2}) / 2, split like the reaction's.
        std::array<double, 5> local   = {{0, 0, 0, 0, 0}};
        auto                  damping = [&](const unsigned int            i,
                           const dealii::Tensor<1, dim> &vm,
                           const dealii::Tensor<1, dim> &v_trial,
                           double                       &later) {
          const dealii::Tensor<1, dim> f = 0.5 * c * m[i] * (vm + v_trial);
          later += 0.5 * h * (f * v[i]);
          return 0.5 * h_prev * (f * vm);
        };
        if (c > 0)
          {
            later.resize(n);
            energy.damping_work += deterministic_sum(
              n,
              [&](const unsigned int i) {
                later[i] = 0;
                return damping(i, previous(i, {}), v[i], later[i]);
              },
              communicator);
            pending_damping_work += deterministic_sum(
              n, [&](const unsigned int i) { return later[i]; }, communicator);
            for (const index_type i : constrained)
              {
                double later_exact = 0, later_approx = 0;
                local[0] +=
                  damping(i, previous(i, dv[i]), v[i] - dv[i], later_exact) -
                  damping(i, previous(i, {}), v[i], later_approx);
                local[1] += later_exact - later_approx;
              }
          }
        for (const index_type i : constrained)
          {
            const dealii::Tensor<1, dim> vm_approx = previous(i, {});
            const dealii::Tensor<1, dim> vm_exact  = previous(i, dv[i]);
            local[2] += 0.5 * m[i] *
                        ((vm_exact + w(i) * (v[i] - vm_exact)).norm_square() -
                         (vm_approx + w(i) * (v[i] - vm_approx)).norm_square());
            // Reaction r^n = M dv / step_to, its work over (du^{n-1/2} +
            // du^{n+1/2}) / 2, split between t^n and t^{n+1}.
            if (step_to > 0)
              {
                const dealii::Tensor<1, dim> r = m[i] * dv[i] / step_to;
                local[3] += 0.5 * h_prev * (r * vm_exact);
                local[4] += 0.5 * h * (r * v[i]);
              }
            dv[i] = dealii::Tensor<1, dim>();
          }
        // The constrained nodes' corrections are per rank: one sum.
        const std::array<double, 5> mine = local;
        dealii::Utilities::MPI::sum(
          dealii::ArrayView<const double>(mine.data(), mine.size()),
          communicator,
          dealii::ArrayView<double>(local.data(), local.size()));
        energy.damping_work += local[0];
        pending_damping_work += local[1];
        energy.kinetic += local[2];
        energy.external_work += local[3];
        pending_reaction_work += local[4];

        // Subcycling, between a node's updates: the second half of its
        // work so far, (u^n - u^last) . f_held / 2, booked for this level
        // only (complete_subcycled_step() takes it back), so that the
        // balance of a level between a cycle's ends is not short by it.
        if (top > 0 && cycling && advancing_now < top)
          {
            auto half = [&](const unsigned int i, const Vector &f) {
              const unsigned int k = time.step % (1u << level[i]);
              return k == 0 ? 0.0 : 0.5 * k * time.h_prev * (v[i] * f[i]);
            };
            subcycling_work_int = deterministic_sum(
              n,
              [&](const unsigned int i) { return half(i, f_int); },
              communicator);
            subcycling_work_ext =
              has_external
                ? deterministic_sum(
                    n,
                    [&](const unsigned int i) { return half(i, f_ext); },
                    communicator)
                : 0.0;
            energy.internal_work -= subcycling_work_int;
            energy.external_work += subcycling_work_ext;
          }
      }

      const double total = energy.kinetic + energy.internal_work +
                           energy.damping_work - energy.external_work -
                           energy.initial_energy;
      const double scale = std::max({energy.kinetic,
                                     std::abs(energy.internal_work),
                                     std::abs(energy.external_work),
                                     energy.initial_energy});
      // Until energy has entered the body (an initial kinetic energy or
      // the first work of a load), the energies of a level are those of
      // the staggered first half step, whose work is booked a level later:
      // nothing is out of balance yet, and a ratio to them would read 1.
      const bool nothing_entered =
        energy.initial_energy == 0 && energy.external_work == 0;
      energy.error =
        scale > 0 && !nothing_entered ? std::abs(total) / scale : 0.0;
      // Like the guard, skip the first steps, where the energies are
      // round-off and their ratio means nothing.
      if (time.step > 10)
        energy.max_error = std::max(energy.max_error, energy.error);
      if (level_is_finite())
        {
          finite_time   = time;
          finite_energy = energy;
        }
    }



    template <int dim>
    bool
    CentralDifference<dim>::level_is_finite() const
    {
      return std::isfinite(energy.kinetic) &&
             std::isfinite(energy.internal_work);
    }



    template <int dim>
    void
    CentralDifference<dim>::rewind_to_last_finite_level()
    {
      time   = finite_time;
      energy = finite_energy;
    }



    template <int dim>
    std::string
    CentralDifference<dim>::guard() const
    {
      const double t    = time.t;
      const auto   step = time.step;
      if (!level_is_finite())
        {
          const auto &u = model.displacement;
          const auto &v = model.velocity;
          for (unsigned int i = 0; i < model.n_nodes(); ++i)
            for (unsigned int d = 0; d < dim; ++d)
              if (!std::isfinite(v[i][d]) || !std::isfinite(u[i][d]) ||
                  !std::isfinite(f_int[i][d]))
                {
                  std::ostringstream s;
                  s << "non-finite "
                    << (!std::isfinite(f_int[i][d]) ? "internal force"
                        : !std::isfinite(u[i][d])   ? "displacement"
                                                    : "velocity")
                    << " component " << d << " at " << model.describe_node(i)
                    << " at time " << t << " s, step " << step;
                  return s.str();
                }
          std::ostringstream s;
          s << std::setprecision(4) << t;
          return "non-finite energy at time " + s.str() + " s";
        }
      if (speed_limit_ > 0 && max_speed_now > speed_limit_)
        {
          std::ostringstream s;
          s << "a node moves at " << max_speed_now
            << " m/s, faster than Time/Speed limit = " << speed_limit_ << " m/s"
            << (parameters.speed_limit < 0
                  ? " (automatic: 3 times the fastest node at the start or the "
                    "P-wave speed, whichever is larger)"
                  : "")
            << ", at time " << t << " s (step " << step << "): "
            << (fastest_here ? model.describe_node(fastest_node)
                             : std::string("on another rank"))
            << ". The model is unstable or the material leaves at an "
               "unphysical speed";
          return s.str();
        }
      if (!collapse.empty())
        return collapse;
      const double bound = parameters.energy_error_bound;
      if (bound > 0 && energy.error > bound && step > 10)
        {
          std::ostringstream s;
          s << "energy balance error " << energy.error
            << " exceeds Time/Energy error bound = " << bound << " at time "
            << t << " s (step " << step << "): kinetic " << energy.kinetic
            << " J, internal " << energy.internal_work << " J, external "
            << energy.external_work
            << " J. The time step may be too large or the model "
               "unstable.";
          return s.str();
        }
      return "";
    }



#define INSTANTIATE(dim)                                                      \
  template void        CentralDifference<dim>::complete_energies();           \
  template bool        CentralDifference<dim>::level_is_finite() const;       \
  template void        CentralDifference<dim>::rewind_to_last_finite_level(); \
  template std::string CentralDifference<dim>::guard() const;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Time
} // namespace Spall
