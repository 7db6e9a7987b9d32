// Particles from gmsh meshes: volumes, the SCNI invariant
// sum_q x_q (x) n_q w_q = V I per cell, cancellation of shared faces,
// boundary and material ids from physical groups, and the errors for bad
// input. Meshes are in tests/efg/data (their .geo files say how the .msh
// files were made; the hand-written .msh files say what is wrong in them).
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <spall/efg/lattice_particles.h>
#include <spall/efg/mesh_particles.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

using namespace Spall::EFG;
using dealii::Point;
using dealii::Tensor;

namespace
{
  std::string
  data(const std::string &name)
  {
    // The source tree CMake configured (the library's public compile
    // definition); ctest sets the same in the environment.
    const char *env = std::getenv("SPALL_SOURCE_DIR");
    return (env != nullptr ? std::string(env) : std::string(SPALL_SOURCE_DIR)) +
           "/tests/efg/data/" + name;
  }

  MeshParticleOptions
  with_points(const unsigned int n, const double mesh_size = 0)
  {
    MeshParticleOptions options;
    options.face_quadrature_points = n;
    options.mesh_size              = mesh_size;
    return options;
  }

  template <int dim>
  double
  total_measure(const ParticleCloud<dim> &cloud)
  {
    double v = 0;
    for (const double m : cloud.cell_measure)
      v += m;
    return v;
  }

  /** max over cells of |sum_q x_q (x) n_q w_q - V I| / V. */
  template <int dim>
  double
  invariant_error(const ParticleCloud<dim> &cloud)
  {
    double worst = 0;
    for (unsigned int i = 0; i < cloud.n_particles(); ++i)
      {
        Tensor<2, dim> m;
        for (unsigned int q = cloud.face_start[i]; q < cloud.face_start[i + 1];
             ++q)
          m += outer_product(Tensor<1, dim>(cloud.face_point[q]),
                             cloud.face_weighted_normal[q]);
        for (int d = 0; d < dim; ++d)
          m[d][d] -= cloud.cell_measure[i];
        worst = std::max(worst, m.norm() / cloud.cell_measure[i]);
      }
    return worst;
  }

  /** max over cells of |sum_q n_q w_q| / V^((dim-1)/dim): closed cells. */
  template <int dim>
  double
  closure_error(const ParticleCloud<dim> &cloud)
  {
    double worst = 0;
    for (unsigned int i = 0; i < cloud.n_particles(); ++i)
      {
        Tensor<1, dim> s;
        for (unsigned int q = cloud.face_start[i]; q < cloud.face_start[i + 1];
             ++q)
          s += cloud.face_weighted_normal[q];
        worst = std::max(worst,
                         s.norm() /
                           std::pow(cloud.cell_measure[i], (dim - 1.) / dim));
      }
    return worst;
  }

  /** The structural checks every cloud must pass. */
  template <int dim>
  void
  expect_valid(const ParticleCloud<dim> &cloud)
  {
    const unsigned int n = cloud.n_particles();
    ASSERT_GT(n, 0u);
    ASSERT_EQ(cloud.cell_measure.size(), n);
    ASSERT_EQ(cloud.spacing.size(), n);
    ASSERT_EQ(cloud.material_id.size(), n);
    ASSERT_EQ(cloud.face_start.size(), n + 1);
    ASSERT_EQ(cloud.face_point.size(), cloud.face_start.back());
    ASSERT_EQ(cloud.face_weighted_normal.size(), cloud.face_start.back());
    ASSERT_EQ(cloud.face_boundary_id.size(), cloud.face_start.back());
    for (unsigned int i = 0; i < n; ++i)
      {
        EXPECT_GT(cloud.cell_measure[i], 0);
        EXPECT_NEAR(cloud.spacing[i],
                    std::pow(cloud.cell_measure[i], 1. / dim),
                    1e-14 * cloud.spacing[i]);
      }
    // Faces are closed surfaces: sum n w = 0 per cell (round-off of
    // O(1e-16) times the face area).
    EXPECT_LT(closure_error(cloud), 1e-13);

    // Shared faces cancel: interior face points come in pairs with
    // identical points and opposite normals, so their sum vanishes up to
    // the round-off of adding O(n) terms.
    Tensor<1, dim> interior;
    double         interior_area = 0;
    unsigned int   n_interior    = 0;
    for (unsigned int q = 0; q < cloud.face_point.size(); ++q)
      if (cloud.face_boundary_id[q] == interior_face)
        {
          interior += cloud.face_weighted_normal[q];
          interior_area += cloud.face_weighted_normal[q].norm();
          ++n_interior;
        }
    EXPECT_EQ(n_interior % 2, 0u);
    EXPECT_LE(interior.norm(), 1e-14 * interior_area);
  }

