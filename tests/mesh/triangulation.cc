// gmsh meshes read into GmshMesh and into deal.II triangulations: cell
// counts, positive measures, exact volumes, material and boundary ids from
// physical groups, .geo files meshed at two sizes, the errors for invalid
// cells and for cells the FE far field cannot use, every mesh of meshes/ at
// its default and a coarser size, and the ONELAB parameters of the slabs. Test
// meshes are in tests/mesh/data (their .geo files say how the .msh files were
// made; the hand-written .msh files say what is wrong in them).
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <spall/mesh/gmsh_mesh.h>
#include <spall/mesh/triangulation.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using namespace Spall::Mesh;
using dealii::Point;
using dealii::Triangulation;

namespace
{
  std::string
  source_dir()
  {
    const char *env = std::getenv("SPALL_SOURCE_DIR");
    return env != nullptr ? std::string(env) : std::string(SPALL_SOURCE_DIR);
  }

  std::string
  data(const std::string &name)
  {
    return source_dir() + "/tests/mesh/data/" + name;
  }

  std::string
  meshes(const std::string &name)
  {
    return source_dir() + "/meshes/" + name;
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

  void
  expect_contains(const std::string &message, const std::string &part)
  {
    EXPECT_NE(message.find(part), std::string::npos)
      << "'" << message << "' lacks '" << part << "'";
  }

  template <int dim>
  double
  total_measure(const Triangulation<dim> &tria)
  {
    double v = 0;
    for (const auto &cell : tria.active_cell_iterators())
      v += cell->measure();
    return v;
  }

  /** Measure of the cells with each material id. */
  template <int dim>
  std::map<unsigned int, double>
  material_measure(const Triangulation<dim> &tria)
  {
    std::map<unsigned int, double> v;
    for (const auto &cell : tria.active_cell_iterators())
      v[cell->material_id()] += cell->measure();
    return v;
  }

  /** Measure of the boundary faces with each boundary id. */
  template <int dim>
  std::map<unsigned int, double>
  boundary_measure(const Triangulation<dim> &tria)
  {
    std::map<unsigned int, double> area;
    for (const auto &cell : tria.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          area[cell->face(f)->boundary_id()] += cell->face(f)->measure();
    return area;
  }

  /** Every cell has a positive measure. */
  template <int dim>
  void
  expect_positive(const Triangulation<dim> &tria)
  {
    for (const auto &cell : tria.active_cell_iterators())
      EXPECT_GT(cell->measure(), 0) << "cell " << cell->index();
  }

  /**
   * @p actual has exactly the keys of @p expected, with values equal to
   * relative tolerance @p tolerance.
   */
  void
  expect_measures(const std::map<unsigned int, double> &actual,
                  const std::map<unsigned int, double> &expected,
                  const double                          tolerance)
  {
    ASSERT_EQ(actual.size(), expected.size());
    for (const auto &[id, value] : expected)
      {
        ASSERT_EQ(actual.count(id), 1u) << "id " << id;
        EXPECT_NEAR(actual.at(id), value, tolerance * value) << "id " << id;
      }
  }
} // namespace



TEST(Triangulation, HexMshV4AndV2)
{
  // The same sheared block written in both formats. Its cells are
  // parallelepipeds: the measures are exact up to round-off (sums of O(100)
  // terms of O(0.01)).
  const double side = std::sqrt(0.5 * 0.5 * (0.1 * 0.1 + 0.25 * 0.25));
  std::vector<std::vector<Point<3>>> vertices;
  for (const char *file : {"sheared_block_v4.msh", "sheared_block_v2.msh"})
    {
      SCOPED_TRACE(file);
      const GmshMesh mesh = read_gmsh_mesh<3>(data(file));
      EXPECT_EQ(mesh.dim, 3u);
      EXPECT_EQ(mesh.n_cells(), 45u);
      // Base 15, sides over x = 0 and x = 1 9 each, interface 9.
      EXPECT_EQ(mesh.n_faces(), 42u);
      EXPECT_EQ(mesh.mesh_size, 0);
      double mesh_volume = 0;
      for (unsigned int c = 0; c < mesh.n_cells(); ++c)
        {
          EXPECT_EQ(mesh.cell_type[c], 5);
          EXPECT_EQ(mesh.cell_node_start[c + 1] - mesh.cell_node_start[c], 8u);
          mesh_volume += mesh.cell_measure(c);
        }
      EXPECT_NEAR(mesh_volume, 0.125, 1e-12 * 0.125);

      Triangulation<3> tria;
      create_triangulation(mesh, tria);
      EXPECT_EQ(tria.n_active_cells(), 45u);
      expect_positive(tria);
      EXPECT_NEAR(total_measure(tria), 0.125, 1e-12 * 0.125);
      expect_measures(material_measure(tria),
                      {{3, 0.4 * 0.5 * 0.25}, {4, 0.6 * 0.5 * 0.25}},
                      1e-12);
      // Coarse cell c is gmsh cell c.
      for (const auto &cell : tria.active_cell_iterators())
        EXPECT_NEAR(cell->measure(), mesh.cell_measure(cell->index()), 1e-14);

      // The interface (physical surface 6) is inside: no boundary id 6.
      expect_measures(boundary_measure(tria),
                      {{1, side}, {2, side}, {5, 0.5}, {0, 2 * 0.25 + 0.5}},
                      1e-12);
      for (const auto &cell : tria.active_cell_iterators())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              const Point<3> x = cell->face(f)->center();
              switch (cell->face(f)->boundary_id())
                {
                  case 1:
                    EXPECT_NEAR(x[0], 0.4 * x[2], 1e-15);
                    break;
                  case 2:
                    EXPECT_NEAR(x[0], 1 + 0.4 * x[2], 1e-15);
                    break;
                  case 5:
                    EXPECT_NEAR(x[2], 0, 1e-15);
                    break;
                  default:
                    EXPECT_TRUE(std::abs(x[1]) < 1e-15 ||
                                std::abs(x[1] - 0.5) < 1e-15 ||
                                std::abs(x[2] - 0.25) < 1e-15)
                      << x;
                }
            }
      vertices.push_back(tria.get_vertices());
    }
  // Both formats give the same triangulation.
  EXPECT_EQ(vertices[0], vertices[1]);
}

TEST(Triangulation, ClockwiseQuadrilateralsMshV2AndGeo)
{
  // gmsh orients these quadrilaterals negatively; the reader reorders them,
  // and the triangulation has positive cells. Edges are straight, so the
  // measures are exact up to round-off.
  for (const char *file :
       {"trapezoid_clockwise_v2.msh", "trapezoid_clockwise.geo"})
    {
      SCOPED_TRACE(file);
      const GmshMesh mesh = read_gmsh_mesh<2>(data(file));
      const std::map<unsigned int, std::string> material_names = {{5, "slab"}};
      const std::map<unsigned int, std::string> boundary_names = {{1, "bottom"},
                                                                  {2, "right"},
                                                                  {3, "top"}};
      EXPECT_EQ(mesh.material_names, material_names);
      EXPECT_EQ(mesh.boundary_names, boundary_names);

      Triangulation<2> tria;
      create_triangulation(mesh, tria);
      EXPECT_EQ(tria.n_active_cells(), 12u);
      expect_positive(tria);
      EXPECT_NEAR(total_measure(tria), 2.5, 1e-12 * 2.5);
      expect_measures(material_measure(tria), {{5, 2.5}}, 1e-12);
      expect_measures(boundary_measure(tria),
                      {{1, 2}, {2, 1.5}, {3, std::sqrt(4.25)}, {0, 1}},
                      1e-12);
      for (const auto &cell : tria.active_cell_iterators())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              const Point<2> x = cell->face(f)->center();
              switch (cell->face(f)->boundary_id())
                {
                  case 0:
                    EXPECT_NEAR(x[0], 1, 1e-15);
                    break;
                  case 1:
                    EXPECT_NEAR(x[1], 0, 1e-15);
                    break;
                  case 2:
                    EXPECT_NEAR(x[0], 3, 1e-15);
                    break;
                  case 3:
                    EXPECT_NEAR(x[1], 1 + 0.25 * (x[0] - 1), 1e-15);
                    break;
                  default:
                    ADD_FAILURE()
                      << "boundary id " << cell->face(f)->boundary_id();
                }
            }
    }
}

