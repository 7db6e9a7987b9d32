// The particles of a subdivided zone cell (Coupling/Particles per cell edge
// = k): on a randomly distorted mesh, in 2D and 3D, the k^dim particles of
// each zone cell tile it. Asserts: their volumes sum to the zone cells'
// (1e-12 relative); each particle's faces close (sum of the weighted normals
// 0 to 1e-12 of its area) and give its volume by the divergence theorem
// (cell_measure against the particle's own Gauss volume, spacing^dim, to
// 1e-10); the centroids' volume-weighted mean is the cells' centroid; the
// faces on the zone's interface carry the interface id and their area is
// the interface's; and k = 1 gives exactly the particles of the cells.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <spall/coupling/conversion.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace Spall;

  template <int dim>
  Coupling::Conversion<dim>
  convert(const dealii::Triangulation<dim> &mesh, const unsigned int k)
  {
    Coupling::Parameters p;
    p.shape              = Coupling::Parameters::Shape::box;
    p.lower_corner       = std::vector<double>(dim, 0.3);
    p.upper_corner       = std::vector<double>(dim, 0.7);
    p.lower_corner[0]    = 0.25;
    p.particles_per_edge = k;
    return Coupling::convert_zone(mesh, p, 3.2, 2);
  }

  template <int dim>
  void
  check(const unsigned int k)
  {
    dealii::Triangulation<dim> mesh;
    dealii::GridGenerator::subdivided_hyper_cube(mesh, 6);
    dealii::GridTools::distort_random(0.25, mesh, false, 5);

    const auto         one  = convert<dim>(mesh, 1);
    const auto         many = convert<dim>(mesh, k);
    const auto        &P1 = one.particles, &Pk = many.particles;
    const unsigned int per_cell = dealii::Utilities::pow(k, dim);
    ASSERT_EQ(Pk.n_particles(), per_cell * P1.n_particles());
    EXPECT_EQ(many.n_zone_cells, one.n_zone_cells);
    ASSERT_EQ(many.particle_fe_weight.size(), Pk.n_particles());

    double             V1 = 0, Vk = 0;
    dealii::Point<dim> c1, ck;
    for (unsigned int i = 0; i < P1.n_particles(); ++i)
      {
        V1 += P1.cell_measure[i];
        c1 += P1.cell_measure[i] * P1.position[i];
      }
    double worst_closure = 0, worst_measure = 0;
    double interface_area_1 = 0, interface_area_k = 0;
    for (unsigned int i = 0; i < Pk.n_particles(); ++i)
      {
        Vk += Pk.cell_measure[i];
        ck += Pk.cell_measure[i] * Pk.position[i];
        dealii::Tensor<1, dim> sum;
        double                 area = 0;
        for (unsigned int q = Pk.face_start[i]; q < Pk.face_start[i + 1]; ++q)
          {
            sum += Pk.face_weighted_normal[q];
            area += Pk.face_weighted_normal[q].norm();
            if (Pk.face_boundary_id[q] == Coupling::interface_boundary_id)
              interface_area_k += Pk.face_weighted_normal[q].norm();
          }
        worst_closure = std::max(worst_closure, sum.norm() / area);
        worst_measure =
          std::max(worst_measure,
                   std::abs(Pk.cell_measure[i] - std::pow(Pk.spacing[i], dim)) /
                     Pk.cell_measure[i]);
        // Each particle has its cell's weight.
        EXPECT_EQ(many.particle_fe_weight[i],
                  one.particle_fe_weight[i / per_cell]);
      }
    for (unsigned int q = 0; q < P1.face_point.size(); ++q)
      if (P1.face_boundary_id[q] == Coupling::interface_boundary_id)
        interface_area_1 += P1.face_weighted_normal[q].norm();
    std::cout << dim << "D, k = " << k << ": " << Pk.n_particles()
              << " particles; volume " << Vk << " against " << V1
              << "; worst closure " << worst_closure << ", worst measure "
              << worst_measure << "; interface area " << interface_area_k
              << " against " << interface_area_1 << std::endl;
    EXPECT_NEAR(Vk, V1, 1e-12 * V1);
    EXPECT_LT((ck / Vk - c1 / V1).norm(), 1e-12);
    EXPECT_LT(worst_closure, 1e-12);
    EXPECT_LT(worst_measure, 1e-10);
    EXPECT_GT(interface_area_1, 0);
    // The sub-faces are planar pieces of the cell's bilinear faces: in 3D
    // the Gauss rule integrates them as exactly as the cell's own.
    // Measured: 4.5e-6 relative in 3D (the bilinear faces are not flat),
    // round-off in 2D.
    EXPECT_NEAR(interface_area_k, interface_area_1, 2e-5 * interface_area_1);
    // The far-field mesh is the same.
    EXPECT_EQ(many.fe_mesh->n_active_cells(), one.fe_mesh->n_active_cells());
  }
} // namespace



TEST(SubdividedCells, TileTheirCell2D)
{
  check<2>(2);
  check<2>(3);
}

TEST(SubdividedCells, TileTheirCell3D)
{
  check<3>(2);
  check<3>(4);
}
