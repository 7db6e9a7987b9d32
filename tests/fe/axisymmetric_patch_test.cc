// The axisymmetric patch test (issue 15). In the meridian plane (r, z)
// the field u_r = a r, u_z = d z + e has constant strains (eps_rr =
// eps_tt = a, eps_zz = d) and so a constant stress with sigma_rr =
// sigma_tt, which satisfies the axisymmetric equilibrium equations
// d sigma_rr/dr + (sigma_rr - sigma_tt)/r = 0 and d sigma_zz/dz = 0 with no
// body force. It lies in the Q1 space (and is reproduced by the linear
// MLS basis), so the discrete internal force of every node not on the
// boundary must vanish to round-off: the gradient term -int P : grad N dV
// and the hoop term -int P_tt N / r dV (both with dV = 2 pi r dA) must
// cancel exactly. The stresses must equal C : eps everywhere.
#include <gtest/gtest.h>

#include "../coupling/build_model.h"

#include <cmath>
#include <iostream>

namespace
{
  const double E = 35.7e9, nu = 0.2, a = 1e-3, d = -4e-4, e = 2e-5;

  void
  patch_test(const std::string &discretization)
  {
    std::ostringstream s;
    s << "set Dimension = 2\nset Two-dimensional model = axisymmetric\n"
      << "set Discretization = " << discretization << "\n"
      << "subsection Geometry\n  set Region = box\n"
      << "  set Particle spacing = 0.01\n  subsection Box\n"
      << "    set Lower corner = 0.1, 0\n    set Upper corner = 0.2, 0.06\n"
      << "  end\nend\n"
      << "subsection Material\n  set Model name = linear elastic\n"
      << "  subsection Linear elastic\n    set Young's modulus = " << E
      << "\n    set Poisson's ratio = " << nu << "\n"
      << "    set Kinematics = small strain\n  end\nend\n";
    auto built =
      SpallTest::build_model<2>("axisymmetric-patch-" + discretization,
                                s.str());
    auto              &model = *built.model;
    const unsigned int n     = model.n_nodes();
    for (unsigned int i = 0; i < n; ++i)
      {
        const auto &X            = model.node_positions()[i];
        model.displacement[i][0] = a * X[0];
        model.displacement[i][1] = d * X[1] + e;
      }
    std::vector<dealii::Tensor<1, 2>> f(n);
    model.compute_forces(0, f, false);

    // Interior nodes: off the boundary for the vertices; for the particles
    // more than a support radius (1.6 spacings) inside, so that no
    // boundary face point is in the support (particle rows z = 0.025,
    // 0.035).
    const double margin   = discretization == "fe" ? 1e-9 : 0.02;
    double       interior = 0, boundary = 0;
    unsigned int n_interior = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        const auto &X      = model.node_positions()[i];
        const bool  inside = X[0] > 0.1 + margin && X[0] < 0.2 - margin &&
                            X[1] > margin && X[1] < 0.06 - margin;
        n_interior += inside;
        (inside ? interior : boundary) =
          std::max(inside ? interior : boundary, f[i].norm());
      }

    // C : eps with eps = diag(a, d, a) (rr, zz, tt).
    const double             lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
    const double             mu     = E / (2 * (1 + nu));
    Spall::Material::Tensor2 H;
    H[0][0]                            = a;
    H[1][1]                            = d;
    H[2][2]                            = a;
    const Spall::Material::Tensor2 eps = dealii::symmetrize(H);
    const Spall::Material::Tensor2 sigma =
      lambda * dealii::trace(eps) * dealii::unit_symmetric_tensor<3>() +
      2 * mu * eps;
    const Spall::Material::Tensor2 F = H + dealii::unit_symmetric_tensor<3>();
    const Spall::Material::Tensor2 cauchy =
      sigma * dealii::transpose(F) / dealii::determinant(F);
    double stress_error = 0;
    if (model.fe())
      for (unsigned int c = 0; c < model.fe()->n_locally_owned_cells(); ++c)
        stress_error =
          std::max(stress_error, (model.fe()->cell_stress(c) - cauchy).norm());
    if (model.efg())
      for (const auto &P : model.efg()->first_piola_stress())
        stress_error = std::max(stress_error, (P - sigma).norm());

    // The check must not be empty.
    ASSERT_GT(n_interior, 10u);
    std::cout << discretization << ": " << n_interior
              << " interior nodes, max interior |f| / max boundary |f| = "
              << interior / boundary << ", max |sigma - C:eps| / |C:eps| = "
              << stress_error / sigma.norm() << "\n";
    // FE: round-off of sums of about 10 terms of the size of a boundary
    // force. The particles leave 7.3e-7 (measured; not round-off, so the
    // axisymmetric SCNI is consistent only to that level: doc/testing.md).
    // A halved hoop term leaves a residual of h / r (5 %) either way.
    EXPECT_LT(interior / boundary, discretization == "fe" ? 1e-10 : 1e-5);
    EXPECT_LT(stress_error / sigma.norm(), 1e-10);
  }
} // namespace



TEST(AxisymmetricPatchTest, FiniteElements)
{
  patch_test("fe");
}

TEST(AxisymmetricPatchTest, Particles)
{
  patch_test("efg");
}