TEST(Triangulation, GeoWithTwoMeshSizes)
{
  // Ceil(L / h) cells along each edge of [0, 0.3] x [0, 0.2] x [0, 0.1].
  const std::string                    file           = data("box_h.geo");
  const std::map<double, unsigned int> expected_cells = {{0.05, 6 * 4 * 2},
                                                         {0.04, 8 * 5 * 3}};
  std::map<double, unsigned int>       n_cells;
  for (const auto &[h, n] : expected_cells)
    {
      SCOPED_TRACE(h);
      const GmshMesh mesh = read_gmsh_mesh<3>(file, h);
      EXPECT_EQ(mesh.mesh_size, h);
      Triangulation<3> tria;
      create_triangulation(mesh, tria);
      n_cells[h] = tria.n_active_cells();
      EXPECT_EQ(tria.n_active_cells(), n);
      expect_positive(tria);
      EXPECT_NEAR(total_measure(tria), 0.006, 1e-12 * 0.006);
      expect_measures(boundary_measure(tria),
                      {{7, 0.02}, {0, 2 * (0.06 + 0.03 + 0.02) - 0.02}},
                      1e-12);
      // At most h: gmsh places the nodes of transfinite curves to about
      // 1e-11 relative, so a cell of exactly h may come out a little larger.
      for (const auto &cell : tria.active_cell_iterators())
        for (unsigned int d = 0; d < 3; ++d)
          EXPECT_LE(cell->extent_in_direction(d), h * (1 + 1e-9));
    }
  EXPECT_GT(n_cells[0.04], n_cells[0.05]);

  // mesh_size <= 0: the file's own h = 0.1 (no leftover of the calls
  // above), through the convenience overload.
  Triangulation<3> tria;
  create_triangulation(file, 0, tria);
  EXPECT_EQ(tria.n_active_cells(), 3u * 2 * 1);
  EXPECT_NEAR(total_measure(tria), 0.006, 1e-12 * 0.006);
}

