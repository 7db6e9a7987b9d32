// Patch test (issue 2): a linear displacement field prescribed on the
// boundary gives the exact constant strain inside, to 1e-8, in 2D and 3D,
// with both kernels, with and without stabilisation, on a lattice and on a
// distorted mesh.
//
// The static problem is solved through the subdomain's own force
// computation: with a small-strain linear elastic material the internal
// force is exactly linear in the nodal displacements, so its columns give
// the stiffness K; the boundary condition is the same collocation of the
// physical (MLS) displacement at the boundary face centres that the time
// loop uses for its velocity constraints. The saddle-point system
// [K C^T; C 0] [u; lambda] = [0; g] is solved densely.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <spall/base/effects.h>
#include <spall/efg/lattice_particles.h>
#include <spall/efg/mesh_particles.h>
#include <spall/efg/subdomain.h>
#include <spall/material/interface.h>

#include <Eigen/Dense>

#include "../test_utilities.h"

#include <iostream>

namespace
{
  std::unique_ptr<Spall::Material::Interface>
  small_strain_elastic()
  {
    dealii::ParameterHandler prm;
    Spall::Material::declare_parameters(prm);
    Spall::Effects::declare_parameters(prm);
    prm.parse_input_from_string("subsection Material\n"
                                "  set Model name = linear elastic\n"
                                "  subsection Linear elastic\n"
                                "    set Density = 2440\n"
                                "    set Young's modulus = 30e9\n"
                                "    set Poisson's ratio = 0.25\n"
                                "    set Kinematics = small strain\n"
                                "  end\n"
                                "end\n");
    Spall::Effects effects;
    effects.parse_parameters(prm);
    return Spall::Material::create_material_model(prm, effects);
  }



  /**
   * Solve the patch test on @p cloud; return the largest deviation of the
   * particles' displacement gradients from the prescribed one, relative to
   * its norm.
   */
  template <int dim>
  double
  patch_test(Spall::EFG::ParticleCloud<dim> cloud,
             const Spall::EFG::Parameters  &parameters)
  {
    const auto                 material = small_strain_elastic();
    Spall::EFG::Subdomain<dim> subdomain(
      parameters,
      dim == 3 ? Spall::Idealization::three_dimensional
               : Spall::Idealization::plane_strain,
      *material,
      std::move(cloud));
    subdomain.setup();
    const unsigned int n  = subdomain.n_particles();
    const unsigned int nd = n * dim;

    // The prescribed linear field u = a + B X.
    dealii::Tensor<1, dim> a;
    dealii::Tensor<2, dim> B;
    for (unsigned int i = 0; i < dim; ++i)
      {
        a[i] = 1e-3 * (i + 1);
        for (unsigned int j = 0; j < dim; ++j)
          B[i][j] = 1e-3 * (0.3 + 0.7 * i - 0.4 * j + (i == j ? 0.5 : 0));
      }

    // Stiffness by columns: f(u) = -K u exactly for this material.
    Eigen::MatrixXd                             K(nd, nd);
    typename Spall::EFG::Subdomain<dim>::Vector force;
    const double                                delta = 1e-3;
    for (unsigned int j = 0; j < nd; ++j)
      {
        std::fill(subdomain.displacement.begin(),
                  subdomain.displacement.end(),
                  dealii::Tensor<1, dim>());
        subdomain.displacement[j / dim][j % dim] = delta;
        subdomain.compute_forces(0, force, true);
        for (unsigned int i = 0; i < nd; ++i)
          K(i, j) = -force[i / dim][i % dim] / delta;
      }

    // Collocation of the physical displacement at the boundary face
    // centres, every component.
    std::vector<dealii::Point<dim>> centres;
    for (const auto &face : Spall::EFG::boundary_faces(subdomain.particles()))
      centres.push_back(face.centre);
    const Spall::EFG::CSRRows<double> rows = subdomain.shape_values_at(centres);
    const unsigned int                n_all = centres.size() * dim;
    Eigen::MatrixXd                   C     = Eigen::MatrixXd::Zero(n_all, nd);
    Eigen::VectorXd                   g(n_all);
    for (unsigned int r = 0; r < centres.size(); ++r)
      for (unsigned int c = 0; c < dim; ++c)
        {
          for (unsigned int k = rows.start[r]; k < rows.start[r + 1]; ++k)
            C(r * dim + c, rows.node[k] * dim + c) = rows.coefficient[k];
          g[r * dim + c] = a[c] + (B * dealii::Tensor<1, dim>(centres[r]))[c];
        }
    // The constraints along the edges of a 3D box are (nearly) dependent,
    // so the saddle-point system is singular. Instead: u = u_p + Z y with
    // C u_p = g (least norm) and Z an orthonormal basis of the null space
    // of C, both from a singular value decomposition with a rank cut at
    // 1e-10 of the largest singular value; then Z^T K Z y = -Z^T K u_p.
    Eigen::BDCSVD<Eigen::MatrixXd> svd(C,
                                       Eigen::ComputeFullU |
                                         Eigen::ComputeFullV);
    svd.setThreshold(1e-10);
    const unsigned int    rank = svd.rank();
    const Eigen::MatrixXd Z    = svd.matrixV().rightCols(nd - rank);
    EXPECT_GT(nd - rank, 0u) << "the patch must have interior unknowns";
    const Eigen::VectorXd u_p      = svd.solve(g);
    const Eigen::MatrixXd K_scaled = K / K.cwiseAbs().maxCoeff();
    const Eigen::MatrixXd KZ       = K_scaled * Z;
    const Eigen::VectorXd y =
      (Z.transpose() * KZ).ldlt().solve(-Z.transpose() * (K_scaled * u_p));
    const Eigen::VectorXd x = u_p + Z * y;
    // Every constraint, also the dependent ones, holds.
    EXPECT_LT((C * x.head(nd) - g).norm(), 1e-10 * g.norm());

    for (unsigned int i = 0; i < nd; ++i)
      subdomain.displacement[i / dim][i % dim] = x[i];
    subdomain.compute_forces(0, force, false);
    double error = 0;
    for (unsigned int p = 0; p < n; ++p)
      {
        const auto &F = subdomain.deformation_gradient()[p];
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            error = std::max(error,
                             std::abs(F[i][j] - (i == j) - B[i][j]) / B.norm());
      }
    return error;
  }



