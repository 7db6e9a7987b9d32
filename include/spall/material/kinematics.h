#ifndef spall_material_kinematics_h
#define spall_material_kinematics_h

#include <spall/material/interface.h>

#include <cstddef>

namespace Spall
{
  namespace Material
  {
    /**
     * @name Kinematics shared by the material updates
     *
     * The 3x3 operations that the models' update() needs on a
     * deformation gradient, inline so that they stay in the per-point
     * loops, and the error that every model raises at an inverted point.
     * (polar_rotation() is declared in linear_elastic.h, next to the update
     * that it is tuned for.)
     */
    /** @{ */

    /** det A, by expansion along the first row. */
    inline double
    determinant(const Tensor2 &A)
    {
      return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) +
             A[0][1] * (A[1][2] * A[2][0] - A[1][0] * A[2][2]) +
             A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    }

    /**
     * Cofactor matrix C = det(A) A^{-T} of @p A, into @p C; returns det(A)
     * (the expansion of determinant() along the first row).
     */
    inline double
    cofactor(const Tensor2 &A, Tensor2 &C)
    {
      C[0][0] = A[1][1] * A[2][2] - A[1][2] * A[2][1];
      C[0][1] = A[1][2] * A[2][0] - A[1][0] * A[2][2];
      C[0][2] = A[1][0] * A[2][1] - A[1][1] * A[2][0];
      C[1][0] = A[0][2] * A[2][1] - A[0][1] * A[2][2];
      C[1][1] = A[0][0] * A[2][2] - A[0][2] * A[2][0];
      C[1][2] = A[0][1] * A[2][0] - A[0][0] * A[2][1];
      C[2][0] = A[0][1] * A[1][2] - A[0][2] * A[1][1];
      C[2][1] = A[0][2] * A[1][0] - A[0][0] * A[1][2];
      C[2][2] = A[0][0] * A[1][1] - A[0][1] * A[1][0];
      return A[0][0] * C[0][0] + A[0][1] * C[0][1] + A[0][2] * C[0][2];
    }

    /** Cofactor matrix det(A) A^{-T} of @p A. */
    inline Tensor2
    cofactor(const Tensor2 &A)
    {
      Tensor2 C;
      cofactor(A, C);
      return C;
    }

    /** The double contraction A : B = sum_ij A_ij B_ij. */
    inline double
    contract(const Tensor2 &A, const Tensor2 &B)
    {
      double sum = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          sum += A[i][j] * B[i][j];
      return sum;
    }

    /** Point index of throw_inverted() meaning "not in a batch". */
    constexpr std::size_t no_index = static_cast<std::size_t>(-1);

    /**
     * Throw the std::runtime_error of an inverted material point
     * (det F = @p J <= 0): "<@p who>: inverted material point (det F = J <=
     * 0) at index <@p point> of the batch; ..." (without the index for
     * @p point = no_index), with the usual cause.
     */
    [[noreturn]] void
    throw_inverted(const char *who, double J, std::size_t point);

    /**
     * J = det @p F, after checking that the point is not inverted (J > 0;
     * throw_inverted(@p who, J, @p point) otherwise).
     */
    inline double
    check_not_inverted(const Tensor2    &F,
                       const char       *who,
                       const std::size_t point)
    {
      const double J = determinant(F);
      if (!(J > 0.))
        throw_inverted(who, J, point);
      return J;
    }

    /** @} */
  } // namespace Material
} // namespace Spall

#endif