namespace
{
  /**
   * A GmshMesh of n^dim quadrilaterals or hexahedra of size h with the
   * corner @p corner, every node moved by up to 0.1 h in each direction
   * (a fixed pattern), so that the cells are general (bi-, tri-)linear
   * cells, no parallelograms; no face is tagged.
   */
  template <int dim>
  GmshMesh
  jittered_block(const Point<3> &corner, const double h, const unsigned int n)
  {
    GmshMesh mesh;
    mesh.dim             = dim;
    mesh.source          = "jittered block";
    const unsigned int m = n + 1, n_z = dim == 3 ? m : 1;
    for (unsigned int k = 0; k < n_z; ++k)
      for (unsigned int j = 0; j < m; ++j)
        for (unsigned int i = 0; i < m; ++i)
          {
            const unsigned int node = i + m * (j + m * k);
            Point<3>           x    = corner;
            x[0] += h * (i + 0.1 * std::sin(1.3 * node + 0.2));
            x[1] += h * (j + 0.1 * std::sin(2.9 * node + 0.5));
            if (dim == 3)
              x[2] += h * (k + 0.1 * std::sin(4.1 * node + 0.7));
            mesh.nodes.push_back(x);
          }
    // gmsh's order: each layer counter-clockwise, the lower layer first.
    constexpr unsigned int corners[8][3] = {{0, 0, 0},
                                            {1, 0, 0},
                                            {1, 1, 0},
                                            {0, 1, 0},
                                            {0, 0, 1},
                                            {1, 0, 1},
                                            {1, 1, 1},
                                            {0, 1, 1}};
    const unsigned int     n_vertices    = dim == 3 ? 8 : 4;
    mesh.cell_node_start.push_back(0);
    for (unsigned int k = 0; k < (dim == 3 ? n : 1); ++k)
      for (unsigned int j = 0; j < n; ++j)
        for (unsigned int i = 0; i < n; ++i)
          {
            for (unsigned int v = 0; v < n_vertices; ++v)
              mesh.cell_nodes.push_back(
                i + corners[v][0] +
                m * (j + corners[v][1] + m * (k + corners[v][2])));
            mesh.cell_node_start.push_back(mesh.cell_nodes.size());
            mesh.cell_type.push_back(dim == 3 ? 5 : 3);
            mesh.cell_tag.push_back(mesh.cell_type.size());
            mesh.material_id.push_back(1);
          }
    mesh.face_node_start.push_back(0);
    return mesh;
  }

