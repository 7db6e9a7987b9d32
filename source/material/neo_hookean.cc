#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>

#include <spall/material/kinematics.h>
#include <spall/material/neo_hookean.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      constexpr char model_name[] = "neo-Hookean";
    } // namespace



    void
    NeoHookean::update(const PointBatch &batch) const
    {
      const double lambda = constants.lambda;
      const double mu     = constants.mu;
      for (std::size_t q = 0; q < batch.n; ++q)
        {
          const Tensor2 &F = batch.F[q];
          Tensor2       &P = batch.P[q];
          Tensor2        cof;
          const double   J = cofactor(F, cof);
          if (!(J > 0.))
            throw_inverted(model_name, J, q);

          // P = mu F + (lambda ln J - mu) F^{-T}, F^{-T} = cof / J.
          const double b = (lambda * std::log(J) - mu) / J;
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              P[i][j] = mu * F[i][j] + b * cof[i][j];
        }
    }



    double
    NeoHookean::wave_speed(const Tensor2 &F, const double *) const
    {
      const double lambda = constants.lambda;
      const double mu     = constants.mu;
      Tensor2      cof;
      const double J = cofactor(F, cof);
      if (!(J > 0.))
        throw_inverted(model_name, J, no_index);

      const double factor = mu + lambda * (1. - std::log(J));
      if (factor <= 0.)
        return std::sqrt(mu / constants.density);

      // Largest eigenvalue of C^{-1} = F^{-1} F^{-T} = cof^T cof / J^2 is at
      // most q + sqrt(2/3) |dev C^{-1}|, with equality when the other two
      // eigenvalues are equal.
      const Tensor2 C_inv   = dealii::transpose(cof) * cof * (1. / (J * J));
      const double  q       = (C_inv[0][0] + C_inv[1][1] + C_inv[2][2]) / 3.;
      double        dev_sqr = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            const double d = C_inv[i][j] - (i == j ? q : 0.);
            dev_sqr += d * d;
          }
      const double c_max = q + std::sqrt(2. / 3. * dev_sqr);
      return std::sqrt((mu + factor * c_max) / constants.density);
    }



    double
    NeoHookean::strain_energy_density(const Tensor2 &F) const
    {
      const double lambda = constants.lambda;
      const double mu     = constants.mu;
      const double J      = dealii::determinant(F);
      if (!(J > 0.))
        throw_inverted(model_name, J, no_index);

      // In the eigenvalues c_i of C = F^T F,
      //   W = mu/2 sum (c_i - 1 - ln c_i) + lambda/8 (sum ln c_i)^2.
      // Each term is O((c_i - 1)^2) and its round-off O(|c_i - 1| eps),
      // whereas I1 - 3 and 2 ln J cancel to first order and would leave an
      // error of O(mu eps) whatever the strain (at large rotations F - I
      // is not small). The QL eigensolver is backward stable: the c_i are
      // accurate to O(eps |C|).
      const dealii::SymmetricTensor<2, 3> C =
        dealii::symmetrize(dealii::transpose(F) * F);
      const auto eigen      = dealii::eigenvectors(C);
      double     deviatoric = 0.;
      double     ln_c_sum   = 0.;
      for (const auto &pair : eigen)
        {
          const double x = pair.first - 1.;
          deviatoric += x - std::log1p(x);
          ln_c_sum += std::log1p(x);
        }
      return 0.5 * mu * deviatoric + 0.125 * lambda * ln_c_sum * ln_c_sum;
    }
  } // namespace Material
} // namespace Spall

namespace Spall
{
  namespace Material
  {
    SPALL_REGISTER_MATERIAL_MODEL(
      NeoHookean,
      "neo-Hookean",
      "Compressible neo-Hookean hyperelasticity, W = mu/2 (I1 - 3) - mu ln J "
      "+ lambda/2 (ln J)^2 with the small-strain Lamé constants; for "
      "verification at large strain.")
  }
} // namespace Spall