  /** Measure of the boundary faces with each boundary id. */
  template <int dim>
  std::map<unsigned int, double>
  boundary_measure(const ParticleCloud<dim> &cloud)
  {
    std::map<unsigned int, double> area;
    for (unsigned int q = 0; q < cloud.face_point.size(); ++q)
      if (cloud.face_boundary_id[q] != interior_face)
        area[cloud.face_boundary_id[q]] += cloud.face_weighted_normal[q].norm();
    return area;
  }

  template <int dim>
  Point<dim>
  volume_centroid(const ParticleCloud<dim> &cloud)
  {
    Point<dim> c;
    for (unsigned int i = 0; i < cloud.n_particles(); ++i)
      c += cloud.cell_measure[i] * cloud.position[i];
    return c / total_measure(cloud);
  }

  /** Runs @p f, which must throw std::runtime_error; returns the message. */
  template <typename F>
  std::string
  error_of(F &&f)
  {
    try
      {
        f();
      }
    catch (const std::runtime_error &e)
      {
        return e.what();
      }
    ADD_FAILURE() << "no std::runtime_error thrown";
    return "";
  }
} // namespace



TEST(MeshParticles, StructuredHexMshV4)
{
  const std::string file = data("box_hex.msh");
  // Boxes have parallelogram faces: the invariant holds with 1 point and
  // with 2x2, and both give the same volumes.
  for (const unsigned int n : {1u, 2u})
    {
      const ParticleCloud<3> cloud =
        particles_from_mesh<3>(file, with_points(n));
      SCOPED_TRACE(cloud.description);
      expect_valid(cloud);
      EXPECT_EQ(cloud.n_particles(), 24u);
      EXPECT_EQ(cloud.face_point.size(), 24u * 6 * n * n);
      // Domain [0,1] x [0,1] x [0,0.4]. Tolerances: round-off of sums of
      // O(100) terms of O(1).
      EXPECT_NEAR(total_measure(cloud), 0.4, 1e-12 * 0.4);
      EXPECT_LT(invariant_error(cloud), 1e-12);
      const Point<3> c = volume_centroid(cloud);
      EXPECT_LT((c - Point<3>(0.5, 0.5, 0.2)).norm(), 1e-12);

      double volume_3 = 0, volume_4 = 0;
      for (unsigned int i = 0; i < cloud.n_particles(); ++i)
        {
          EXPECT_EQ(cloud.material_id[i], cloud.position[i][0] < 0.5 ? 3u : 4u);
          (cloud.material_id[i] == 3 ? volume_3 : volume_4) +=
            cloud.cell_measure[i];
        }
      EXPECT_NEAR(volume_3, 0.2, 1e-13);
      EXPECT_NEAR(volume_4, 0.2, 1e-13);

      // Physical surfaces 1 (x = 0), 2 (x = 1), 5 (z = 0); the rest 0. The
      // internal surface x = 0.5 is not a boundary.
      const auto area = boundary_measure(cloud);
      ASSERT_EQ(area.size(), 4u);
      EXPECT_NEAR(area.at(1), 0.4, 1e-14);
      EXPECT_NEAR(area.at(2), 0.4, 1e-14);
      EXPECT_NEAR(area.at(5), 1.0, 1e-14);
      EXPECT_NEAR(area.at(0), 2 * 0.4 + 1.0, 1e-14);
      for (unsigned int q = 0; q < cloud.face_point.size(); ++q)
        {
          const Point<3>     &x  = cloud.face_point[q];
          const Tensor<1, 3> &nw = cloud.face_weighted_normal[q];
          switch (cloud.face_boundary_id[q])
            {
              case 1:
                EXPECT_NEAR(x[0], 0, 1e-15);
                EXPECT_LT(nw[0], 0);
                break;
              case 2:
                EXPECT_NEAR(x[0], 1, 1e-15);
                EXPECT_GT(nw[0], 0);
                break;
              case 5:
                EXPECT_NEAR(x[2], 0, 1e-15);
                EXPECT_LT(nw[2], 0);
                break;
              case 0:
                EXPECT_TRUE(std::abs(x[1]) < 1e-15 ||
                            std::abs(x[1] - 1) < 1e-15 ||
                            std::abs(x[2] - 0.4) < 1e-15);
                break;
              default:
                break;
            }
        }
    }
}