  /**
   * create_triangulation() takes the jittered block of cells of size @p h
   * at @p corner, and the cells' measures in the triangulation and in the
   * mesh are those of the same block at the origin.
   */
  template <int dim>
  void
  expect_block_accepted(const Point<3> &corner, const double h)
  {
    SCOPED_TRACE(std::to_string(dim) + "D block at (" +
                 std::to_string(corner[0]) + ", " + std::to_string(corner[1]) +
                 ", " + std::to_string(corner[2]) + ")");
    const unsigned int n     = 3;
    const GmshMesh     mesh  = jittered_block<dim>(corner, h, n);
    const GmshMesh     local = jittered_block<dim>(Point<3>(), h, n);
    Triangulation<dim> tria;
    EXPECT_NO_THROW(create_triangulation(mesh, tria));
    ASSERT_EQ(tria.n_active_cells(), std::pow(n, dim));
    for (unsigned int c = 0; c < mesh.n_cells(); ++c)
      {
        const double v = local.cell_measure(c);
        // The nodes at the corner differ from those at the origin by the
        // round-off of corner + h (...): O(eps |corner|) absolute, so
        // O(eps |corner| / h) relative in each edge.
        EXPECT_NEAR(mesh.cell_measure(c), v, 1e-11 * v) << "cell " << c;
      }
  }
} // namespace

TEST(Triangulation, MeasureCheckWhereverTheMeshLies)
{
  // deal.II's cell->measure() is a polynomial of degree dim in the absolute
  // coordinates and loses (|x| / h)^dim digits: 1e-10 relative for the
  // 1.7 mm cells of meshes/plate-with-hole.geo at 5 mm 0.27 m from the
  // origin, 3e-8 for 2 mm cells 3 m away, so the check refused valid
  // meshes. It must not depend on where the mesh lies.
  for (const Point<3> &corner :
       {Point<3>(), Point<3>(0.18, 0.19, 0.04), Point<3>(1.9, -2.2, 0.7)})
    {
      expect_block_accepted<3>(corner, 0.002);
      expect_block_accepted<2>(corner, 0.0005);
    }
  // The mesh the coupled block-with-hole reference of doc/coupling.md
  // needs: 4 x 60 x 33 cells in the plane, 10 layers.
  Triangulation<3> tria;
  EXPECT_NO_THROW(
    create_triangulation(meshes("plate-with-hole.geo"), 0.005, tria));
  EXPECT_EQ(tria.n_active_cells(), 4u * 60 * 33 * 10);
}

