#include <spall/material/point_driver.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      /** Names of the Voigt components, in the order of PointLoading. */
      constexpr const char *component_names[6] =
        {"xx", "yy", "zz", "yz", "xz", "xy"};

      /** Row and column of each Voigt component. */
      constexpr unsigned int voigt_row[6]    = {0, 1, 2, 1, 0, 0};
      constexpr unsigned int voigt_column[6] = {0, 1, 2, 2, 2, 1};

      /**
       * Newton iterations allowed per step. Each costs n_controlled + 1
       * model updates or more; a smooth model converges in two or three.
       */
      constexpr unsigned int max_newton_iterations = 25;

      /** Halvings of the Newton step before an iteration is given up. */
      constexpr unsigned int max_line_search_halvings = 30;

      /**
       * Strain perturbation of the finite-difference tangent. With
       * F = I + eps stored to round-off 1e-16, it gives the tangent to about
       * 1e-8 relative, which costs Newton nothing but an iteration at most.
       */
      constexpr double tangent_perturbation = 1e-8;

      /** Residual tolerance relative to the stress level. */
      constexpr double relative_tolerance = 1e-10;

      /**
       * Absolute floor of the residual tolerance, as a strain: the stress
       * error of a strain error of 1e-13 at the p-wave modulus (0.003 Pa for
       * concrete), so that a zero target in an unstressed point converges.
       * The round-off of F = I + eps (1e-16) is a thousand times smaller.
       */
      constexpr double strain_tolerance = 1e-13;

      Tensor2
      identity()
      {
        Tensor2 I;
        for (unsigned int d = 0; d < 3; ++d)
          I[d][d] = 1.;
        return I;
      }

      /** F = I + eps, symmetric, from the Voigt strain. */
      Tensor2
      deformation_gradient_of(const std::array<double, 6> &eps)
      {
        Tensor2 F = identity();
        for (unsigned int c = 0; c < 6; ++c)
          {
            F[voigt_row[c]][voigt_column[c]] += eps[c];
            if (c >= 3)
              F[voigt_column[c]][voigt_row[c]] += eps[c];
          }
        return F;
      }

      /** Cauchy stress P F^T / det F, symmetrised. */
      Tensor2
      cauchy_of(const Tensor2 &P, const Tensor2 &F)
      {
        const Tensor2 tau   = P * dealii::transpose(F);
        const double  J     = dealii::determinant(F);
        Tensor2       sigma = 0.5 * (tau + dealii::transpose(tau)) / J;
        return sigma;
      }

      std::array<double, 6>
      voigt_of(const Tensor2 &t)
      {
        std::array<double, 6> v;
        for (unsigned int c = 0; c < 6; ++c)
          v[c] = t[voigt_row[c]][voigt_column[c]];
        return v;
      }

      /**
       * Solve the dense n x n system A x = b (row-major A) by Gaussian
       * elimination with partial pivoting. Returns false for a singular
       * (or non-finite) A.
       */
      bool
      solve(std::vector<double>  A,
            std::vector<double>  b,
            std::vector<double> &x)
      {
        const std::size_t n = b.size();
        for (std::size_t k = 0; k < n; ++k)
          {
            std::size_t pivot = k;
            for (std::size_t i = k + 1; i < n; ++i)
              if (std::abs(A[i * n + k]) > std::abs(A[pivot * n + k]))
                pivot = i;
            if (!(std::abs(A[pivot * n + k]) > 0.) ||
                !std::isfinite(A[pivot * n + k]))
              return false;
            if (pivot != k)
              {
                for (std::size_t j = 0; j < n; ++j)
                  std::swap(A[k * n + j], A[pivot * n + j]);
                std::swap(b[k], b[pivot]);
              }
            for (std::size_t i = k + 1; i < n; ++i)
              {
                const double factor = A[i * n + k] / A[k * n + k];
                for (std::size_t j = k; j < n; ++j)
                  A[i * n + j] -= factor * A[k * n + j];
                b[i] -= factor * b[k];
              }
          }
        x.assign(n, 0.);
        for (std::size_t k = n; k-- > 0;)
          {
            double sum = b[k];
            for (std::size_t j = k + 1; j < n; ++j)
              sum -= A[k * n + j] * x[j];
            x[k] = sum / A[k * n + k];
          }
        return std::all_of(x.begin(), x.end(), [](const double v) {
          return std::isfinite(v);
        });
      }

      bool
      all_finite(const std::vector<double> &v)
      {
        return std::all_of(v.begin(), v.end(), [](const double x) {
          return std::isfinite(x);
        });
      }

      double
      max_abs(const std::vector<double> &v)
      {
        double m = 0.;
        for (const double x : v)
          m = std::max(m, std::abs(x));
        return m;
      }
    } // namespace



    PointDriver::PointDriver(const Interface &model,
                             const double     characteristic_length)
      : model(model)
      , characteristic_length(characteristic_length)
      , F(identity())
      , state_variables(model.n_state_variables())
    {
      if (!(characteristic_length > 0.) ||
          !std::isfinite(characteristic_length))
        throw std::invalid_argument(
          "PointDriver: the characteristic length must be a finite length "
          "> 0 (m).");
      if (!state_variables.empty())
        model.initialize_state(state_variables.data());
      // The virgin, undeformed point is unstressed; update() is not asked,
      // since a rate-dependent model may not accept dt = 0.
      P = 0.;
      stiffness_scale =
        model.reference_density() * std::pow(model.reference_wave_speed(), 2);
    }



    /**
     * The stress-controlled components of one step: which they are, their
     * targets, and when their residual counts as zero.
     */
    class PointDriver::StressControl
    {
    public:
      StressControl(const PointLoading &loading, const double stiffness_scale)
        : target(loading.stress_value)
        , stiffness_scale(stiffness_scale)
      {
        for (unsigned int c = 0; c < 6; ++c)
          if (loading.stress_controlled[c])
            controlled.push_back(c);
        for (const unsigned int c : controlled)
          target_scale = std::max(target_scale, std::abs(target[c]));
      }

      /** Number of stress-controlled components. */
      std::size_t
      size() const
      {
        return controlled.size();
      }

      /** The Voigt index of stress-controlled component @p k. */
      unsigned int
      component(const std::size_t k) const
      {
        return controlled[k];
      }

      /** Target stress of Voigt component @p c. Units: Pa. */
      double
      target_of(const unsigned int c) const
      {
        return target[c];
      }

      /** Stress minus target of each controlled component of @p sigma. */
      std::vector<double>
      residual(const std::array<double, 6> &sigma) const
      {
        std::vector<double> r(size());
        for (std::size_t k = 0; k < size(); ++k)
          r[k] = sigma[controlled[k]] - target[controlled[k]];
        return r;
      }

      /**
       * The residual below which the step has converged: relative to the
       * stress level of @p sigma and the targets, with an absolute floor.
       */
      double
      tolerance(const std::array<double, 6> &sigma) const
      {
        double scale = target_scale;
        for (const double v : sigma)
          scale = std::max(scale, std::abs(v));
        return relative_tolerance * scale + strain_tolerance * stiffness_scale;
      }

    private:
      std::vector<unsigned int> controlled;
      std::array<double, 6>     target;
      double                    target_scale = 0.;
      double                    stiffness_scale;
    };



    void
    PointDriver::evaluate(Iterate &x, const double dt) const
    {
      const Tensor2 new_F = deformation_gradient_of(x.strain);
      x.state             = state_variables;

      PointBatch batch;
      batch.n                     = 1;
      batch.F                     = &new_F;
      batch.F_old                 = &F;
      batch.dt                    = dt;
      batch.characteristic_length = &characteristic_length;
      batch.state                 = x.state.empty() ? nullptr : x.state.data();
      batch.P                     = &x.P;
      model.update(batch);

      x.stress = voigt_of(cauchy_of(x.P, new_F));
    }



    void
    PointDriver::evaluate_or_throw(Iterate &x, const double dt) const
    {
      try
        {
          evaluate(x, dt);
        }
      catch (const std::exception &error)
        {
          throw std::runtime_error(
            where(dt) + ": the material update failed: " + error.what());
        }
    }



    std::string
    PointDriver::where(const double dt) const
    {
      std::ostringstream s;
      s << "material point at time " << current_time + dt << " s (step of "
        << dt << " s from " << current_time << " s)";
      return s.str();
    }



    void
    PointDriver::step(const PointLoading &loading, const double dt)
    {
      if (!(dt > 0.) || !std::isfinite(dt))
        throw std::invalid_argument("PointDriver::step: the time step must "
                                    "be finite and > 0 (s).");

      const std::array<double, 6> eps_n = voigt_strain;
      const StressControl         control(loading, stiffness_scale);
      Iterate                     x = first_iterate(loading, control, dt);
      if (control.size() > 0)
        {
          bool converged = newton(control, dt, x);
          if (!converged && all_finite(control.residual(x.stress)))
            converged = bracket(control, eps_n, dt, x);
          if (!converged)
            throw_not_converged(control, dt, x);
        }

      for (unsigned int c = 0; c < 6; ++c)
        last_strain_rate[c] = (x.strain[c] - eps_n[c]) / dt;
      voigt_strain    = x.strain;
      F               = deformation_gradient_of(x.strain);
      P               = x.P;
      state_variables = std::move(x.state);
      current_time    = current_time + dt;
    }



    PointDriver::Iterate
    PointDriver::first_iterate(const PointLoading  &loading,
                               const StressControl &control,
                               const double         dt) const
    {
      // The stress-controlled components continue at the strain rate of
      // the last step.
      Iterate x;
      x.strain = voigt_strain;
      for (unsigned int c = 0; c < 6; ++c)
        if (loading.stress_controlled[c])
          x.strain[c] += last_strain_rate[c] * dt;
        else
          x.strain[c] += loading.strain_rate[c] * dt;
      try
        {
          evaluate(x, dt);
        }
      catch (const std::exception &)
        {
          // The extrapolated first iterate may overshoot (e.g. invert the
          // point); start from the strain at t_n instead. Without
          // stress-controlled components this repeats the failure, now
          // reported with the time.
          for (std::size_t k = 0; k < control.size(); ++k)
            x.strain[control.component(k)] = voigt_strain[control.component(k)];
          evaluate_or_throw(x, dt);
        }
      return x;
    }



    bool
    PointDriver::newton(const StressControl &control,
                        const double         dt,
                        Iterate             &x) const
    {
      std::vector<double> r = control.residual(x.stress);
      for (unsigned int iteration = 0; iteration <= max_newton_iterations;
           ++iteration)
        {
          if (!all_finite(r))
            return false;
          if (max_abs(r) <= control.tolerance(x.stress))
            return true;
          if (iteration == max_newton_iterations)
            return false;
          std::vector<double> delta;
          if (!newton_direction(control, dt, x, r, delta))
            return false;
          if (!line_search(control, dt, delta, max_abs(r), x))
            return false;
          r = control.residual(x.stress);
        }
      return false;
    }



    bool
    PointDriver::newton_direction(const StressControl       &control,
                                  const double               dt,
                                  const Iterate             &x,
                                  const std::vector<double> &r,
                                  std::vector<double>       &delta) const
    {
      // Forward-difference tangent d sigma_controlled / d eps_controlled.
      const std::size_t   n = control.size();
      std::vector<double> tangent(n * n);
      for (std::size_t k = 0; k < n; ++k)
        {
          Iterate h;
          h.strain = x.strain;
          h.strain[control.component(k)] += tangent_perturbation;
          evaluate_or_throw(h, dt);
          for (std::size_t i = 0; i < n; ++i)
            tangent[i * n + k] = (h.stress[control.component(i)] -
                                  x.stress[control.component(i)]) /
                                 tangent_perturbation;
        }
      std::vector<double> minus_r(n);
      for (std::size_t k = 0; k < n; ++k)
        minus_r[k] = -r[k];
      return solve(tangent, minus_r, delta);
    }



    bool
    PointDriver::line_search(const StressControl       &control,
                             const double               dt,
                             const std::vector<double> &delta,
                             const double               norm,
                             Iterate                   &x) const
    {
      // Backtrack until the residual decreases: a softening model may
      // overshoot with the full step.
      double alpha = 1.;
      for (unsigned int h = 0; h <= max_line_search_halvings; ++h, alpha *= 0.5)
        {
          Iterate trial;
          trial.strain = x.strain;
          for (std::size_t k = 0; k < control.size(); ++k)
            trial.strain[control.component(k)] += alpha * delta[k];
          try
            {
              evaluate(trial, dt);
            }
          catch (const std::exception &)
            {
              continue; // e.g. inverted: try a shorter step
            }
          if (max_abs(control.residual(trial.stress)) < norm)
            {
              x = std::move(trial);
              return true;
            }
        }
      return false;
    }



    bool
    PointDriver::bracket(const StressControl         &control,
                         const std::array<double, 6> &eps_n,
                         const double                 dt,
                         Iterate                     &x) const
    {
      // Newton stalls where the residual is not monotone along its
      // direction: at the compressive peak of a damage model the lateral
      // stress has a local extremum in the lateral strain (damage grows
      // with the lateral expansion) and equilibrium jumps to a far branch,
      // which the descent-only line search cannot reach. Move every
      // controlled strain against the sign of its residual by a step
      // doubled until the sum of the signed residuals changes sign, then
      // bisect. For the symmetric lateral components of a uniaxial path
      // this is the bracketing of one scalar.
      // Start from the controlled strains of t_n, not from the last Newton
      // iterate: that keeps components that are equal by symmetry equal
      // (the iterates may have split them).
      const std::size_t     n     = control.size();
      std::array<double, 6> eps_0 = x.strain;
      for (std::size_t k = 0; k < n; ++k)
        eps_0[control.component(k)] = eps_n[control.component(k)];
      Iterate t;
      t.strain = eps_0;
      evaluate_or_throw(t, dt);
      // Components already in balance there (the shears of a uniaxial
      // path) stay put.
      const std::vector<double> r_0       = control.residual(t.stress);
      const double              tolerance = control.tolerance(t.stress);
      std::vector<double>       sign(n, 0.);
      for (std::size_t k = 0; k < n; ++k)
        if (std::abs(r_0[k]) > tolerance)
          sign[k] = r_0[k] > 0. ? 1. : -1.;
      // The summed signed residual at distance s, or false if the model
      // fails there.
      const auto signed_residual_at = [&](const double s, double &g) {
        t.strain = eps_0;
        for (std::size_t k = 0; k < n; ++k)
          t.strain[control.component(k)] -= sign[k] * s;
        try
          {
            evaluate(t, dt);
          }
        catch (const std::exception &)
          {
            return false;
          }
        const std::vector<double> r_t = control.residual(t.stress);
        g                             = 0.;
        for (std::size_t k = 0; k < n; ++k)
          g += sign[k] * r_t[k];
        return true;
      };
      double step_length = 0.;
      for (unsigned int c = 0; c < 6; ++c)
        step_length = std::max(step_length, std::abs(x.strain[c] - eps_n[c]));
      step_length    = 1e-3 * step_length + 1e-12;
      double       a = 0., b = 0., g_b = 1.;
      bool         bracketed = false;
      unsigned int doubling  = 0;
      for (; doubling < 60; ++doubling, step_length *= 2.)
        {
          b = a + step_length;
          if (!signed_residual_at(b, g_b))
            break;
          if (g_b <= 0.)
            {
              bracketed = true;
              break;
            }
          a = b;
        }
      for (unsigned int k = 0; bracketed && k < 200; ++k)
        {
          const double s = 0.5 * (a + b);
          double       g = 0.;
          if (!signed_residual_at(s, g))
            break;
          if (max_abs(control.residual(t.stress)) <=
              control.tolerance(t.stress))
            {
              x = t;
              return true;
            }
          (g > 0. ? a : b) = s;
        }
      return false;
    }



    void
    PointDriver::throw_not_converged(const StressControl &control,
                                     const double         dt,
                                     const Iterate       &x) const
    {
      const std::vector<double> r     = control.residual(x.stress);
      std::size_t               worst = 0;
      for (std::size_t k = 1; k < control.size(); ++k)
        if (!(std::abs(r[k]) <= std::abs(r[worst])))
          worst = k;
      const unsigned int c = control.component(worst);
      std::ostringstream message;
      message << where(dt)
              << ": Newton's method did not converge on the "
                 "stress-controlled component "
              << component_names[c] << " (target " << control.target_of(c)
              << " Pa, stress reached " << x.stress[c] << " Pa, strain "
              << x.strain[c]
              << "); the target may lie beyond the strength of the "
                 "material, or the step may be too large.";
      throw std::runtime_error(message.str());
    }



    double
    PointDriver::time() const
    {
      return current_time;
    }



    const Tensor2 &
    PointDriver::deformation_gradient() const
    {
      return F;
    }



    Tensor2
    PointDriver::strain() const
    {
      Tensor2 eps;
      for (unsigned int c = 0; c < 6; ++c)
        eps[voigt_row[c]][voigt_column[c]] =
          eps[voigt_column[c]][voigt_row[c]] = voigt_strain[c];
      return eps;
    }



    Tensor2
    PointDriver::cauchy_stress() const
    {
      return cauchy_of(P, F);
    }



    const std::vector<double> &
    PointDriver::state() const
    {
      return state_variables;
    }
  } // namespace Material
} // namespace Spall