TEST(MeshParticles, QuadMshV2)
{
  // General quadrilaterals of the trapezoid (1,0), (3,0), (3,1.5), (1,1).
  // In 2D the faces are straight edges, so 1 point per edge is exact.
  const std::string file = data("trapezoid_quad.msh");
  for (const unsigned int n : {1u, 2u})
    {
      const ParticleCloud<2> cloud =
        particles_from_mesh<2>(file, with_points(n));
      SCOPED_TRACE(cloud.description);
      expect_valid(cloud);
      EXPECT_EQ(cloud.n_particles(), 12u);
      EXPECT_NEAR(total_measure(cloud), 2.5, 1e-12 * 2.5);
      EXPECT_LT(invariant_error(cloud), 1e-12);
      for (const unsigned int m : cloud.material_id)
        EXPECT_EQ(m, 5u);

      // Centroid of the trapezoid, from the shoelace formula.
      const std::vector<Point<2>> p = {Point<2>(1, 0),
                                       Point<2>(3, 0),
                                       Point<2>(3, 1.5),
                                       Point<2>(1, 1)};
      double                      a = 0;
      Point<2>                    c;
      for (unsigned int k = 0; k < 4; ++k)
        {
          const Point<2> &u = p[k], &v = p[(k + 1) % 4];
          const double    w = u[0] * v[1] - v[0] * u[1];
          a += w / 2;
          c += (w / 6) * (u + Tensor<1, 2>(v));
        }
      EXPECT_NEAR(a, 2.5, 1e-15);
      EXPECT_LT((volume_centroid(cloud) - c / a).norm(), 1e-12);

      const auto area = boundary_measure(cloud);
      ASSERT_EQ(area.size(), 4u);
      EXPECT_NEAR(area.at(1), 2, 1e-14);
      EXPECT_NEAR(area.at(2), 1.5, 1e-14);
      EXPECT_NEAR(area.at(3), std::sqrt(4.25), 1e-14);
      EXPECT_NEAR(area.at(0), 1, 1e-14);
    }
}

TEST(MeshParticles, PlanarMeshOffTheXYPlane)
{
  // Two unit squares in the plane z = 0.3 are fine; lifting one node out
  // of that plane is refused.
  const auto write = [](const std::string &file, const double z5) {
    std::ofstream out(file);
    out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n6\n"
        << "1 0 0 0.3\n2 1 0 0.3\n3 2 0 0.3\n4 0 1 0.3\n5 1 1 " << z5
        << "\n6 2 1 0.3\n$EndNodes\n$Elements\n2\n"
        << "1 3 2 1 1 1 2 5 4\n2 3 2 1 1 2 3 6 5\n$EndElements\n";
  };
  const std::string file = testing::TempDir() + "spall_lifted_quads.msh";
  write(file, 0.3);
  const ParticleCloud<2> cloud = particles_from_mesh<2>(file);
  expect_valid(cloud);
  EXPECT_EQ(cloud.n_particles(), 2u);
  EXPECT_NEAR(total_measure(cloud), 2, 1e-15);

  write(file, 0.4);
  const std::string m = error_of([&] { particles_from_mesh<2>(file); });
  EXPECT_NE(m.find("plane"), std::string::npos) << m;
  std::remove(file.c_str());
}

