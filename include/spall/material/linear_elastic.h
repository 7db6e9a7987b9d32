#ifndef spall_material_linear_elastic_h
#define spall_material_linear_elastic_h

#include <spall/material/interface.h>

namespace Spall
{
  namespace Material
  {
    /**
     * Isotropic elastic constants as a model reads them from its parameter
     * subsection: "Density", "Young's modulus", "Poisson's ratio", and the
     * Lamé constants derived from them. Shared by the elastic models (and
     * meant for any isotropic model that starts from them).
     *
     * Invariants after parse_parameters(): density > 0, youngs_modulus > 0,
     * 0 <= poissons_ratio < 0.5, hence lambda >= 0 and mu > 0. A negative
     * Poisson's ratio is refused because the wave-speed bounds of the models
     * assume lambda >= 0; 0.5 (incompressible) makes lambda infinite.
     */
    struct ElasticConstants
    {
      /** Reference mass density. Units: kg/m^3. */
      double density = 2400.;
      /** Young's modulus. Units: Pa. */
      double youngs_modulus = 30.e9;
      /** Poisson's ratio. Dimensionless. */
      double poissons_ratio = 0.2;
      /** First Lamé constant; set by parse_parameters(). Units: Pa. */
      double lambda = 0.;
      /** Shear modulus; set by parse_parameters(). Units: Pa. */
      double mu = 0.;

      /**
       * Declare "Density", "Young's modulus" and "Poisson's ratio" in the
       * current subsection; the defaults are those of a normal-strength
       * concrete.
       */
      static void declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read the entries and compute lambda and mu. Throws InputError (a
       * std::runtime_error) for a value outside the range stated above; its
       * entry() and its message start with the entry name ("Density"),
       * which create_material_model() prefixes with the subsection path.
       */
      void parse_parameters(dealii::ParameterHandler &prm);

      /** P-wave (constrained) modulus lambda + 2 mu. Units: Pa. */
      double
      p_wave_modulus() const
      {
        return lambda + 2. * mu;
      }
    };

    /**
     * Rotation R of the polar decomposition F = R U (U symmetric positive
     * definite) of a deformation gradient with det F > 0. Near an orthogonal
     * matrix (strains up to ~20%, any rotation) a division-free, cubically
     * convergent iteration X <- X (I - D/2 + 3/8 D^2), D = X^T X - I, takes
     * one to three steps; larger stretches are first reduced by Higham's
     * scaled Newton iteration. The result is orthogonal to round-off.
     * Throws std::runtime_error if det F <= 0.
     */
    Tensor2 polar_rotation(const Tensor2 &F);

    /**
     * Isotropic linear elasticity, model "linear elastic" (doc/design.md §7).
     *
     * Parameters, in subsection "Material/Linear elastic": Density,
     * Young's modulus, Poisson's ratio (ElasticConstants) and Kinematics:
     *
     * - "small strain": eps = sym(F - I), sigma = lambda tr(eps) I +
     *   2 mu eps, P = sigma. Exact for infinitesimal deformations only; it
     *   is not objective: a rigid rotation produces stress.
     * - "corotational" (default): F = R U, Biot-type strain energy
     *   W = mu |U - I|^2 + lambda/2 tr(U - I)^2, hence
     *   P = R (2 mu (U - I) + lambda tr(U - I) I)
     *     = 2 mu (F - R) + lambda (R : F - 3) R.
     *   Hyperelastic (P = dW/dF exactly, so the explicit scheme conserves
     *   energy), objective, and equal to "small strain" to first order in
     *   F - I.
     *
     * No state variables, supports no effect. A point with det F <= 0
     * (inverted) makes update() throw std::runtime_error.
     */
    class LinearElastic : public Interface
    {
    public:
      /** How the strain is measured. */
      enum class Kinematics
      {
        small_strain,
        corotational
      };

      /** Declare the entries of subsection "Material/Linear elastic". */
      LinearElastic() = default;

      /**
       * The model with density, Young's modulus and Poisson's ratio of
       * @p constants (lambda and mu are computed from them here) and
       * @p kinematics, without a parameter file: for models that reduce to
       * linear elasticity when their effects are off (ViscousDamage), so
       * that they run this update and no copy of it. The constants are not
       * range-checked here; the caller has checked them.
       */
      LinearElastic(const ElasticConstants &constants, Kinematics kinematics);

      static void declare_parameters(dealii::ParameterHandler &prm);

      void parse_parameters(dealii::ParameterHandler &prm) override;

      double reference_density() const override;

      void update(const PointBatch &batch) const override;

      /**
       * Small strain: sqrt((lambda + 2 mu) / rho), independent of F.
       *
       * Corotational: a bound on the square root of the largest eigenvalue
       * of the acoustic tensor of dP/dF (reference configuration, as the
       * total Lagrangian time step needs) over rho. It is exactly
       * sqrt((lambda + 2 mu) / rho) while lambda tr(U - I) <= 2 mu, which
       * covers every state concrete survives (for nu = 0.2: tr(U - I) <= 3).
       * Beyond, under strong volumetric tension, the shear stiffness grows
       * past lambda + 2 mu and the bound follows it (derivation in the
       * source; exact for F = k Q, within a factor 1.35 in c^2 in the tests).
       * Throws for det F <= 0.
       */
      double wave_speed(const Tensor2 &F, const double *state) const override;

      /**
       * Strain energy density W(F) of the chosen kinematics (see the class
       * documentation); update() returns exactly dW/dF. Units: J/m^3
       * (reference volume).
       */
      double strain_energy_density(const Tensor2 &F) const;

      /** The kinematics read from the parameters. */
      Kinematics
      kinematics() const
      {
        return kinematics_;
      }

      /** The elastic constants read from the parameters. */
      const ElasticConstants &
      elastic_constants() const
      {
        return constants;
      }

    private:
      ElasticConstants constants;
      Kinematics       kinematics_ = Kinematics::corotational;
    };
  } // namespace Material
} // namespace Spall

#endif
