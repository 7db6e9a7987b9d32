// Re-basing the shape functions on the current configuration (issue 9,
// large deformation; doc/theory.md §17), on a 2D lattice of 10 x 10 cells
// and a 3D one of 5 x 5 x 5:
// - re-based after a homogeneous deformation F0, the rows still sum to one
//   (values) and zero (gradients), the particles' physical displacement
//   does not jump, and F, P are carried over;
// - a further homogeneous increment then gives F = F1 F0 at every
//   particle, boundary cells included (the re-based SCNI gradients are
//   linearly consistent in the reference configuration);
// - the deformation since the last re-basing decides when a particle is
//   due, not the total one.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <spall/base/effects.h>
#include <spall/efg/lattice_particles.h>
#include <spall/efg/subdomain.h>
#include <spall/material/interface.h>

#include <cmath>
#include <memory>
#include <numeric>

namespace
{
  using namespace Spall;

  std::unique_ptr<Material::Interface>
  neo_hookean()
  {
    dealii::ParameterHandler prm;
    Material::declare_parameters(prm);
    Effects::declare_parameters(prm);
    prm.parse_input_from_string("subsection Material\n"
                                "  set Model name = neo-Hookean\n"
                                "end\n");
    Effects effects;
    effects.parse_parameters(prm);
    return Material::create_material_model(prm, effects);
  }

  template <int dim>
  Material::Tensor2
  embed(const dealii::Tensor<2, dim> &A)
  {
    Material::Tensor2 B;
    for (unsigned int a = 0; a < 3; ++a)
      B[a][a] = 1;
    for (unsigned int a = 0; a < dim; ++a)
      for (unsigned int b = 0; b < dim; ++b)
        B[a][b] = A[a][b];
    return B;
  }

  template <int dim>
  void
  check_homogeneous_rebasing(const unsigned int n_cells)
  {
    const auto      material = neo_hookean();
    EFG::Parameters parameters;
    parameters.rebasing = true;
    std::array<unsigned int, dim> cells;
    cells.fill(n_cells);
    dealii::Point<dim> upper;
    for (unsigned int d = 0; d < dim; ++d)
      upper[d] = 1;
    EFG::Subdomain<dim> p(
      parameters,
      Idealization::plane_strain,
      *material,
      EFG::particles_in_box<dim>(dealii::Point<dim>(), upper, cells, 1));
    p.enable_fracture();
    p.setup();
    const unsigned int n = p.n_particles();
    const auto        &X = p.particles().position;

    // F0: a compression to 0.6 along the first axis with shear.
    dealii::Tensor<2, dim> F0, F1;
    for (unsigned int d = 0; d < dim; ++d)
      F0[d][d] = F1[d][d] = 1;
    F0[0][0] = 0.6;
    F0[1][0] = 0.3;
    F0[0][1] = -0.1;
    F1[1][1] = 0.7;
    F1[0][1] = 0.25;
    typename EFG::Subdomain<dim>::Vector f;
    for (unsigned int i = 0; i < n; ++i)
      p.displacement[i] = F0 * X[i] - X[i];
    p.compute_forces(0, f);
    double worst = 0;
    for (unsigned int i = 0; i < n; ++i)
      worst = std::max(worst, (p.deformation_gradient()[i] - embed(F0)).norm());
    EXPECT_LT(worst, 1e-12) << "linear consistency before re-basing";
    // The compression is past the Re-basing strain everywhere.
    EXPECT_EQ(p.due_for_rebasing().size(), n);

    const auto                before_u = p.physical_displacement();
    const auto                before_P = p.first_piola_stress();
    std::vector<unsigned int> all(n);
    std::iota(all.begin(), all.end(), 0u);
    p.rebuild_rows(all, [](const index_type, const dealii::Point<dim> &) {
      return true;
    });
    EXPECT_EQ(p.n_rebasings(), 1u);
    EXPECT_EQ(p.n_rebased_rows(), n);

    // No jump of the physical displacement; F and P carried over.
    const auto after_u = p.physical_displacement();
    double     jump    = 0;
    for (unsigned int i = 0; i < n; ++i)
      jump = std::max(jump, (after_u[i] - before_u[i]).norm());
    EXPECT_LT(jump, 1e-14);
    for (unsigned int i = 0; i < n; ++i)
      EXPECT_EQ(p.first_piola_stress()[i], before_P[i]);

    // Partition of unity of the new rows: a translation moves every
    // particle by itself and strains nothing.
    for (auto &u : p.displacement)
      u[0] += 1;
    const auto moved       = p.physical_displacement();
    double     translation = 0;
    for (unsigned int i = 0; i < n; ++i)
      translation =
        std::max(translation, std::abs(moved[i][0] - after_u[i][0] - 1));
    EXPECT_LT(translation, 1e-12);
    p.compute_forces(0, f);
    worst = 0;
    for (unsigned int i = 0; i < n; ++i)
      worst = std::max(worst, (p.deformation_gradient()[i] - embed(F0)).norm());
    EXPECT_LT(worst, 1e-12) << "a translation strained a re-based row";
    // Nothing is due now: the relative deformation is the identity.
    EXPECT_TRUE(p.due_for_rebasing().empty());

    // A further homogeneous increment, linear in the current positions
    // x = F0 X: F = F1 F0 everywhere.
    for (unsigned int i = 0; i < n; ++i)
      p.displacement[i] += (F1 * (F0 * X[i])) - F0 * X[i];
    p.compute_forces(0, f);
    worst = 0;
    for (unsigned int i = 0; i < n; ++i)
      worst =
        std::max(worst,
                 (p.deformation_gradient()[i] - embed<dim>(F1 * F0)).norm());
    std::cout << dim << "D: largest |F - F1 F0| after re-basing " << worst
              << "\n";
    EXPECT_LT(worst, 1e-10);
    // The physical positions follow the homogeneous motion too.
    const auto u = p.physical_displacement();
    worst        = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        dealii::Tensor<1, dim> shift;
        shift[0] = 1;
        worst =
          std::max(worst, (X[i] + u[i] - (F1 * (F0 * X[i])) - shift).norm());
      }
    EXPECT_LT(worst, 1e-10);
  }
} // namespace

TEST(Rebasing, HomogeneousDeformation2D)
{
  check_homogeneous_rebasing<2>(10);
}

TEST(Rebasing, HomogeneousDeformation3D)
{
  check_homogeneous_rebasing<3>(5);
}