TEST(MeshParticles, DistortedHexNeedsTwoPointsPerDirection)
{
  const std::string      file = data("twisted_hex.msh");
  const ParticleCloud<3> two  = particles_from_mesh<3>(file, with_points(2));
  SCOPED_TRACE(two.description);
  expect_valid(two);
  EXPECT_EQ(two.n_particles(), 27u);
  EXPECT_LT(invariant_error(two), 1e-12);

  // With one point the invariant fails on these non-planar faces (this is
  // what MeshParticleOptions documents); the error is of the order of the
  // faces' warping, far above round-off.
  const ParticleCloud<3> one = particles_from_mesh<3>(file, with_points(1));
  expect_valid(one);
  EXPECT_GT(invariant_error(one), 1e-6);

  // 2x2 points give the exact volume of each trilinear cell: compare with
  // deal.II, which reads the same mesh through its own gmsh reader (and
  // calls gmsh::finalize() when done: the next call must still work).
  dealii::Triangulation<3> tria;
  dealii::GridIn<3>        grid_in(tria);
  grid_in.read_msh(file);
  double exact = 0;
  for (const auto &cell : tria.active_cell_iterators())
    exact += cell->measure();
  EXPECT_NEAR(total_measure(two), exact, 1e-12 * exact);

  const ParticleCloud<3> again = particles_from_mesh<3>(file, with_points(2));
  EXPECT_EQ(again.n_particles(), two.n_particles());
  EXPECT_EQ(again.cell_measure, two.cell_measure);

  const auto area = boundary_measure(two);
  EXPECT_EQ(area.count(1), 1u);
  EXPECT_EQ(area.count(2), 1u);
  EXPECT_EQ(area.count(0), 1u);
  for (const unsigned int m : two.material_id)
    EXPECT_EQ(m, 1u);
}

TEST(MeshParticles, TetGeoWithTwoMeshSizes)
{
  const std::string         file = data("box_tet.geo");
  std::vector<unsigned int> counts;
  for (const double h : {0.25, 0.125})
    {
      // Triangular faces are flat: 1 point per face is exact.
      const ParticleCloud<3> cloud =
        particles_from_mesh<3>(file, with_points(1, h));
      SCOPED_TRACE(cloud.description);
      expect_valid(cloud);
      counts.push_back(cloud.n_particles());
      EXPECT_NEAR(total_measure(cloud), 0.25, 1e-12 * 0.25);
      EXPECT_LT(invariant_error(cloud), 1e-12);
      for (const unsigned int m : cloud.material_id)
        EXPECT_EQ(m, 2u);
      const auto area = boundary_measure(cloud);
      ASSERT_EQ(area.size(), 3u);
      EXPECT_NEAR(area.at(7), 0.25, 1e-14);
      EXPECT_NEAR(area.at(8), 0.25, 1e-14);
      EXPECT_NEAR(area.at(0), 4 * 0.5, 1e-13);
      for (const double s : cloud.spacing)
        EXPECT_LT(s, h);
    }
  // Halving h gives several times more tetrahedra.
  EXPECT_GT(counts[1], 4 * counts[0]);

  // mesh_size <= 0: the file's default h = 0.25 (and no leftover of the
  // previous call's h).
  const ParticleCloud<3> default_size =
    particles_from_mesh<3>(file, with_points(2));
  EXPECT_EQ(default_size.n_particles(), counts[0]);
  EXPECT_LT(invariant_error(default_size), 1e-12);
}