  std::vector<Spall::EFG::Parameters>
  variants()
  {
    std::vector<Spall::EFG::Parameters> v;
    for (const auto kernel : {Spall::EFG::KernelType::exponential,
                              Spall::EFG::KernelType::cubic_spline})
      for (const auto stabilization : {Spall::EFG::Stabilization::none,
                                       Spall::EFG::Stabilization::pair_penalty})
        {
          Spall::EFG::Parameters p;
          p.kernel                    = kernel;
          p.dilation                  = 1.8;
          p.stabilization             = stabilization;
          p.stabilization_coefficient = 0.05;
          v.push_back(p);
        }
    return v;
  }
} // namespace



TEST(PatchTest, Lattice2D)
{
  for (const auto &p : variants())
    {
      const double e =
        patch_test<2>(Spall::EFG::particles_in_box<2>(dealii::Point<2>(0, 0),
                                                      dealii::Point<2>(1, 0.8),
                                                      {{10, 8}},
                                                      1),
                      p);
      std::cout << "2D lattice: max |grad u - B| / |B| = " << e << "\n";
      EXPECT_LT(e, 1e-8);
    }
}



TEST(PatchTest, Lattice3D)
{
  for (const auto &p : variants())
    {
      const double e = patch_test<3>(
        Spall::EFG::particles_in_box<3>(dealii::Point<3>(0, 0, 0),
                                        dealii::Point<3>(0.7, 0.7, 0.7),
                                        {{7, 7, 7}},
                                        1),
        p);
      std::cout << "3D lattice: max |grad u - B| / |B| = " << e << "\n";
      EXPECT_LT(e, 1e-8);
    }
}



TEST(PatchTest, UnstructuredMeshes)
{
  // Unstructured triangles and tetrahedra from gmsh: particles are not on
  // a lattice and their cells are irregular.
  const std::string data = SpallTest::source_dir() + "/tests/efg/data/";
  Spall::EFG::MeshParticleOptions triangles, tetrahedra;
  triangles.mesh_size  = 0.08;
  tetrahedra.mesh_size = 0.2;
  for (auto p : variants())
    {
      p.dilation      = 2.5;
      const double e2 = patch_test<2>(Spall::EFG::particles_from_mesh<2>(
                                        data + "clockwise_tri.geo", triangles),
                                      p);
      const double e3 =
        patch_test<3>(Spall::EFG::particles_from_mesh<3>(data + "box_tet.geo",
                                                         tetrahedra),
                      p);
      std::cout << "triangles: " << e2 << ", tetrahedra: " << e3 << "\n";
      EXPECT_LT(e2, 1e-8);
      EXPECT_LT(e3, 1e-8);
    }
}
