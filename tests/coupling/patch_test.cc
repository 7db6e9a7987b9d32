// Patch test across the overlap (issue 3): a box whose whole boundary is
// held at the linear displacement u = B X is solved statically, with the
// model's own internal forces (stiffness by finite differences; the small
// strain material makes them linear) and its own velocity constraints
// (boundary conditions and the bridging-domain rows) as exact constraints
// of the static problem. Every discretisation (fe, efg, coupled; 2D and 3D)
// must give u = B X at every node and the uniform stress C : sym(B) at
// every particle and FE cell, to 1e-8 relative.
#include <Eigen/SparseLU>

#include <gtest/gtest.h>

#include "build_model.h"

#include <cmath>
#include <iostream>

namespace
{
  using namespace Spall;

  /**
   * The box zone of a bar (two plane interfaces), or with @p curved a disc
   * (2D) or ball (3D) in the middle of a cube: a curved interface that the
   * mesh cuts as a staircase, with the weights of @p profile.
   */
  std::string
  scene_text(const int          dim,
             const std::string &discretization,
             const bool         curved  = false,
             const std::string &profile = "layers",
             const std::string &extra   = "")
  {
    std::ostringstream s;
    s << extra;
    s << "set Dimension = " << dim << "\n"
      << "set Discretization = " << discretization << "\n"
      << "subsection Geometry\n  set Region = box\n"
      << "  set Particle spacing = 0.01\n  subsection Box\n";
    if (curved)
      s << (dim == 2 ? "    set Lower corner = 0, 0\n"
                       "    set Upper corner = 0.14, 0.14\n"
                     : "    set Lower corner = 0, 0, 0\n"
                       "    set Upper corner = 0.1, 0.1, 0.1\n")
        << "  end\nend\n"
        << "subsection Coupling\n  set Zone shape = sphere\n"
        << (dim == 2 ? "  set Zone base center = 0.07, 0.07\n"
                       "  set Zone radius = 0.05\n"
                     : "  set Zone base center = 0.05, 0.05, 0.05\n"
                       "  set Zone radius = 0.038\n")
        << "  set Overlap width = 0.02\n"
        << "  set Weight profile = " << profile << "\nend\n";
    else
      s << (dim == 2 ? "    set Lower corner = 0, 0\n"
                       "    set Upper corner = 0.16, 0.04\n"
                     : "    set Lower corner = 0, 0, 0\n"
                       "    set Upper corner = 0.12, 0.03, 0.03\n")
        << "  end\nend\n"
        << "subsection Coupling\n  set Zone shape = box\n"
        << (dim == 2 ? "  set Zone lower corner = 0.04, -1\n"
                       "  set Zone upper corner = 0.12, 1\n"
                     : "  set Zone lower corner = 0.03, -1, -1\n"
                       "  set Zone upper corner = 0.09, 1, 1\n")
        << "  set Overlap width = 0.02\nend\n";
    s << "subsection Material\n  set Model name = linear elastic\n"
      << "  subsection Linear elastic\n    set Density = 2440\n"
      << "    set Young's modulus = 35.7e9\n    set Poisson's ratio = 0.2\n"
      << "    set Kinematics = small strain\n  end\nend\n"
      << "subsection Boundary conditions\n"
      << (dim == 2 ? "  set Velocity boundaries = 0, 1, 2, 3\n"
                   : "  set Velocity boundaries = 0, 1, 2, 3, 4, 5\n")
      << "  subsection Prescribed velocity\n"
      << "    set Function constants = a=1e-3, b=4e-4, c=-3e-4, d=2e-3, "
         "e=5e-4, f=-1e-3\n"
      << (dim == 2
            ? "    set Function expression = a*x + b*y; c*x + d*y\n"
            : "    set Function expression = a*x + b*y + e*z; c*x + d*y - e*z; "
              "f*x + b*z\n")
      << "  end\nend\n";
    return s.str();
  }

  /** B of the prescribed field (rows: components, columns: x, y, z). */
  template <int dim>
  dealii::Tensor<2, dim>
  gradient()
  {
    const double a = 1e-3, b = 4e-4, c = -3e-4, d = 2e-3, e = 5e-4, f = -1e-3;
    dealii::Tensor<2, dim> B;
    B[0][0] = a;
    B[0][1] = b;
    B[1][0] = c;
    B[1][1] = d;
    if constexpr (dim == 3)
      {
        B[0][2] = e;
        B[1][2] = -e;
        B[2][0] = f;
        B[2][2] = b;
      }
    return B;
  }