TEST(MeshParticles, HybridGeoWithAllCellTypes)
{
  // Hexahedra, tetrahedra, pyramids and prisms in one conforming mesh of
  // [0,2] x [0,1] x [0,1.5]. All faces are flat, and the quadrilateral
  // ones are parallelograms (or belong to extruded cells): 1 point is as
  // exact as 2.
  for (const unsigned int n : {1u, 2u})
    {
      const ParticleCloud<3> cloud =
        particles_from_mesh<3>(data("hybrid.msh"), with_points(n));
      SCOPED_TRACE(cloud.description);
      expect_valid(cloud);
      for (const char *kind : {"hexahedra", "tetrahedra", "pyramids", "prisms"})
        EXPECT_NE(cloud.description.find(kind), std::string::npos) << kind;
      EXPECT_NEAR(total_measure(cloud), 3, 1e-12 * 3);
      EXPECT_LT(invariant_error(cloud), 1e-12);
      EXPECT_LT((volume_centroid(cloud) - Point<3>(1, 0.5, 0.75)).norm(),
                1e-12);
      // Without physical groups every boundary face has id 0; their area
      // is that of the box, so no face inside was left unmatched.
      const auto area = boundary_measure(cloud);
      ASSERT_EQ(area.size(), 1u);
      EXPECT_NEAR(area.at(0), 2 * (2 * 1 + 2 * 1.5 + 1 * 1.5), 1e-12);
    }
}

TEST(MeshParticles, ClockwiseTriangleGeoIsReoriented)
{
  // gmsh orients all triangles of this .geo negatively; the reader flips
  // the whole surface. mesh_size acts through Mesh.MeshSizeMax here.
  const std::string         file = data("clockwise_tri.geo");
  std::vector<unsigned int> counts;
  for (const double h : {0.25, 0.1})
    {
      const ParticleCloud<2> cloud =
        particles_from_mesh<2>(file, with_points(1, h));
      SCOPED_TRACE(cloud.description);
      expect_valid(cloud);
      counts.push_back(cloud.n_particles());
      EXPECT_NEAR(total_measure(cloud), 1, 1e-12);
      EXPECT_LT(invariant_error(cloud), 1e-12);
      EXPECT_LT((volume_centroid(cloud) - Point<2>(0.5, 0.5)).norm(), 1e-12);
      const auto area = boundary_measure(cloud);
      ASSERT_EQ(area.size(), 2u);
      EXPECT_NEAR(area.at(4), 1, 1e-14);
      EXPECT_NEAR(area.at(0), 3, 1e-14);
    }
  EXPECT_GT(counts[1], 4 * counts[0]);
}

TEST(MeshParticles, ErrorsNameTheFileAndElement)
{
  const auto expect_contains = [](const std::string &message,
                                  const std::string &part) {
    EXPECT_NE(message.find(part), std::string::npos)
      << "'" << message << "' lacks '" << part << "'";
  };

  const std::string missing = data("no_such_mesh.msh");
  std::string       m = error_of([&] { particles_from_mesh<3>(missing); });
  expect_contains(m, missing);

  m = error_of([&] { particles_from_mesh<3>(data("inverted_hex.msh")); });
  expect_contains(m, "inverted_hex.msh");
  expect_contains(m, "element 8 ");
  expect_contains(m, "inverted");
  expect_contains(m, "(1.5, 0.5, 0.5)");

  m = error_of([&] { particles_from_mesh<3>(data("degenerate_tet.msh")); });
  expect_contains(m, "degenerate_tet.msh");
  expect_contains(m, "element 12 ");
  expect_contains(m, "degenerate");

  m = error_of([&] { particles_from_mesh<2>(data("folded_quad.msh")); });
  expect_contains(m, "element 22 ");
  expect_contains(m, "inverted");

  m = error_of([&] { particles_from_mesh<2>(data("quadratic_triangle.msh")); });
  expect_contains(m, "quadratic_triangle.msh");
  expect_contains(m, "Triangle 6");

  m = error_of([&] { particles_from_mesh<3>(data("trapezoid_quad.msh")); });
  expect_contains(m, "no elements of dimension 3");

  m = error_of([&] { particles_from_mesh<2>(data("box_hex.msh")); });
  expect_contains(m, "3-dimensional elements");

  m = error_of([&] {
    particles_from_mesh<2>(data("trapezoid_quad.msh"), with_points(3));
  });
  expect_contains(m, "face_quadrature_points");

  // Files gmsh cannot read: a clear error, and gmsh still works after
  // it. (A syntax error in the middle of a .geo leaves the rest of the
  // file in gmsh 4.8's lexer, which the reader has to drain.)
  const std::string garbage = testing::TempDir() + "spall_garbage.msh";
  const std::string bad_geo = testing::TempDir() + "spall_bad.geo";
  {
    std::ofstream out(garbage);
    out << "$MeshFormat\n9.9 0 8\n$EndMeshFormat\n";
    std::ofstream geo(bad_geo);
    geo << "Point(1) = {0, 0, 0};\nPoint(2 = {1, 0, 0};\n";
  }
  for (const std::string &file : {garbage, bad_geo})
    {
      m = error_of([&] { particles_from_mesh<3>(file); });
      expect_contains(m, file);
      std::remove(file.c_str());
      const ParticleCloud<3> after =
        particles_from_mesh<3>(data("box_tet.geo"), with_points(1, 0.25));
      expect_valid(after);
      EXPECT_NEAR(total_measure(after), 0.25, 1e-12);
    }
}