TEST(Triangulation, InvalidCellsAreRefused)
{
  Triangulation<3> tria;
  std::string      m =
    error_of([&] { create_triangulation(data("inverted_hex.msh"), 0, tria); });
  expect_contains(m, "inverted_hex.msh");
  expect_contains(m, "element 32 (hexahedron, centroid (1.5, 0.5, 0.5))");
  expect_contains(m, "inverted");
  EXPECT_EQ(tria.n_levels(), 0u);

  m = error_of(
    [&] { create_triangulation(data("degenerate_hex.msh"), 0, tria); });
  expect_contains(m, "degenerate_hex.msh");
  expect_contains(m, "element 42 (hexahedron, centroid (1.375, 0.5, 0.5))");
  expect_contains(m, "degenerate");
  EXPECT_EQ(tria.n_levels(), 0u);

  m = error_of([&] { read_gmsh_mesh<3>(data("no_such_mesh.msh")); });
  expect_contains(m, "no_such_mesh.msh");
}

TEST(Triangulation, OnlyQuadrilateralsAndHexahedra)
{
  {
    const GmshMesh mesh = read_gmsh_mesh<3>(data("box_tet.geo"), 0.25);
    ASSERT_GT(mesh.n_cells(), 1u);
    EXPECT_EQ(mesh.cell_type[0], 4);
    // The exact volume, from the tetrahedra.
    double volume = 0;
    for (unsigned int c = 0; c < mesh.n_cells(); ++c)
      volume += mesh.cell_measure(c);
    EXPECT_NEAR(volume, 0.25, 1e-12 * 0.25);

    Triangulation<3>  tria;
    const std::string m = error_of([&] { create_triangulation(mesh, tria); });
    expect_contains(m, "box_tet.geo");
    expect_contains(m,
                    "element " + std::to_string(mesh.cell_tag[0]) +
                      " (tetrahedron, centroid (");
    expect_contains(m,
                    "(gmsh element type 4), as are " +
                      std::to_string(mesh.n_cells() - 1) + " more");
    expect_contains(m, "the FE far field needs a mesh of hexahedra");
    expect_contains(m, "Recombine / Transfinite in the .geo");
    EXPECT_EQ(tria.n_levels(), 0u);
  }
  {
    Triangulation<2>  tria;
    const std::string m = error_of(
      [&] { create_triangulation(data("square_tri.geo"), 0.25, tria); });
    expect_contains(m, "square_tri.geo");
    expect_contains(m, " (triangle, centroid (");
    expect_contains(m, "(gmsh element type 2)");
    expect_contains(m, "the FE far field needs a mesh of quadrilaterals");
    expect_contains(m, "Recombine / Transfinite in the .geo");
  }

  // A mesh of the other dimension, and a triangulation that is not empty.
  const GmshMesh   block = read_gmsh_mesh<3>(data("sheared_block_v4.msh"));
  Triangulation<2> tria_2;
  expect_contains(error_of([&] { create_triangulation(block, tria_2); }),
                  "the mesh is 3-dimensional");
  Triangulation<3> tria_3;
  create_triangulation(block, tria_3);
  expect_contains(error_of([&] { create_triangulation(block, tria_3); }),
                  "not empty");
}

namespace
{
  /** What meshes/README.md says of one mesh at one h. */
  struct MeshFacts
  {
    std::string                         file;
    double                              h;
    unsigned int                        n_cells;
    double                              volume;
    std::map<unsigned int, double>      boundary_measure;
    std::map<unsigned int, std::string> boundary_names;
  };

  /** Reads @p facts.file at @p facts.h and checks it; returns the mesh. */
  template <int dim>
  GmshMesh
  check_mesh(const MeshFacts &facts, Triangulation<dim> &tria)
  {
    SCOPED_TRACE(facts.file + " at h = " + std::to_string(facts.h));
    const GmshMesh mesh = read_gmsh_mesh<dim>(meshes(facts.file), facts.h);
    const std::map<unsigned int, std::string> concrete = {{1, "concrete"}};
    EXPECT_EQ(mesh.material_names, concrete);
    EXPECT_EQ(mesh.boundary_names, facts.boundary_names);
    create_triangulation(mesh, tria);
    EXPECT_EQ(tria.n_active_cells(), facts.n_cells);
    expect_positive(tria);
    // Planar faces: exact measures, up to the round-off of O(1e4) terms.
    EXPECT_NEAR(total_measure(tria), facts.volume, 1e-12 * facts.volume);
    expect_measures(material_measure(tria), {{1, facts.volume}}, 1e-12);
    expect_measures(boundary_measure(tria), facts.boundary_measure, 1e-12);
    return mesh;
  }