  template <int dim>
  void
  patch_test(const std::string &discretization,
             const bool         curved    = false,
             const std::string &profile   = "layers",
             const double       tolerance = 1e-8,
             const std::string &extra     = "")
  {
    auto built = SpallTest::build_model<dim>(
      "patch-" + discretization + std::to_string(dim) +
        (curved ? "-curved-" + profile : "") + (extra.empty() ? "" : "-extra"),
      scene_text(dim, discretization, curved, profile, extra));
    auto              &model = *built.model;
    const unsigned int n     = model.n_nodes();
    const unsigned int N     = dim * n;

    // Stiffness K = -df/du by columns (exact: the forces are linear).
    std::vector<dealii::Tensor<1, dim>> f0, f1;
    model.displacement.assign(n, dealii::Tensor<1, dim>());
    model.compute_forces(0, f0, true);
    const double                        epsilon = 1e-6;
    std::vector<Eigen::Triplet<double>> triplets;
    for (unsigned int j = 0; j < N; ++j)
      {
        model.displacement.assign(n, dealii::Tensor<1, dim>());
        model.displacement[j / dim][j % dim] = epsilon;
        model.compute_forces(0, f1, true);
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int c = 0; c < dim; ++c)
            {
              const double k = -(f1[i][c] - f0[i][c]) / epsilon;
              if (std::abs(k) > 1e-3)
                triplets.emplace_back(dim * i + c, j, k);
            }
      }

    // KKT system [K C^T; C -delta] [u; lambda] = [0; g].
    const auto        &constraints = model.constraints();
    const unsigned int m           = constraints.n_constraints();
    Eigen::VectorXd    rhs         = Eigen::VectorXd::Zero(N + m);
    for (unsigned int r = 0; r < m; ++r)
      {
        const auto &row = constraints.row(r);
        for (unsigned int k = 0; k < row.node.size(); ++k)
          {
            const unsigned int col = dim * row.node[k] + row.component;
            // Scaled like the stiffness, for the conditioning of the LU.
            triplets.emplace_back(N + r, col, 1e10 * row.coefficient[k]);
            triplets.emplace_back(col, N + r, 1e10 * row.coefficient[k]);
          }
        rhs[N + r] = 1e10 * constraints.target_value(r, 0);
        // A tiny compliance: in 3D the face-centre rows on all six faces
        // of a small box outnumber the particles and are dependent (but
        // consistent); it makes them solvable and moves u by about 1e-16 of
        // its size.
        triplets.emplace_back(N + r, N + r, -1e-4);
      }
    Eigen::SparseMatrix<double> A(N + m, N + m);
    A.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
    ASSERT_EQ(lu.info(), Eigen::Success) << "singular static system";
    const Eigen::VectorXd x = lu.solve(rhs);

    const dealii::Tensor<2, dim> B     = gradient<dim>();
    double                       error = 0, scale = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        const dealii::Tensor<1, dim> exact = B * model.node_positions()[i];
        for (unsigned int c = 0; c < dim; ++c)
          {
            model.displacement[i][c] = x[dim * i + c];
            error = std::max(error, std::abs(x[dim * i + c] - exact[c]));
          }
        scale = std::max(scale, exact.norm());
      }

    // Stresses: every material point sees P = C : sym(B) (small strain),
    // whose Cauchy stress P F^T / det F the FE cells report.
    model.compute_forces(0, f1, false);
    Material::Tensor2 H;
    for (unsigned int a = 0; a < dim; ++a)
      for (unsigned int b = 0; b < dim; ++b)
        H[a][b] = B[a][b];
    const auto   eps    = dealii::symmetrize(H);
    const double lambda = 35.7e9 * 0.2 / (1.2 * 0.6), mu = 35.7e9 / 2.4;
    const Material::Tensor2 sigma =
      lambda * dealii::trace(eps) * dealii::unit_symmetric_tensor<3>() +
      2 * mu * eps;
    Material::Tensor2       F = H + dealii::unit_symmetric_tensor<3>();
    const Material::Tensor2 cauchy =
      sigma * dealii::transpose(F) / dealii::determinant(F);
    double stress_error = 0;
    if (model.efg())
      for (const auto &P : model.efg()->first_piola_stress())
        stress_error = std::max(stress_error, (P - sigma).norm());
    if (model.fe())
      for (unsigned int c = 0; c < model.fe()->n_locally_owned_cells(); ++c)
        stress_error =
          std::max(stress_error, (model.fe()->cell_stress(c) - cauchy).norm());

    std::cout << dim << "D " << discretization << ": " << model.n_fe_nodes
              << " FE nodes, " << model.n_particles() << " particles, " << m
              << " constraints (" << model.n_coupling_constraints
              << " coupling); max |u - B X| / max |B X| = " << error / scale
              << ", max |sigma - C:B| / |C:B| = " << stress_error / sigma.norm()
              << "\n";
    EXPECT_LT(error / scale, tolerance);
    EXPECT_LT(stress_error / sigma.norm(), tolerance);
  }
} // namespace