// A cylinder filled the way a lattice code fills it (Geometry/Cylinder/Cells
// = lattice; the peer benchmark's LAMMPS input, `lattice sc` in `region
// cylinder y 0 0 5e-3 -5e-3 0`, creates 26,397 atoms): the lattice points
// within the closed cylinder, a cube of the spacing around each.
TEST(MeshParticles, CylinderLattice)
{
  const double           h = 0.00025, R = 0.005, L = 0.005;
  const Point<3>         base(0, -0.005, 0);
  const ParticleCloud<3> cloud =
    particles_in_cylinder_lattice(base, 1, R, L, h, 1);
  SCOPED_TRACE(cloud.description);
  EXPECT_EQ(cloud.n_particles(), 26397u);
  expect_valid(cloud);
  EXPECT_LT(invariant_error(cloud), 1e-12);
  EXPECT_NEAR(total_measure(cloud),
              cloud.n_particles() * h * h * h,
              1e-12 * total_measure(cloud));
  // The particles are the lattice points themselves: multiples of h from
  // the base centre, inside the closed cylinder, 21 layers from base to top.
  std::set<long> layers;
  for (const Point<3> &x : cloud.position)
    {
      for (unsigned int d = 0; d < 3; ++d)
        {
          const double k = (x[d] - base[d]) / h;
          EXPECT_NEAR(k, std::round(k), 1e-9);
        }
      EXPECT_LE(x[0] * x[0] + x[2] * x[2], R * R * (1 + 1e-9));
      layers.insert(std::lround((x[1] - base[1]) / h));
    }
  EXPECT_EQ(layers.size(), 21u);
  EXPECT_EQ(*layers.begin(), 0);
  EXPECT_EQ(*layers.rbegin(), 20);
  // Ids: 1 on the base and 2 on the top (half a spacing beyond the end
  // layers), 0 on the staircase around; the base and top are the lattice's
  // disk of 1,257 cells (26,397 / 21).
  const auto area = boundary_measure(cloud);
  ASSERT_EQ(area.size(), 3u);
  EXPECT_NEAR(area.at(1), 1257 * h * h, 1e-12);
  EXPECT_NEAR(area.at(2), 1257 * h * h, 1e-12);
  for (unsigned int q = 0; q < cloud.face_point.size(); ++q)
    {
      const Tensor<1, 3> &nw = cloud.face_weighted_normal[q];
      const double        y  = cloud.face_point[q][1];
      switch (cloud.face_boundary_id[q])
        {
          case 1:
            EXPECT_NEAR(y, base[1] - h / 2, 1e-12);
            EXPECT_LT(nw[1], 0);
            break;
          case 2:
            EXPECT_NEAR(y, base[1] + L + h / 2, 1e-12);
            EXPECT_GT(nw[1], 0);
            break;
          case 0:
            EXPECT_EQ(nw[1], 0);
            break;
          default:
            break;
        }
    }
  // Too small a radius leaves only the axis.
  EXPECT_THROW(particles_in_cylinder_lattice(base, 1, 0.5 * h, L, h, 1),
               std::invalid_argument);
}