  /**
   * The slab meshes are graded toward the impact point (the origin): its
   * cells are no larger than h in each direction, the largest cell is far
   * from it and larger by @p min_ratio.
   */
  template <int dim>
  void
  expect_graded(const Triangulation<dim> &tria,
                const double              h,
                const double              min_ratio)
  {
    auto impact = tria.begin_active(), largest = tria.begin_active();
    for (const auto &cell : tria.active_cell_iterators())
      {
        if (cell->center().norm() < impact->center().norm())
          impact = cell;
        if (cell->measure() > largest->measure())
          largest = cell;
      }
    // (1e-9: the round-off of gmsh's transfinite nodes, as above.)
    for (unsigned int d = 0; d < dim; ++d)
      EXPECT_LE(impact->extent_in_direction(d), h * (1 + 1e-9));
    EXPECT_GT(largest->measure(), min_ratio * impact->measure());
    EXPECT_GT(largest->center().norm(), 0.2);
  }
} // namespace

TEST(Meshes, HanchakSlab)
{
  const double                              W = 0.305, T = 0.178;
  const std::map<unsigned int, std::string> names_3d      = {{1, "front"},
                                                             {2, "back"},
                                                             {3, "lateral"}};
  std::map<unsigned int, std::string>       names_quarter = names_3d;
  names_quarter[4]                                        = "symmetry x=0";
  names_quarter[5]                                        = "symmetry y=0";
  std::map<unsigned int, std::string> names_axisymmetric  = names_3d;
  names_axisymmetric[4]                                   = "axis";

  // Cell counts as meshes/README.md lists them; default h = 0.01 (0 here:
  // the file's own) and the coarser 0.02.
  const std::map<double, std::array<unsigned int, 3>> counts = {
    {0, {{12288, 3072, 240}}}, {0.02, {{2240, 560, 84}}}};
  for (const auto &[h, n] : counts)
    {
      const double     h_used = h > 0 ? h : 0.01;
      Triangulation<3> full, quarter;
      Triangulation<2> axisymmetric;
      check_mesh({"hanchak-slab-3d.geo",
                  h,
                  n[0],
                  4 * W * W * T,
                  {{1, 4 * W * W}, {2, 4 * W * W}, {3, 8 * W * T}},
                  names_3d},
                 full);
      check_mesh(
        {"hanchak-slab-quarter.geo",
         h,
         n[1],
         W * W * T,
         {{1, W * W}, {2, W * W}, {3, 2 * W * T}, {4, W * T}, {5, W * T}},
         names_quarter},
        quarter);
      check_mesh({"hanchak-slab-axisymmetric.geo",
                  h,
                  n[2],
                  W * T,
                  {{1, W}, {2, W}, {3, T}, {4, T}},
                  names_axisymmetric},
                 axisymmetric);

      // The full slab is the quarter mirrored twice; the face y = 0 of the
      // quarter is the axisymmetric section, cell for cell.
      EXPECT_EQ(full.n_active_cells(), 4 * quarter.n_active_cells());
      std::multiset<double> symmetry_face, section;
      for (const auto &cell : quarter.active_cell_iterators())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 5)
            symmetry_face.insert(cell->face(f)->measure());
      for (const auto &cell : axisymmetric.active_cell_iterators())
        section.insert(cell->measure());
      ASSERT_EQ(symmetry_face.size(), section.size());
      // The layers of an extrusion and the points of a transfinite curve
      // with the same progression differ by about 1e-9 relative in gmsh;
      // a cell that is not the same one differs by far more.
      for (auto a = symmetry_face.begin(), b = section.begin();
           a != symmetry_face.end();
           ++a, ++b)
        EXPECT_NEAR(*a, *b, 1e-8 * *b);

      // Cells grow away from the impact point: the largest is 32 (3D) and
      // 8 (2D) times the cell at the impact point at h = 0.01, 13 and 3.5
      // at h = 0.02, where fewer cells grow less.
      expect_graded(full, h_used, 10);
      expect_graded(quarter, h_used, 10);
      expect_graded(axisymmetric, h_used, 3);
    }
}