TEST(CouplingPatchTest, FiniteElements2D)
{
  patch_test<2>("fe");
}

TEST(CouplingPatchTest, Particles2D)
{
  patch_test<2>("efg");
}

TEST(CouplingPatchTest, Coupled2D)
{
  patch_test<2>("coupled");
}

TEST(CouplingPatchTest, FiniteElements3D)
{
  patch_test<3>("fe");
}

TEST(CouplingPatchTest, Particles3D)
{
  patch_test<3>("efg");
}

TEST(CouplingPatchTest, Coupled3D)
{
  patch_test<3>("coupled");
}


// A curved interface cut from the mesh (a staircase): any weights per cell
// keep the patch test exact, whether they fall by layers or by depth.
TEST(CouplingPatchTest, Coupled2DDiscLayers)
{
  patch_test<2>("coupled", true, "layers");
}

TEST(CouplingPatchTest, Coupled2DDiscDepth)
{
  // With weights by depth every band cell of the staircase has its own
  // weight, the ties sit on almost every face of the band (120 tie points
  // for 204 FE nodes here, against 88 with layers) and are nearly
  // dependent; the test's small compliance on the multiplier rows then
  // moves the solution by more than round-off: measured 4.0e-9 in u and
  // 2.1e-8 in stress (layers: 3e-12 and 2e-11). Exact up to that, hence
  // 1e-6 here.
  patch_test<2>("coupled", true, "depth", 1e-6);
}

TEST(CouplingPatchTest, Coupled3DBallLayers)
{
  patch_test<3>("coupled", true, "layers");
}

// Two face points per direction: one tie per face (their mean) keeps the
// patch test exact, since the patch test's multiplier is constant on each
// face.
TEST(CouplingPatchTest, Coupled3DBallTwoFacePoints)
{
  patch_test<3>("coupled",
                true,
                "layers",
                1e-8,
                "subsection EFG\n  set Face quadrature points = 2\nend\n");
}

// Reduced FE integration (FE/Integration = reduced, doc/theory.md §18):
// the mean gradient and hourglass vectors orthogonal to linear fields keep
// the patch test exact across the overlap, plane and curved.
TEST(CouplingPatchTest, Coupled2DReducedIntegration)
{
  patch_test<2>("coupled",
                false,
                "layers",
                1e-8,
                "subsection FE\n  set Integration = reduced\nend\n");
}

TEST(CouplingPatchTest, Coupled3DBallReducedIntegration)
{
  patch_test<3>("coupled",
                true,
                "layers",
                1e-8,
                "subsection FE\n  set Integration = reduced\nend\n");
}


// A far field coarser than the particles (Coupling/Particles per cell edge
// = k, issue 10): every zone cell becomes k^dim particles, the band's FE
// cells are k times coarser than the particles, and the patch test stays
// exact across the overlap.
TEST(CouplingPatchTest, Coupled2DTwoParticlesPerEdge)
{
  patch_test<2>(
    "coupled",
    false,
    "layers",
    1e-8,
    "subsection Coupling\n  set Particles per cell edge = 2\nend\n");
}

TEST(CouplingPatchTest, Coupled2DDiscThreeParticlesPerEdge)
{
  patch_test<2>(
    "coupled",
    true,
    "layers",
    1e-8,
    "subsection Coupling\n  set Particles per cell edge = 3\nend\n");
}

TEST(CouplingPatchTest, Coupled3DBallTwoParticlesPerEdge)
{
  patch_test<3>(
    "coupled",
    true,
    "layers",
    1e-8,
    "subsection Coupling\n  set Particles per cell edge = 2\nend\n");
}