TEST(MeshParticles, Cylinder)
{
  const double   R = 0.1, L = 0.25, h = R / 8;
  const Point<3> base(1, 2, 3);
  for (const unsigned int axis : {2u, 0u})
    {
      const ParticleCloud<3> cloud =
        particles_in_cylinder(base, axis, R, L, h, 2);
      SCOPED_TRACE(cloud.description);
      expect_valid(cloud);
      EXPECT_NE(cloud.description.find(std::to_string(cloud.n_particles()) +
                                       " particles"),
                std::string::npos);

      // The lateral surface is a polygon inscribed in the circle: a little
      // less volume than pi R^2 L (about (h/R)^2/6 = 0.26 %).
      const double exact    = M_PI * R * R * L;
      const double relative = (total_measure(cloud) - exact) / exact;
      EXPECT_LT(std::abs(relative), 0.02);
      EXPECT_LT(relative, 0);
      EXPECT_LT(invariant_error(cloud), 1e-12);
      // About pi R^2 L / h^3 cells.
      EXPECT_GT(cloud.n_particles(), 0.5 * exact / (h * h * h));
      EXPECT_LT(cloud.n_particles(), 2.0 * exact / (h * h * h));
      for (const unsigned int m : cloud.material_id)
        EXPECT_EQ(m, 0u);

      const auto axial = [&](const Point<3> &x) {
        return x[axis] - base[axis];
      };
      const auto radial = [&](const Point<3> &x) {
        Tensor<1, 3> r = x - base;
        r[axis]        = 0;
        return r.norm();
      };
      // The domain is symmetric: its centroid is on the axis at L/2.
      Point<3> centre = base;
      centre[axis] += L / 2;
      EXPECT_LT((volume_centroid(cloud) - centre).norm(), 1e-9 * R);
      for (const Point<3> &x : cloud.position)
        {
          EXPECT_GT(axial(x), 0);
          EXPECT_LT(axial(x), L);
          EXPECT_LT(radial(x), R);
        }

      const auto area = boundary_measure(cloud);
      ASSERT_EQ(area.size(), 3u);
      EXPECT_NEAR(area.at(1), M_PI * R * R, 0.02 * M_PI * R * R);
      EXPECT_NEAR(area.at(2), M_PI * R * R, 0.02 * M_PI * R * R);
      EXPECT_NEAR(area.at(0), 2 * M_PI * R * L, 0.02 * 2 * M_PI * R * L);
      for (unsigned int q = 0; q < cloud.face_point.size(); ++q)
        {
          const Point<3>     &x  = cloud.face_point[q];
          const Tensor<1, 3> &nw = cloud.face_weighted_normal[q];
          switch (cloud.face_boundary_id[q])
            {
              case 1:
                EXPECT_NEAR(axial(x), 0, 1e-14);
                EXPECT_LT(nw[axis], 0);
                break;
              case 2:
                EXPECT_NEAR(axial(x), L, 1e-14);
                EXPECT_GT(nw[axis], 0);
                break;
              case 0:
                // Gauss points of chords: inside the circle by at most the
                // sagitta h^2 / (8 R).
                EXPECT_LE(radial(x), R * (1 + 1e-12));
                EXPECT_GE(radial(x), R - h * h / (8 * R));
                EXPECT_NEAR(nw[axis], 0, 1e-14 * nw.norm());
                break;
              default:
                break;
            }
        }
    }

  // One point per face is enough for extruded cells: the faces are planar
  // (exact volumes), the sides are parallelograms, and the errors of the
  // one-point rule on the congruent top and bottom quadrilaterals cancel.
  const ParticleCloud<3> one = particles_in_cylinder(base, 1, R, L, h, 1);
  const ParticleCloud<3> two = particles_in_cylinder(base, 1, R, L, h, 2);
  ASSERT_EQ(one.n_particles(), two.n_particles());
  EXPECT_NEAR(total_measure(one),
              total_measure(two),
              1e-12 * total_measure(two));
  EXPECT_LT(invariant_error(one), 1e-12);
  expect_valid(one);
}
