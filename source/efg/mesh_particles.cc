#include <deal.II/base/tensor.h>

#include <spall/base/point_string.h>
#include <spall/efg/mesh_particles.h>
#include <spall/mesh/face_key.h>
#include <spall/mesh/gmsh_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace Spall
{
  namespace EFG
  {
    namespace
    {
      using dealii::Point;
      using dealii::Tensor;
      using Mesh::FaceKey;
      using Mesh::FaceKeyHash;
      using Mesh::make_key;

      template <int dim>
      Point<dim>
      project(const Point<3> &x)
      {
        Point<dim> p;
        for (int d = 0; d < dim; ++d)
          p[d] = x[d];
        return p;
      }

      template <int dim>
      Tensor<1, dim>
      project(const Tensor<1, 3> &x)
      {
        Tensor<1, dim> p;
        for (int d = 0; d < dim; ++d)
          p[d] = x[d];
        return p;
      }

      /**
       * Appends the quadrature rule of a face, given by its vertices in the
       * outward order of Mesh::GmshCellType::faces, with @p n_points Gauss
       * points per direction.
       */
      template <int dim>
      void
      append_face_rule(const Point<3> *const       *v,
                       const unsigned int           n_vertices,
                       const unsigned int           n_points,
                       std::vector<Point<dim>>     &points,
                       std::vector<Tensor<1, dim>> &weighted_normals)
      {
        const double g = 1. / std::sqrt(3.);
        if (n_vertices == 2) // an edge of a 2D cell, outward to the right
          {
            const Tensor<1, 3> e = *v[1] - *v[0];
            const Tensor<1, 3> n({e[1], -e[0], 0.});
            if (n_points == 1)
              {
                points.push_back(project<dim>(Point<3>(0.5 * (*v[0] + *v[1]))));
                weighted_normals.push_back(project<dim>(n));
              }
            else
              for (const double t : {0.5 * (1 - g), 0.5 * (1 + g)})
                {
                  points.push_back(project<dim>(Point<3>(*v[0] + t * e)));
                  weighted_normals.push_back(project<dim>(0.5 * n));
                }
          }
        else if (n_vertices == 3)
          {
            const Tensor<1, 3> n =
              0.5 * cross_product_3d(*v[1] - *v[0], *v[2] - *v[0]);
            if (n_points == 1)
              {
                points.push_back(
                  project<dim>(Point<3>((*v[0] + *v[1] + *v[2]) / 3.)));
                weighted_normals.push_back(project<dim>(n));
              }
            else // degree 2: barycentric (2/3, 1/6, 1/6) and permutations
              for (unsigned int k = 0; k < 3; ++k)
                {
                  points.push_back(project<dim>(Point<3>(
                    (4. * *v[k] + *v[(k + 1) % 3] + *v[(k + 2) % 3]) / 6.)));
                  weighted_normals.push_back(project<dim>(n / 3.));
                }
          }
        else // bilinear quadrilateral a, b, c, d at (-1,-1), (1,-1), ...
          {
            const Point<3> &a = *v[0], &b = *v[1], &c = *v[2], &d = *v[3];
            const auto      add =
              [&](const double xi, const double eta, const double weight) {
                const Point<3> x(
                  0.25 * ((1 - xi) * (1 - eta) * a + (1 + xi) * (1 - eta) * b +
                          (1 + xi) * (1 + eta) * c + (1 - xi) * (1 + eta) * d));
                const Tensor<1, 3> x_xi =
                  0.25 * ((1 - eta) * (b - a) + (1 + eta) * (c - d));
                const Tensor<1, 3> x_eta =
                  0.25 * ((1 - xi) * (d - a) + (1 + xi) * (c - b));
                points.push_back(project<dim>(x));
                weighted_normals.push_back(
                  project<dim>(weight * cross_product_3d(x_xi, x_eta)));
              };
            if (n_points == 1)
              add(0, 0, 4);
            else
              for (const double eta : {-g, g})
                for (const double xi : {-g, g})
                  add(xi, eta, 1);
          }
      }

      /** Area vector (or, in 2D, the length-weighted normal) of a face. */
      Tensor<1, 3>
      face_area_vector(const Point<3> *const *v, const unsigned int n)
      {
        if (n == 2)
          return Tensor<1, 3>(
            {(*v[1])[1] - (*v[0])[1], (*v[0])[0] - (*v[1])[0], 0.});
        if (n == 3)
          return 0.5 * cross_product_3d(*v[1] - *v[0], *v[2] - *v[0]);
        return 0.5 * cross_product_3d(*v[2] - *v[0], *v[3] - *v[1]);
      }

      void
      check_face_quadrature_points(const unsigned int n_points)
      {
        if (n_points != 1 && n_points != 2)
          throw std::runtime_error(
            "MeshParticleOptions::face_quadrature_points must be 1 or 2, not " +
            std::to_string(n_points));
      }

      /** Number of points the rule of append_face_rule() puts on a face. */
      unsigned int
      n_face_rule_points(const unsigned int n_vertices,
                         const unsigned int n_points)
      {
        return n_vertices == 2   ? n_points
               : n_vertices == 3 ? (n_points == 1 ? 1 : 3)
                                 : n_points * n_points;
      }

      template <int dim>
      ParticleCloud<dim>
      build_cloud(const Mesh::GmshMesh &mesh,
                  const unsigned int    n_points,
                  const std::string    &source)
      {
        check_face_quadrature_points(n_points);
        constexpr unsigned int none  = std::numeric_limits<unsigned>::max();
        const std::string      where = "'" + source + "'";

        // Boundary ids of the (dim-1) elements in physical groups.
        std::unordered_map<FaceKey, unsigned int, FaceKeyHash> boundary_ids;
        for (unsigned int f = 0; f < mesh.n_faces(); ++f)
          boundary_ids.emplace(
            make_key(&mesh.face_nodes[mesh.face_node_start[f]],
                     mesh.face_node_start[f + 1] - mesh.face_node_start[f]),
            mesh.boundary_id[f]);

        // A slot is a (cell, local face) pair; slots are numbered cell by
        // cell. Matching slots by their sorted node indices (a sort rather
        // than a hash map, for memory locality) finds the shared faces.
        std::vector<unsigned int> slot_start    = {0};
        std::size_t               n_face_points = 0;
        for (unsigned int c = 0; c < mesh.n_cells(); ++c)
          {
            const Mesh::GmshCellType &type =
              Mesh::gmsh_cell_type(mesh.cell_type[c]);
            slot_start.push_back(slot_start.back() + type.faces.size());
            for (const auto &local : type.faces)
              n_face_points += n_face_rule_points(local.size(), n_points);
          }
        const unsigned int n_slots = slot_start.back();

        const auto face_vertices = [&](const unsigned int               c,
                                       const std::vector<unsigned int> &local,
                                       std::array<unsigned int, 4> &vertex) {
          const unsigned int *nodes = &mesh.cell_nodes[mesh.cell_node_start[c]];
          for (unsigned int k = 0; k < local.size(); ++k)
            vertex[k] = nodes[local[k]];
        };

        std::vector<std::pair<FaceKey, unsigned int>> keys;
        std::vector<unsigned int>                     slot_cell(n_slots);
        keys.reserve(n_slots);
        for (unsigned int c = 0; c < mesh.n_cells(); ++c)
          {
            const Mesh::GmshCellType &type =
              Mesh::gmsh_cell_type(mesh.cell_type[c]);
            for (unsigned int f = 0; f < type.faces.size(); ++f)
              {
                std::array<unsigned int, 4> vertex;
                face_vertices(c, type.faces[f], vertex);
                keys.emplace_back(make_key(vertex.data(), type.faces[f].size()),
                                  slot_start[c] + f);
                slot_cell[slot_start[c] + f] = c;
              }
          }
        std::sort(keys.begin(), keys.end());

        const auto area_vector = [&](const unsigned int slot) {
          const unsigned int c = slot_cell[slot];
          const auto        &local =
            Mesh::gmsh_cell_type(mesh.cell_type[c]).faces[slot - slot_start[c]];
          std::array<unsigned int, 4>     vertex;
          std::array<const Point<3> *, 4> x;
          face_vertices(c, local, vertex);
          for (unsigned int k = 0; k < local.size(); ++k)
            x[k] = &mesh.nodes[vertex[k]];
          return face_area_vector(x.data(), local.size());
        };

        // partner: the slot of the same face in the neighbouring cell;
        // boundary: the boundary id of a face without one.
        std::vector<unsigned int> partner(n_slots, none), boundary(n_slots);
        for (std::size_t i = 0; i < keys.size();)
          {
            std::size_t j = i + 1;
            while (j < keys.size() && keys[j].first == keys[i].first)
              ++j;
            const unsigned int a = keys[i].second;
            if (j - i == 1)
              {
                const auto it = boundary_ids.find(keys[i].first);
                boundary[a]   = it == boundary_ids.end() ? 0 : it->second;
              }
            else if (j - i == 2)
              {
                const unsigned int b = keys[i + 1].second;
                // In a conforming mesh the neighbour sees the face reversed.
                if (!(area_vector(a) * area_vector(b) < 0))
                  throw std::runtime_error(
                    where + ": elements " +
                    std::to_string(mesh.cell_tag[slot_cell[a]]) + " and " +
                    std::to_string(mesh.cell_tag[slot_cell[b]]) +
                    " overlap (their common face has the same orientation "
                    "in both)");
                partner[a] = b;
                partner[b] = a;
              }
            else
              {
                std::string tags;
                for (std::size_t k = i; k < j; ++k)
                  tags +=
                    (k > i ? ", " : "") +
                    std::to_string(mesh.cell_tag[slot_cell[keys[k].second]]);
                throw std::runtime_error(
                  where + ": elements " + tags +
                  " share one face (duplicated or overlapping elements)");
              }
            i = j;
          }
        std::vector<std::pair<FaceKey, unsigned int>>().swap(keys);

        ParticleCloud<dim> cloud;
        cloud.position.reserve(mesh.n_cells());
        cloud.cell_measure.reserve(mesh.n_cells());
        cloud.spacing.reserve(mesh.n_cells());
        cloud.material_id.reserve(mesh.n_cells());
        cloud.face_start.reserve(mesh.n_cells() + 1);
        cloud.face_point.reserve(n_face_points);
        cloud.face_weighted_normal.reserve(n_face_points);
        cloud.face_boundary_id.reserve(n_face_points);

        // Where the points of each slot start in the cloud's face arrays.
        std::vector<unsigned int>   slot_offset(n_slots);
        std::vector<Point<dim>>     points, exact_points;
        std::vector<Tensor<1, dim>> normals, exact_normals;
        for (unsigned int c = 0; c < mesh.n_cells(); ++c)
          {
            const Mesh::GmshCellType &type =
              Mesh::gmsh_cell_type(mesh.cell_type[c]);
            const unsigned int *nodes =
              &mesh.cell_nodes[mesh.cell_node_start[c]];
            std::array<Point<3>, 8> x;
            for (unsigned int k = 0; k < type.n_vertices; ++k)
              x[k] = mesh.nodes[nodes[k]];

            cloud.add_particle(Point<dim>(), 0, 0, mesh.material_id[c]);
            for (unsigned int f = 0; f < type.faces.size(); ++f)
              {
                const unsigned int slot  = slot_start[c] + f;
                const unsigned int other = partner[slot];
                if (other != none && other < slot)
                  {
                    // The neighbour computed this face: same points,
                    // opposite normals.
                    const unsigned int n =
                      n_face_rule_points(type.faces[f].size(), n_points);
                    slot_offset[slot] = cloud.face_point.size();
                    for (unsigned int q = slot_offset[other];
                         q < slot_offset[other] + n;
                         ++q)
                      cloud.add_face_point(cloud.face_point[q],
                                           -cloud.face_weighted_normal[q],
                                           interior_face);
                    continue;
                  }
                std::array<const Point<3> *, 4> v;
                for (unsigned int k = 0; k < type.faces[f].size(); ++k)
                  v[k] = &x[type.faces[f][k]];
                points.clear();
                normals.clear();
                append_face_rule<dim>(
                  v.data(), type.faces[f].size(), n_points, points, normals);
                slot_offset[slot] = cloud.face_point.size();
                for (unsigned int q = 0; q < points.size(); ++q)
                  cloud.add_face_point(points[q],
                                       normals[q],
                                       other == none ? boundary[slot]
                                                     : interior_face);
              }

            // Measured from a point of the cell, so that round-off does not
            // grow with the distance from the origin.
            const Point<dim> x0      = project<dim>(mesh.vertex_mean(c));
            double           measure = 0;
            for (unsigned int q = cloud.face_start[c];
                 q < cloud.face_start[c + 1];
                 ++q)
              measure +=
                (cloud.face_point[q] - x0) * cloud.face_weighted_normal[q];
            measure /= dim;

            // The centroid from (1/2) sum x_i^2 n_i w, with the 2-point
            // rules, which are exact for it on flat and bilinear faces.
            exact_points.clear();
            exact_normals.clear();
            for (const auto &local : type.faces)
              {
                std::array<const Point<3> *, 4> v;
                for (unsigned int k = 0; k < local.size(); ++k)
                  v[k] = &x[local[k]];
                append_face_rule<dim>(
                  v.data(), local.size(), 2, exact_points, exact_normals);
              }
            double         exact_measure = 0;
            Tensor<1, dim> moment;
            for (unsigned int q = 0; q < exact_points.size(); ++q)
              {
                const Tensor<1, dim> r = exact_points[q] - x0;
                exact_measure += r * exact_normals[q];
                for (int d = 0; d < dim; ++d)
                  moment[d] += 0.5 * r[d] * r[d] * exact_normals[q][d];
              }
            exact_measure /= dim;

            cloud.position.back()     = x0 + moment / exact_measure;
            cloud.cell_measure.back() = measure;
            cloud.spacing.back()      = std::pow(measure, 1. / dim);
          }
        return cloud;
      }

      std::string
      summary(const Mesh::GmshMesh &mesh, const unsigned int n_points)
      {
        std::map<int, unsigned int> count;
        for (const int t : mesh.cell_type)
          ++count[t];
        std::ostringstream out;
        out << mesh.n_cells() << " particles, one per element (";
        bool first = true;
        for (const auto &c : count)
          {
            out << (first ? "" : ", ") << c.second << ' '
                << (c.second == 1 ? Mesh::gmsh_cell_type(c.first).name
                                  : Mesh::gmsh_cell_type(c.first).plural);
            first = false;
          }
        out << "), " << n_points << " face Gauss point"
            << (n_points == 1 ? "" : "s") << " per direction";
        return out.str();
      }

    } // namespace



    template <int dim>
    ParticleCloud<dim>
    particles_from_mesh(const std::string         &filename,
                        const MeshParticleOptions &options)
    {
      check_face_quadrature_points(options.face_quadrature_points);
      const Mesh::GmshMesh mesh =
        Mesh::read_gmsh_mesh<dim>(filename,
                                  options.mesh_size,
                                  options.geo_parameters);
      ParticleCloud<dim> cloud =
        build_cloud<dim>(mesh, options.face_quadrature_points, filename);
      std::ostringstream description;
      description << summary(mesh, options.face_quadrature_points) << ", from '"
                  << filename << "'";
      if (mesh.mesh_size > 0)
        description << " meshed with size " << mesh.mesh_size << " m";
      const char *separator = ", parameters ";
      for (const auto &[name, value] : mesh.parameters)
        {
          description << separator << name << '=' << value;
          separator = ", ";
        }
      cloud.description = description.str();
      return cloud;
    }



    ParticleCloud<3>
    particles_in_cylinder(const dealii::Point<3> &base_center,
                          const unsigned int      axis,
                          const double            radius,
                          const double            length,
                          const double            spacing,
                          const unsigned int      face_quadrature_points)
    {
      check_face_quadrature_points(face_quadrature_points);
      if (axis > 2)
        throw std::runtime_error("particles_in_cylinder: axis must be 0, 1 "
                                 "or 2, not " +
                                 std::to_string(axis));
      if (!(radius > 0) || !(length > 0) || !(spacing > 0) ||
          !(spacing <= radius))
        throw std::runtime_error(
          "particles_in_cylinder: need radius, length > 0 and 0 < spacing <= "
          "radius (got radius " +
          std::to_string(radius) + ", length " + std::to_string(length) +
          ", spacing " + std::to_string(spacing) + ")");

      const std::string    context = "particles_in_cylinder";
      const Mesh::GmshMesh mesh =
        Mesh::mesh_cylinder(base_center, axis, radius, length, spacing);
      ParticleCloud<3> cloud =
        build_cloud<3>(mesh, face_quadrature_points, context);
      double volume = 0;
      for (const double v : cloud.cell_measure)
        volume += v;
      const double       exact = M_PI * radius * radius * length;
      std::ostringstream description;
      description << summary(mesh, face_quadrature_points)
                  << ", in a cylinder of radius " << radius << " m and length "
                  << length << " m along axis " << axis << " from "
                  << point_string(base_center) << ", spacing " << spacing
                  << " m; summed cell volume - pi R^2 L = "
                  << (volume - exact) / exact << " relative";
      cloud.description = description.str();
      return cloud;
    }



#define SPALL_INSTANTIATE_MESH_PARTICLES(dim)           \
  template ParticleCloud<dim> particles_from_mesh<dim>( \
    const std::string &, const MeshParticleOptions &);
    SPALL_INSTANTIATE(SPALL_INSTANTIATE_MESH_PARTICLES)
#undef SPALL_INSTANTIATE_MESH_PARTICLES
  } // namespace EFG
} // namespace Spall