// The ONELAB parameters of the slab meshes (Geometry/Mesh/Parameters): the
// names each file declares; T, R and the growth factors change the mesh as
// meshes/README.md says (qz = 1 and qr = 1: uniform cells, the counts
// L / h); a value the file refuses, a name it does not declare, "h" beside a
// mesh size and parameters for a .msh are errors; nothing carries over to
// the next read.
TEST(Meshes, HanchakSlabParameters)
{
  const std::vector<std::string> declared = {"R", "T", "a", "h", "qr", "qz"};
  for (const char *file : {"hanchak-slab-axisymmetric.geo",
                           "hanchak-slab-quarter.geo",
                           "hanchak-slab-3d.geo"})
    EXPECT_EQ(geo_parameter_names(meshes(file)), declared) << file;
  const std::string axisymmetric = meshes("hanchak-slab-axisymmetric.geo");

  // qz = 1: n_z = Ceil(T / h) = 18 uniform layers of T / 18 instead of 12
  // growing ones; with qr = 1 also n_r = Ceil((R - a) / h) = 23 cells of
  // (R - a) / 23 beyond the core's 8.
  const double R = 0.305, T = 0.178, a = 0.075, h = 0.01;
  {
    Triangulation<2> tria;
    create_triangulation(axisymmetric, h, {{"qz", 1}}, tria);
    EXPECT_EQ(tria.n_active_cells(), (8u + 12u) * 18u);
    for (const auto &cell : tria.active_cell_iterators())
      EXPECT_NEAR(cell->extent_in_direction(1), T / 18, 1e-9 * T);
  }
  {
    Triangulation<2> tria;
    create_triangulation(axisymmetric, h, {{"qr", 1}, {"qz", 1}}, tria);
    EXPECT_EQ(tria.n_active_cells(), (8u + 23u) * 18u);
    for (const auto &cell : tria.active_cell_iterators())
      EXPECT_NEAR(cell->extent_in_direction(0),
                  cell->center()[0] < a ? a / 8 : (R - a) / 23,
                  1e-9 * R);
  }

  // T and R: the measures follow (0.3 x 0.5 m section, 2 x 0.5 x 0.3 m^3 of
  // the quarter); the default read afterwards is the default mesh again.
  {
    const GmshMesh mesh =
      read_gmsh_mesh<2>(axisymmetric, 0, {{"T", 0.3}, {"R", 0.5}});
    const GeoParameters expected = {{"R", 0.5}, {"T", 0.3}};
    EXPECT_EQ(mesh.parameters, expected);
    Triangulation<2> tria;
    create_triangulation(mesh, tria);
    EXPECT_NEAR(total_measure(tria), 0.5 * 0.3, 1e-12);
    expect_measures(boundary_measure(tria),
                    {{1, 0.5}, {2, 0.5}, {3, 0.3}, {4, 0.3}},
                    1e-12);
  }
  {
    Triangulation<3> tria;
    create_triangulation(meshes("hanchak-slab-quarter.geo"),
                         0.02,
                         {{"T", 0.3}, {"R", 0.5}, {"qz", 1}},
                         tria);
    EXPECT_NEAR(total_measure(tria), 0.5 * 0.5 * 0.3, 1e-12);
  }
  {
    Triangulation<2> tria;
    create_triangulation(axisymmetric, 0, tria);
    EXPECT_EQ(tria.n_active_cells(), 240u);
    EXPECT_NEAR(total_measure(tria), R * T, 1e-12);
  }

  // The errors name the file and the parameter.
  std::string m = error_of([&] {
    read_gmsh_mesh<2>(axisymmetric, 0, {{"T", 0.3}, {"t", 1}});
  });
  expect_contains(m, "hanchak-slab-axisymmetric.geo");
  expect_contains(m, "declares no ONELAB parameter 'Parameters/t'");
  expect_contains(m, "the parameters it declares are: R, T, a, h, qr, qz");
  m = error_of([&] { read_gmsh_mesh<2>(axisymmetric, 0, {{"qz", 0.9}}); });
  expect_contains(m,
                  "the growth factors must be >= 1, got qr = 1.12, qz = 0.9");
  m = error_of([&] { geo_parameter_names(axisymmetric, {{"a", 0.4}}); });
  expect_contains(m, "the core radius a must lie in (0, R) = (0, 0.305) m");
  m = error_of([&] { read_gmsh_mesh<2>(axisymmetric, 0.01, {{"h", 0.02}}); });
  expect_contains(m, "the parameter 'h' is the mesh size");
  m = error_of([&] {
    read_gmsh_mesh<3>(data("sheared_block_v4.msh"), 0, {{"T", 1}});
  });
  expect_contains(m, "a mesh file has nothing to set");
  m = error_of([&] { geo_parameter_names(data("sheared_block_v4.msh")); });
  expect_contains(m, "not a .geo file");
  {
    Triangulation<2> tria;
    create_triangulation(axisymmetric, 0, tria);
    EXPECT_EQ(tria.n_active_cells(), 240u);
  }
}

