#ifndef spall_material_point_driver_h
#define spall_material_point_driver_h

#include <spall/material/interface.h>

#include <array>
#include <string>
#include <vector>

namespace Spall
{
  namespace Material
  {
    /**
     * How each component of the symmetric strain and stress of a single
     * material point is driven during one step. Voigt order xx, yy, zz, yz,
     * xz, xy; the shear components are tensor components (eps_xy, not the
     * engineering shear strain 2 eps_xy).
     *
     * A component is either strain-controlled (its strain grows at
     * strain_rate) or stress-controlled (the strain is solved for so that
     * the Cauchy stress equals stress_value at the end of the step).
     */
    struct PointLoading
    {
      /** true: the Cauchy stress of the component is held at stress_value. */
      std::array<bool, 6> stress_controlled{};
      /** Rate of the strain of strain-controlled components. Units: 1/s. */
      std::array<double, 6> strain_rate{};
      /** Target Cauchy stress of stress-controlled components. Units: Pa. */
      std::array<double, 6> stress_value{};
    };

    /**
     * Drives one material point of a model along a prescribed mixed
     * strain/stress path, as a laboratory test does (a "material point
     * simulator"), without any mesh or particles.
     *
     * The deformation gradient is kept symmetric, F = I + eps (no rotation),
     * so that the strain eps = sym(F - I) = F - I is the quantity that is
     * driven. At the end of each step the stress-controlled components of
     * the Cauchy stress sigma = P F^T / det F are brought to their targets
     * by Newton's method on the corresponding strains, with a tangent from
     * forward finite differences of the model's update().
     *
     * A model's update() is a pure function of (F_old, F, dt, state at
     * t_n), so every Newton iterate re-runs it on a copy of the state at
     * t_n; only the converged state is kept. The model must outlive the
     * driver.
     */
    class PointDriver
    {
    public:
      /**
       * A point of @p model in its virgin state, undeformed, at time 0.
       * @p characteristic_length (units: m, > 0) is passed to the model
       * for crack-band regularisation.
       */
      PointDriver(const Interface &model, double characteristic_length);

      /**
       * Advance by @p dt (units: s, > 0) under @p loading. On success the
       * time, F, stress and state are those at the end of the step. Throws
       * std::runtime_error, naming the time and the component, if Newton's
       * method on the stress-controlled components does not converge, or if
       * the model's update fails; the driver is then left at the start of
       * the step.
       */
      void step(const PointLoading &loading, double dt);

      /** Time reached. Units: s. */
      double time() const;

      /** Deformation gradient, symmetric. Dimensionless. */
      const Tensor2 &deformation_gradient() const;

      /** Strain sym(F - I) (= F - I, F being symmetric). Dimensionless. */
      Tensor2 strain() const;

      /** Cauchy stress P F^T / det F, symmetrised. Units: Pa. */
      Tensor2 cauchy_stress() const;

      /** State variables of the model (Interface::state_variable_names()). */
      const std::vector<double> &state() const;

    private:
      /** A candidate end of the step: a strain and the model's answer. */
      struct Iterate
      {
        /** Strain, Voigt order. Dimensionless. */
        std::array<double, 6> strain{};
        /** Cauchy stress, Voigt order. Units: Pa. */
        std::array<double, 6> stress{};
        /** State variables at the end of the step. */
        std::vector<double> state;
        /** Nominal (first Piola-Kirchhoff) stress. Units: Pa. */
        Tensor2 P;
      };

      /** The stress-controlled components of a step (point_driver.cc). */
      class StressControl;

      /**
       * Run the model from the committed state over @p dt to the strain of
       * @p x; write the stress, the new state and P into @p x.
       */
      void evaluate(Iterate &x, double dt) const;

      /** evaluate(), its failure reported with where(). */
      void evaluate_or_throw(Iterate &x, double dt) const;

      /** "material point at time ... s (step of ... s from ... s)". */
      std::string where(double dt) const;

      /**
       * The first iterate of a step: the strain-controlled components at
       * their rate, the stress-controlled ones continuing at the strain
       * rate of the last step (or, if the model fails there, at their
       * strain of t_n).
       */
      Iterate first_iterate(const PointLoading  &loading,
                            const StressControl &control,
                            double               dt) const;

      /**
       * Newton's method with a line search on the stress-controlled
       * strains of @p x; true if the residual has converged. @p x is the
       * last iterate either way.
       */
      bool newton(const StressControl &control, double dt, Iterate &x) const;

      /**
       * The Newton step @p delta for the residual @p r at @p x, with a
       * forward-difference tangent; false if the tangent is singular.
       */
      bool newton_direction(const StressControl       &control,
                            double                     dt,
                            const Iterate             &x,
                            const std::vector<double> &r,
                            std::vector<double>       &delta) const;

      /**
       * Replace @p x by the first of x + delta, x + delta/2, ... whose
       * residual is below @p norm; false if none is.
       */
      bool line_search(const StressControl       &control,
                       double                     dt,
                       const std::vector<double> &delta,
                       double                     norm,
                       Iterate                   &x) const;

      /**
       * Where Newton stalls: bracket the equilibrium along the signs of the
       * residual from the strains of t_n (@p eps_n), then bisect; on
       * success @p x is the converged iterate.
       */
      bool bracket(const StressControl         &control,
                   const std::array<double, 6> &eps_n,
                   double                       dt,
                   Iterate                     &x) const;

      /**
       * The error of a step that did not converge, naming the component
       * with the largest residual at @p x.
       */
      [[noreturn]] void throw_not_converged(const StressControl &control,
                                            double               dt,
                                            const Iterate       &x) const;

      const Interface &model;
      double           characteristic_length;
      /** P-wave modulus rho c^2 of the virgin material. Units: Pa. */
      double stiffness_scale = 0.;
      double current_time    = 0.;
      /**
       * The strain, in Voigt order, kept apart from F = I + eps so that
       * small strains keep all their digits.
       */
      std::array<double, 6> voigt_strain{};
      Tensor2               F;
      Tensor2               P;
      std::vector<double>   state_variables;
      /** Strain rate of the last step, for the first Newton iterate. */
      std::array<double, 6> last_strain_rate{};
    };
  } // namespace Material
} // namespace Spall

#endif
