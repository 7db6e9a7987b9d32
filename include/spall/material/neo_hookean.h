#ifndef spall_material_neo_hookean_h
#define spall_material_neo_hookean_h

#include <spall/material/elastic_constants.h>

namespace Spall
{
  namespace Material
  {
    /**
     * Compressible neo-Hookean hyperelasticity, model "neo-Hookean", for
     * verification at large strain (doc/design.md §7):
     *
     *   W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2,
     *   P = mu (F - F^{-T}) + lambda ln J F^{-T},
     *
     * with I1 = tr(F^T F), J = det F, and lambda, mu the small-strain Lamé
     * constants, so that it agrees with linear elasticity to first order.
     *
     * Parameters, in subsection "Material/Neo-Hookean": Density, Young's
     * modulus, Poisson's ratio (ElasticConstants). No state variables,
     * supports no effect. A point with det F <= 0 makes update() and
     * wave_speed() throw std::runtime_error.
     */
    class NeoHookean : public ElasticModel
    {
    public:
      void update(const PointBatch &batch) const override;

      /**
       * sqrt((mu + max(0, mu + lambda (1 - ln J)) c) / rho), with c an upper
       * bound of the largest eigenvalue of C^{-1} (from its trace and
       * deviator, exact when two principal stretches are equal). The
       * acoustic tensor of dP/dF for directions m, n is
       * mu + (mu + lambda (1 - ln J)) (n . F^{-1} m)^2, whose maximum is the
       * bound with the exact eigenvalue, so this is exact at F = I and in
       * uniaxial states and an upper bound otherwise.
       */
      double wave_speed(const Tensor2 &F, const double *state) const override;

      /**
       * W(F) above, evaluated from the eigenvalues of C so that it is
       * accurate to round-off relative to W also under large rotations
       * (about 1 microsecond; for energy output and tests, not for the step
       * loop). update() returns exactly dW/dF. Units: J/m^3 (reference
       * volume).
       */
      double strain_energy_density(const Tensor2 &F) const;
    };
  } // namespace Material
} // namespace Spall

#endif