TEST(Meshes, Bar)
{
  const double L = 0.4, B = 0.04;
  // Default h = 0.005 (0 here: the file's own) and the coarser 0.01.
  for (const auto &[h, n] :
       std::map<double, unsigned int>{{0, 80 * 8 * 8}, {0.01, 40 * 4 * 4}})
    {
      Triangulation<3> tria;
      check_mesh({"bar.geo",
                  h,
                  n,
                  L * B * B,
                  {{0, B * B},
                   {1, B * B},
                   {2, L * B},
                   {3, L * B},
                   {4, L * B},
                   {5, L * B}},
                  {{1, "x+"}, {2, "y-"}, {3, "y+"}, {4, "z-"}, {5, "z+"}}},
                 tria);
      // The ids of deal.II's colorized box: 2 d on the low side of
      // direction d, 2 d + 1 on the high side.
      for (const auto &cell : tria.active_cell_iterators())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              const unsigned int id = cell->face(f)->boundary_id();
              const unsigned int d  = id / 2;
              const double       x  = cell->face(f)->center()[d];
              EXPECT_NEAR(x, id % 2 == 0 ? 0 : (d == 0 ? L : B), 1e-15);
            }
    }
  for (const auto &[h, n] :
       std::map<double, unsigned int>{{0, 80 * 8}, {0.01, 40 * 4}})
    {
      Triangulation<2> tria;
      check_mesh({"bar-2d.geo",
                  h,
                  n,
                  L * B,
                  {{0, B}, {1, B}, {2, L}, {3, L}},
                  {{1, "x+"}, {2, "y-"}, {3, "y+"}}},
                 tria);
      for (const auto &cell : tria.active_cell_iterators())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              const unsigned int id = cell->face(f)->boundary_id();
              const unsigned int d  = id / 2;
              const double       x  = cell->face(f)->center()[d];
              EXPECT_NEAR(x, id % 2 == 0 ? 0 : (d == 0 ? L : B), 1e-15);
            }
    }
}
