#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>
#include <spall/material/kinematics.h>
#include <spall/material/linear_elastic.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      /**
       * One step of Higham's scaled Newton iteration on @p X, for X far
       * from orthogonal.
       */
      void
      scaled_newton_step(Tensor2 &X)
      {
        Tensor2      C;
        const double det = cofactor(X, C);
        const double zeta =
          std::sqrt(std::sqrt(contract(C, C) / (det * det * contract(X, X))));
        const double a = 0.5 * zeta;
        const double b = 0.5 / (zeta * det);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            X[i][j] = a * X[i][j] + b * C[i][j];
      }

      /**
       * Polar rotation of @p F (det F > 0 checked by the caller).
       *
       * Near an orthogonal matrix (|X^T X - I|_F <= 1/2, which covers any
       * rotation combined with strains up to ~20%, i.e. every step of a
       * concrete analysis) the iteration X <- X p(X^T X) is used, with
       * p(S) = I - D/2 + 3/8 D^2, D = S - I, the quadratic Taylor polynomial
       * of S^{-1/2}. It needs no division and converges cubically: a
       * singular value 1 + e becomes 1 - 5/2 e^3 + O(e^4). It stops after
       * the update made with |D| <= 6.3e-6, whose remaining error
       * 5/16 |D|^3 is below round-off: one iteration for strains below
       * ~3e-6, two up to ~1e-2, three up to ~0.15.
       *
       * Farther away, Higham's (1986) Newton iteration
       * X <- (zeta X + X^{-T} / zeta) / 2 with Frobenius-norm scaling
       * zeta = (|X^{-1}| / |X|)^{1/2} brings X into that range in a few
       * steps, also for stretches of 100.
       *
       * Returns false if it does not converge (which for finite F with
       * det F > 0 does not happen).
       */
      // The components are kept in named scalars rather than arrays: with
      // arrays GCC 12 vectorises partially and spills through the stack
      // (store-forwarding stalls), at twice the cost.
      inline bool
      polar_rotation_of(const Tensor2 &F, Tensor2 &R)
      {
        constexpr unsigned int max_iterations = 60;

        double x00 = F[0][0], x01 = F[0][1], x02 = F[0][2];
        double x10 = F[1][0], x11 = F[1][1], x12 = F[1][2];
        double x20 = F[2][0], x21 = F[2][1], x22 = F[2][2];
        for (unsigned int iteration = 0; iteration < max_iterations;
             ++iteration)
          {
            // D = X^T X - I.
            const double d00        = x00 * x00 + x10 * x10 + x20 * x20 - 1.;
            const double d11        = x01 * x01 + x11 * x11 + x21 * x21 - 1.;
            const double d22        = x02 * x02 + x12 * x12 + x22 * x22 - 1.;
            const double d01        = x00 * x01 + x10 * x11 + x20 * x21;
            const double d02        = x00 * x02 + x10 * x12 + x20 * x22;
            const double d12        = x01 * x02 + x11 * x12 + x21 * x22;
            const double D_norm_sqr = d00 * d00 + d11 * d11 + d22 * d22 +
                                      2. * (d01 * d01 + d02 * d02 + d12 * d12);

            if (D_norm_sqr > 0.25)
              {
                Tensor2 X;
                X[0][0] = x00, X[0][1] = x01, X[0][2] = x02;
                X[1][0] = x10, X[1][1] = x11, X[1][2] = x12;
                X[2][0] = x20, X[2][1] = x21, X[2][2] = x22;
                scaled_newton_step(X);
                x00 = X[0][0], x01 = X[0][1], x02 = X[0][2];
                x10 = X[1][0], x11 = X[1][1], x12 = X[1][2];
                x20 = X[2][0], x21 = X[2][1], x22 = X[2][2];
                continue;
              }

            // p = I - D/2 + 3/8 D^2, symmetric.
            const double p00 =
              1. - 0.5 * d00 + 0.375 * (d00 * d00 + d01 * d01 + d02 * d02);
            const double p11 =
              1. - 0.5 * d11 + 0.375 * (d01 * d01 + d11 * d11 + d12 * d12);
            const double p22 =
              1. - 0.5 * d22 + 0.375 * (d02 * d02 + d12 * d12 + d22 * d22);
            const double p01 =
              -0.5 * d01 + 0.375 * (d00 * d01 + d01 * d11 + d02 * d12);
            const double p02 =
              -0.5 * d02 + 0.375 * (d00 * d02 + d01 * d12 + d02 * d22);
            const double p12 =
              -0.5 * d12 + 0.375 * (d01 * d02 + d11 * d12 + d12 * d22);

            // X <- X p, row by row.
            double y0 = x00 * p00 + x01 * p01 + x02 * p02;
            double y1 = x00 * p01 + x01 * p11 + x02 * p12;
            double y2 = x00 * p02 + x01 * p12 + x02 * p22;
            x00 = y0, x01 = y1, x02 = y2;
            y0  = x10 * p00 + x11 * p01 + x12 * p02;
            y1  = x10 * p01 + x11 * p11 + x12 * p12;
            y2  = x10 * p02 + x11 * p12 + x12 * p22;
            x10 = y0, x11 = y1, x12 = y2;
            y0  = x20 * p00 + x21 * p01 + x22 * p02;
            y1  = x20 * p01 + x21 * p11 + x22 * p12;
            y2  = x20 * p02 + x21 * p12 + x22 * p22;
            x20 = y0, x21 = y1, x22 = y2;

            if (D_norm_sqr < 4e-11)
              {
                R[0][0] = x00, R[0][1] = x01, R[0][2] = x02;
                R[1][0] = x10, R[1][1] = x11, R[1][2] = x12;
                R[2][0] = x20, R[2][1] = x21, R[2][2] = x22;
                return true;
              }
          }
        return false;
      }

      /** polar_rotation_of() with the checks; @p who names the caller. */
      inline void
      polar_rotation_at(const Tensor2    &F,
                        const char       *who,
                        const std::size_t point,
                        Tensor2          &R)
      {
        check_not_inverted(F, who, point);
        if (!polar_rotation_of(F, R))
          {
            std::ostringstream message;
            message << who
                    << ": the polar decomposition of F did not converge (F = "
                    << F << ").";
            throw std::runtime_error(message.str());
          }
      }

      constexpr char model_name[] = "linear elastic";
    } // namespace



    Tensor2
    polar_rotation(const Tensor2 &F)
    {
      Tensor2 R;
      polar_rotation_at(F, "polar_rotation", no_index, R);
      return R;
    }



    void
    LinearElastic::declare_parameters(dealii::ParameterHandler &prm)
    {
      ElasticModel::declare_parameters(prm);
      prm.declare_entry(
        "Kinematics",
        "corotational",
        dealii::Patterns::Selection("small strain|corotational"),
        "How the strain is measured. 'small strain': eps = sym(F - I) and "
        "P = sigma; valid for infinitesimal deformations only and not "
        "objective (a rigid rotation produces stress). 'corotational': the "
        "rotation R of F = R U is removed, W = mu |U - I|^2 + lambda/2 "
        "tr(U - I)^2 and P = R (2 mu (U - I) + lambda tr(U - I) I); "
        "objective and hyperelastic, equal to 'small strain' for small "
        "strains.");
    }



    LinearElastic::LinearElastic(const ElasticConstants &elastic,
                                 const Kinematics        kinematics)
      : ElasticModel(elastic)
      , kinematics_(kinematics)
    {}



    void
    LinearElastic::parse_parameters(dealii::ParameterHandler &prm)
    {
      ElasticModel::parse_parameters(prm);
      kinematics_ = prm.get("Kinematics") == "small strain"
                      ? Kinematics::small_strain
                      : Kinematics::corotational;
    }



    void
    LinearElastic::update(const PointBatch &batch) const
    {
      const double lambda = constants.lambda;
      const double mu     = constants.mu;

      if (kinematics_ == Kinematics::small_strain)
        for (std::size_t q = 0; q < batch.n; ++q)
          {
            const Tensor2 &F = batch.F[q];
            Tensor2       &P = batch.P[q];
            check_not_inverted(F, model_name, q);

            const double e0 = F[0][0] - 1.;
            const double e1 = F[1][1] - 1.;
            const double e2 = F[2][2] - 1.;
            const double lt = lambda * (e0 + e1 + e2);
            P[0][0]         = lt + 2. * mu * e0;
            P[1][1]         = lt + 2. * mu * e1;
            P[2][2]         = lt + 2. * mu * e2;
            P[0][1] = P[1][0] = mu * (F[0][1] + F[1][0]);
            P[0][2] = P[2][0] = mu * (F[0][2] + F[2][0]);
            P[1][2] = P[2][1] = mu * (F[1][2] + F[2][1]);
          }
      else
        for (std::size_t q = 0; q < batch.n; ++q)
          {
            const Tensor2 &F = batch.F[q];
            Tensor2       &P = batch.P[q];
            Tensor2        R;
            polar_rotation_at(F, model_name, q, R);

            // R (U - I) = F - R and tr U = R : F.
            const double a = lambda * (contract(R, F) - 3.);
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                P[i][j] = 2. * mu * (F[i][j] - R[i][j]) + a * R[i][j];
          }
    }



    double
    LinearElastic::wave_speed(const Tensor2 &F, const double *) const
    {
      const double lambda  = constants.lambda;
      const double mu      = constants.mu;
      const double modulus = constants.p_wave_modulus();
      if (kinematics_ == Kinematics::small_strain)
        return std::sqrt(modulus / constants.density);

      // In the principal frame the tangent A = dP/dF has the normal part
      // A_iikk = lambda + 2 mu delta_ik and, for i != j,
      //   A_ijij = a_ij = 2 mu + g / L_ij,  A_ijji = b_ij = -g / L_ij,
      // with g = lambda tr(U - I) - 2 mu and L_ij = lambda_i + lambda_j the
      // sum of two principal stretches. For a rank-one M = m (x) n (|m| =
      // |n| = 1), with d_i = M_ii, tau = sum d_i = m . n, delta = sum d_i^2:
      //   A : M : M = lambda tau^2 + 2 mu delta + sum_{i!=j} b_ij d_i d_j
      //             + sum_{i!=j} a_ij M_ij^2.
      // (1) Bounding 2 b_ij M_ij M_ji by |b_ij| (M_ij^2 + M_ji^2) gives
      //     lambda + max(2 mu, a_ij + |b_ij|), which is exactly lambda + 2 mu
      //     for g <= 0: every state concrete survives.
      // (2) For g > 0, bounding the b-sum by b_max (tau^2 - delta) + 2 (b_max
      //     - b_min) delta, the a-sum by a_max (1 - delta), and maximising
      //     the result (linear in tau^2, delta) over tau^2 <= min(1, 3 delta),
      //     delta <= 1 gives max(a_max, 2 mu + b_max - 2 b_min,
      //     lambda + 2 mu + 2 (b_max - b_min)); exact for F = k Q.
      Tensor2 R;
      polar_rotation_at(F, model_name, no_index, R);
      const double g = lambda * (contract(R, F) - 3.) - 2. * mu;
      if (g <= 0.)
        return std::sqrt(modulus / constants.density);

      // The bound grows with x = 1/L_min and falls with y = 1/L_max, so use
      // L_min >= 2 sqrt(c_min), L_max <= 2 sqrt(c_max), where the extreme
      // eigenvalues of C = F^T F are bounded by the trace and deviator of C
      // (and c_min >= det C / c_max^2).
      const Tensor2 C       = dealii::transpose(F) * F;
      const double  q       = (C[0][0] + C[1][1] + C[2][2]) / 3.;
      double        dev_sqr = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          dev_sqr +=
            (C[i][j] - (i == j ? q : 0.)) * (C[i][j] - (i == j ? q : 0.));
      const double spread = std::sqrt(2. / 3. * dev_sqr);
      const double c_max  = q + spread;
      const double J      = determinant(F);
      const double c_min  = std::max(q - spread, J * J / (c_max * c_max));
      const double x      = 0.5 / std::sqrt(c_min);
      const double y      = 0.5 / std::sqrt(c_max);
      const double bound  = std::max({2. * mu + g * x,
                                      2. * mu + g * (2. * x - y),
                                      modulus + 2. * g * (x - y)});
      return std::sqrt(bound / constants.density);
    }



    double
    LinearElastic::strain_energy_density(const Tensor2 &F) const
    {
      const double lambda = constants.lambda;
      const double mu     = constants.mu;
      if (kinematics_ == Kinematics::small_strain)
        {
          double eps_sqr = 0.;
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              {
                const double e = 0.5 * (F[i][j] + F[j][i]) - (i == j ? 1. : 0.);
                eps_sqr += e * e;
              }
          const double tr = F[0][0] + F[1][1] + F[2][2] - 3.;
          return mu * eps_sqr + 0.5 * lambda * tr * tr;
        }

      // U - I = R^T F - I, formed directly for accuracy at small strain.
      const Tensor2 U      = dealii::transpose(polar_rotation(F)) * F;
      double        dU_sqr = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            const double d = U[i][j] - (i == j ? 1. : 0.);
            dU_sqr += d * d;
          }
      const double tr = U[0][0] + U[1][1] + U[2][2] - 3.;
      return mu * dU_sqr + 0.5 * lambda * tr * tr;
    }
  } // namespace Material
} // namespace Spall

namespace Spall
{
  namespace Material
  {
    SPALL_REGISTER_MATERIAL_MODEL(
      LinearElastic,
      "linear elastic",
      "Isotropic linear elasticity (Hooke's law) with 'small strain' or "
      "'corotational' kinematics; no damage, no state variables.")
  }
} // namespace Spall
