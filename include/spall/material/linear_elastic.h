#ifndef spall_material_linear_elastic_h
#define spall_material_linear_elastic_h

#include <spall/material/elastic_constants.h>
#include <spall/material/interface.h>

namespace Spall
{
  namespace Material
  {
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
    class LinearElastic : public ElasticModel
    {
    public:
      /** How the strain is measured. */
      enum class Kinematics
      {
        small_strain,
        corotational
      };

      /** The default constants, until parse_parameters(). */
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

      /**
       * Declare the entries of subsection "Material/Linear elastic": the
       * elastic constants and "Kinematics".
       */
      static void declare_parameters(dealii::ParameterHandler &prm);

      void parse_parameters(dealii::ParameterHandler &prm) override;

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

    private:
      Kinematics kinematics_ = Kinematics::corotational;
    };
  } // namespace Material
} // namespace Spall

#endif
