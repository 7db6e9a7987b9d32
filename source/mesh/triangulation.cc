#include <deal.II/base/exceptions.h>
#include <deal.II/base/geometry_info.h>
#include <deal.II/base/point.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/grid/tria_iterator.h>

#include <spall/base/config.h>
#include <spall/mesh/face_key.h>
#include <spall/mesh/triangulation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace Spall
{
  namespace Mesh
  {
    namespace
    {
      /**
       * deal.II's vertex k of a quadrilateral or hexahedron is gmsh's vertex
       * lexicographic[k]: gmsh numbers each quadrilateral layer
       * counter-clockwise, deal.II lexicographically (x fastest, then y,
       * then z).
       */
      constexpr std::array<unsigned int, 8> lexicographic = {
        {0, 1, 3, 2, 4, 5, 7, 6}};

      /**
       * Tolerances of the checks after creation. A cell's measure from
       * deal.II and from GmshMesh::cell_measure() are two exact formulas of
       * the same (bi-, tri-)linear cell that differ by round-off, O(1e-15)
       * relative when both are evaluated in the cell's own frame (see
       * local_measure()); any mix-up of vertices changes the measure by far
       * more than 1e-10 (or makes it negative). The sums add the same n
       * terms in the same order, so they agree to round-off of O(1e-16 n),
       * below 1e-12 for any mesh deal.II can hold.
       */
      constexpr double cell_tolerance  = 1e-10;
      constexpr double total_tolerance = 1e-12;

      /**
       * The measure of @p cell by deal.II's formula
       * (GridTools::cell_measure(), what cell->measure() evaluates),
       * applied to the cell's vertices relative to its vertex 0. The
       * formula is a polynomial of degree dim in the vertex coordinates;
       * in absolute coordinates its terms are O(|x|^dim) and cancel to the
       * O(h^dim) of the cell, so its relative round-off grows as
       * eps (|x| / h)^dim: 1.1e-10 for a 1.7 mm cell of
       * meshes/plate-with-hole.geo meshed at 5 mm, 0.27 m from the origin,
       * which the check refused, and 3e-8 for a 2 mm cell 3 m away.
       * Relative to a vertex of the cell every term is O(h^dim) and the
       * round-off is O(eps), as cell_tolerance assumes, wherever the mesh
       * lies.
       */
      template <int dim>
      double
      local_measure(
        const typename dealii::Triangulation<dim, dim>::cell_iterator &cell)
      {
        constexpr unsigned int n = dealii::GeometryInfo<dim>::vertices_per_cell;
        std::vector<dealii::Point<dim>> x(n);
        std::array<unsigned int, n>     indices;
        for (unsigned int k = 0; k < n; ++k)
          {
            x[k]       = dealii::Point<dim>(cell->vertex(k) - cell->vertex(0));
            indices[k] = k;
          }
        return dealii::GridTools::cell_measure<dim>(
          x, dealii::ArrayView<const unsigned int>(indices.data(), n));
      }
    } // namespace



    template <int dim>
    void
    create_triangulation(const GmshMesh                  &mesh,
                         dealii::Triangulation<dim, dim> &tria)
    {
      const std::string where = "create_triangulation<" + std::to_string(dim) +
                                ">('" + mesh.source + "')";
      if (tria.n_levels() > 0)
        throw std::runtime_error(where + ": the triangulation is not empty");
      if (mesh.dim != dim)
        throw std::runtime_error(
          where + ": the mesh is " + std::to_string(mesh.dim) +
          "-dimensional, not " + std::to_string(dim) + "-dimensional");

      const int          wanted_type = dim == 2 ? 3 : 5;
      const unsigned int n_vertices  = dim == 2 ? 4 : 8;
      unsigned int       n_wrong = 0, first_wrong = 0;
      for (unsigned int c = 0; c < mesh.n_cells(); ++c)
        if (mesh.cell_type[c] != wanted_type && n_wrong++ == 0)
          first_wrong = c;
      if (n_wrong > 0)
        {
          const int          type = mesh.cell_type[first_wrong];
          std::ostringstream message;
          message << where << ": " << mesh.cell_description(first_wrong)
                  << " is a " << gmsh_cell_type(type).name
                  << " (gmsh element type " << type << ")";
          if (n_wrong > 1)
            message << ", as are " << n_wrong - 1 << " more of the "
                    << mesh.n_cells() << " cells";
          message << "; the FE far field needs a mesh of "
                  << gmsh_cell_type(wanted_type).plural
                  << " only: use Recombine / Transfinite in the .geo "
                  << (dim == 2 ? "(Transfinite Surface and Recombine Surface)"
                               : "(Transfinite Volume, or an Extrude of "
                                 "recombined quadrilaterals with Layers and "
                                 "Recombine)");
          throw std::runtime_error(message.str());
        }

      // Vertices: the nodes of the cells, in the order of first use.
      constexpr unsigned int    none = std::numeric_limits<unsigned int>::max();
      std::vector<unsigned int> vertex_of_node(mesh.nodes.size(), none);
      std::vector<dealii::Point<dim>>    vertices;
      std::vector<dealii::CellData<dim>> cells(mesh.n_cells());
      for (unsigned int c = 0; c < mesh.n_cells(); ++c)
        {
          const unsigned int *nodes = &mesh.cell_nodes[mesh.cell_node_start[c]];
          for (unsigned int k = 0; k < n_vertices; ++k)
            {
              const unsigned int node = nodes[lexicographic[k]];
              if (vertex_of_node[node] == none)
                {
                  vertex_of_node[node] = vertices.size();
                  dealii::Point<dim> x;
                  for (int d = 0; d < dim; ++d)
                    x[d] = mesh.nodes[node][d];
                  vertices.push_back(x);
                }
              cells[c].vertices[k] = vertex_of_node[node];
            }
          cells[c].material_id = mesh.material_id[c];
        }

      // The boundary faces of the cells are those that only one cell has.
      const auto          &faces = gmsh_cell_type(wanted_type).faces;
      std::vector<FaceKey> all_faces;
      all_faces.reserve(mesh.n_cells() * faces.size());
      for (unsigned int c = 0; c < mesh.n_cells(); ++c)
        for (const auto &local : faces)
          {
            std::array<unsigned int, 4> nodes;
            for (unsigned int k = 0; k < local.size(); ++k)
              nodes[k] = mesh.cell_nodes[mesh.cell_node_start[c] + local[k]];
            all_faces.push_back(make_key(nodes.data(), local.size()));
          }
      std::sort(all_faces.begin(), all_faces.end());
      std::vector<FaceKey> boundary_faces;
      for (std::size_t i = 0; i < all_faces.size();)
        {
          std::size_t j = i + 1;
          while (j < all_faces.size() && all_faces[j] == all_faces[i])
            ++j;
          if (j - i == 1)
            boundary_faces.push_back(all_faces[i]);
          i = j;
        }
      std::vector<FaceKey>().swap(all_faces);

      // Boundary ids of the tagged boundary faces; the others keep deal.II's
      // default, 0. expected: the number of boundary faces per id.
      dealii::SubCellData                                subcell_data;
      std::map<dealii::types::boundary_id, unsigned int> expected;
      const unsigned int face_vertices = dim == 2 ? 2 : 4;
      unsigned int       n_tagged      = 0;
      for (unsigned int f = 0; f < mesh.n_faces(); ++f)
        {
          const unsigned int n =
            mesh.face_node_start[f + 1] - mesh.face_node_start[f];
          const unsigned int *nodes = &mesh.face_nodes[mesh.face_node_start[f]];
          if (n != face_vertices || !std::binary_search(boundary_faces.begin(),
                                                        boundary_faces.end(),
                                                        make_key(nodes, n)))
            continue; // inside the body, or no face of these cells
          dealii::CellData<dim - 1> face;
          for (unsigned int k = 0; k < n; ++k)
            face.vertices[k] = vertex_of_node[nodes[lexicographic[k]]];
          face.boundary_id = mesh.boundary_id[f];
          ++expected[face.boundary_id];
          ++n_tagged;
          if constexpr (dim == 2)
            subcell_data.boundary_lines.push_back(face);
          else
            subcell_data.boundary_quads.push_back(face);
        }
      if (boundary_faces.size() > n_tagged)
        expected[0] += boundary_faces.size() - n_tagged;

      try
        {
          dealii::GridTools::consistently_order_cells(cells);
        }
      catch (const dealii::ExceptionBase &e)
        {
          throw std::runtime_error(
            where + ": deal.II cannot orient the cells consistently: " +
            e.get_exc_name() + " " + e.what());
        }
      try
        {
          tria.create_triangulation(vertices, cells, subcell_data);
        }
      catch (const dealii::ExceptionBase &e)
        {
          throw std::runtime_error(where + ": deal.II: " + e.what());
        }

      // Level 0 holds every coarse cell, also in a distributed
      // triangulation, and keeps the order of the cells given to it.
      double                                             total = 0, exact = 0;
      std::map<dealii::types::boundary_id, unsigned int> found;
      for (const auto &cell : tria.cell_iterators_on_level(0))
        {
          const unsigned int c            = cell->index();
          const double       measure      = local_measure<dim>(cell);
          const double       mesh_measure = mesh.cell_measure(c);
          if (!(measure > 0) || !(std::abs(measure - mesh_measure) <=
                                  cell_tolerance * mesh_measure))
            {
              std::ostringstream message;
              message.precision(16);
              message << where << ": " << mesh.cell_description(c)
                      << " has the measure " << measure
                      << " in the triangulation but " << mesh_measure
                      << " in the mesh";
              throw std::runtime_error(message.str());
            }
          total += measure;
          exact += mesh_measure;
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              ++found[cell->face(f)->boundary_id()];
        }
      if (!(std::abs(total - exact) <= total_tolerance * exact))
        {
          std::ostringstream message;
          message.precision(16);
          message << where << ": the cells of the triangulation measure "
                  << total << ", those of the mesh " << exact;
          throw std::runtime_error(message.str());
        }
      if (found != expected)
        {
          std::ostringstream message;
          message << where << ": boundary faces per id differ from the mesh:";
          for (const auto &[id, n] : expected)
            message << " id " << id << ": " << n << " in the mesh, "
                    << (found.count(id) ? found.at(id) : 0)
                    << " in the triangulation;";
          throw std::runtime_error(message.str());
        }
    }



    template <int dim>
    void
    create_triangulation(const std::string               &filename,
                         const double                     mesh_size,
                         dealii::Triangulation<dim, dim> &tria)
    {
      create_triangulation(read_gmsh_mesh<dim>(filename, mesh_size), tria);
    }



    template <int dim>
    void
    create_triangulation(const std::string               &filename,
                         const double                     mesh_size,
                         const GeoParameters             &parameters,
                         dealii::Triangulation<dim, dim> &tria)
    {
      create_triangulation(read_gmsh_mesh<dim>(filename, mesh_size, parameters),
                           tria);
    }



#define SPALL_INSTANTIATE_TRIANGULATION(dim)                                  \
  template void create_triangulation<dim>(const GmshMesh &,                   \
                                          dealii::Triangulation<dim, dim> &); \
  template void create_triangulation<dim>(const std::string &,                \
                                          double,                             \
                                          dealii::Triangulation<dim, dim> &); \
  template void create_triangulation<dim>(const std::string &,                \
                                          double,                             \
                                          const GeoParameters &,              \
                                          dealii::Triangulation<dim, dim> &);
    SPALL_INSTANTIATE(SPALL_INSTANTIATE_TRIANGULATION)
#undef SPALL_INSTANTIATE_TRIANGULATION
  } // namespace Mesh
} // namespace Spall
