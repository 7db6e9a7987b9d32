#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/base/point_string.h>
#include <spall/mesh/face_key.h>
#include <spall/mesh/gmsh_mesh.h>

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unistd.h>
#include <unordered_map>
#include <utility>

namespace Spall
{
  namespace Mesh
  {
    namespace
    {
      using dealii::Point;
      using dealii::Tensor;

      /**
       * An element is degenerate if |det J| at a check point, scaled to the
       * local cell measure, is below this fraction of diam^dim. Valid but
       * poorly shaped elements (slivers of quality 1e-3) are far above it.
       */
      constexpr double degenerate_tolerance = 1e-10;

      /** Where the ONELAB numbers a .geo can receive live ("Parameters/h"
       * for mesh_size, "Parameters/<name>" for GeoParameters). */
      const std::string parameter_prefix = "Parameters/";

      /** ONELAB parameter through which a .geo can receive mesh_size. */
      const std::string mesh_size_parameter = parameter_prefix + "h";

      /** Removes every ONELAB number under parameter_prefix, so that no
       * value set for one file reaches the next. */
      void
      clear_parameters()
      {
        std::vector<std::string> names;
        gmsh::onelab::getNames(names, parameter_prefix + ".*");
        for (const std::string &name : names)
          gmsh::onelab::clear(name);
      }

      /**
       * The names, without parameter_prefix and sorted, of the ONELAB
       * numbers under parameter_prefix that the file just parsed declared.
       * A DefineConstant makes gmsh's parser a client of the parameter
       * ("clients" in its JSON); a number only set through the API has no
       * client.
       */
      std::vector<std::string>
      declared_parameters()
      {
        std::vector<std::string> names, declared;
        gmsh::onelab::getNames(names, parameter_prefix + ".*");
        for (const std::string &name : names)
          {
            std::string json;
            gmsh::onelab::get(json, name);
            if (json.find("\"clients\"") != std::string::npos)
              declared.push_back(name.substr(parameter_prefix.size()));
          }
        std::sort(declared.begin(), declared.end());
        return declared;
      }

      std::string
      comma_list(const std::vector<std::string> &names)
      {
        std::string list;
        for (const std::string &name : names)
          list += (list.empty() ? "" : ", ") + name;
        return list.empty() ? "none" : list;
      }

      /**
       * What the reader needs of a cell type beyond GmshCellType: the node
       * permutation that flips the orientation, and the measure of the
       * reference cell per unit of the determinant that orientation()
       * computes.
       */
      struct CellTypeData
      {
        GmshCellType              type;
        std::vector<unsigned int> reversed;
        double                    reference_measure;
      };

      const std::vector<CellTypeData> &
      cell_type_data()
      {
        static const std::vector<CellTypeData> types = {
          {{2, "triangle", "triangles", 2, 3, {{0, 1}, {1, 2}, {2, 0}}},
           {0, 2, 1},
           0.5},
          {{3,
            "quadrilateral",
            "quadrilaterals",
            2,
            4,
            {{0, 1}, {1, 2}, {2, 3}, {3, 0}}},
           {0, 3, 2, 1},
           4.},
          {{4,
            "tetrahedron",
            "tetrahedra",
            3,
            4,
            {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}},
           {0, 2, 1, 3},
           1. / 6.},
          {{5,
            "hexahedron",
            "hexahedra",
            3,
            8,
            {{0, 3, 2, 1},
             {4, 5, 6, 7},
             {0, 1, 5, 4},
             {3, 7, 6, 2},
             {0, 4, 7, 3},
             {1, 2, 6, 5}}},
           {0, 3, 2, 1, 4, 7, 6, 5},
           8.},
          {{6,
            "prism",
            "prisms",
            3,
            6,
            {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {0, 3, 5, 2}, {1, 2, 5, 4}}},
           {0, 2, 1, 3, 5, 4},
           1.},
          {{7,
            "pyramid",
            "pyramids",
            3,
            5,
            {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}},
           {0, 3, 2, 1, 4},
           1. / 6.}};
        return types;
      }

      /** The entry of cell_type_data() for @p gmsh_type in dimension @p dim,
       * or nullptr. */
      const CellTypeData *
      find_cell_type(const int gmsh_type, const int dim)
      {
        for (const CellTypeData &data : cell_type_data())
          if (data.type.gmsh_type == gmsh_type && data.type.dim == dim)
            return &data;
        return nullptr;
      }

      std::string
      gmsh_type_name(const int gmsh_type)
      {
        std::string         name;
        int                 dim, order, n_nodes, n_primary;
        std::vector<double> local_coordinates;
        gmsh::model::mesh::getElementProperties(
          gmsh_type, name, dim, order, n_nodes, local_coordinates, n_primary);
        return name;
      }

      /**
       * Exclusive, silent use of gmsh for one call: initialises gmsh (a
       * no-op if it is already), snapshots the options that this file or a
       * .geo may change and restores them at the end, and clears the model.
       *
       * Files are read with gmsh::merge() into the cleared model, not
       * gmsh::open(): open() takes a lock that a parse error in gmsh 4.8
       * leaves set, after which every open() silently reads nothing.
       * recover() repairs what a gmsh error leaves behind.
       */
      class GmshSession
      {
      public:
        GmshSession()
          : lock(mutex())
        {
          try
            {
              start();
              for (const char *name : snapshot_options)
                {
                  double value;
                  gmsh::option::getNumber(name, value);
                  saved_options.emplace_back(name, value);
                }
              clear_parameters();
              gmsh::clear();
            }
          catch (const std::string &message)
            {
              throw std::runtime_error("cannot start gmsh: " + message);
            }
        }

        ~GmshSession()
        {
          try
            {
              gmsh::clear();
              clear_parameters();
              for (const auto &option : saved_options)
                gmsh::option::setNumber(option.first, option.second);
            }
          catch (...)
            {
              // Nothing sensible to do in a destructor; the next session
              // starts from a cleared model anyway.
            }
        }

        GmshSession(const GmshSession &)            = delete;
        GmshSession &operator=(const GmshSession &) = delete;

        /**
         * After a gmsh error. A syntax error in a .geo file unwinds gmsh
         * 4.8's parser past the point where it flushes its lexer, so the
         * rest of the lexer's buffer (up to 16 kB of the bad file) is read
         * before the next file, one token per failing parse; restarting
         * gmsh does not help. A trivial .geo is parsed until it parses,
         * which drains the buffer.
         */
        void
        recover()
        {
          const std::string probe =
            (std::filesystem::temp_directory_path() /
             ("spall_gmsh_probe_" + std::to_string(::getpid()) + ".geo"))
              .string();
          try
            {
              {
                std::ofstream out(probe);
                out << "spall_probe = 1;\n";
              }
              for (unsigned int attempt = 0; attempt < 20000; ++attempt)
                try
                  {
                    gmsh::clear();
                    gmsh::merge(probe);
                    break;
                  }
                catch (const std::string &)
                  {}
              gmsh::clear();
            }
          catch (...)
            {}
          std::remove(probe.c_str());
        }

      private:
        static std::mutex &
        mutex()
        {
          static std::mutex m;
          return m;
        }

        static void
        start()
        {
          // Without configuration files, so that a user's gmshrc does not
          // change the meshes; General.Terminal stays 0 afterwards (gmsh
          // would otherwise warn on each of these no-op initialisations).
          gmsh::initialize(0, nullptr, false);
          gmsh::option::setNumber("General.Terminal", 0);
        }

        static constexpr const char *snapshot_options[] = {
          "Mesh.MeshSizeMax",
          "Mesh.MeshSizeMin",
          "Mesh.MeshSizeFactor",
          "Mesh.MeshSizeFromPoints",
          "Mesh.MeshSizeFromCurvature",
          "Mesh.MeshSizeExtendFromBoundary",
          "Mesh.Algorithm",
          "Mesh.Algorithm3D",
          "Mesh.RecombineAll",
          "Mesh.RecombinationAlgorithm",
          "Mesh.Recombine3DAll",
          "Mesh.SubdivisionAlgorithm",
          "Mesh.ElementOrder",
          "Mesh.SecondOrderLinear",
          "Mesh.Optimize",
          "Mesh.OptimizeNetgen",
          "Mesh.Smoothing",
          "Mesh.RandomFactor",
          "Geometry.Tolerance"};

        /**
         * gmsh's mesher computes with NaN on purpose in places, which a
         * caller that traps FE_INVALID (as the tests do) would take for a
         * crash: traps are off while gmsh runs, and the floating-point
         * environment (and its flags) is restored afterwards.
         */
        struct FloatingPointHold
        {
          FloatingPointHold()
          {
            std::feholdexcept(&environment);
          }
          ~FloatingPointHold()
          {
            std::fesetenv(&environment);
          }
          std::fenv_t environment;
        };

        FloatingPointHold                           floating_point;
        std::lock_guard<std::mutex>                 lock;
        std::vector<std::pair<std::string, double>> saved_options;
      };

      /**
       * Blossom, gmsh's quadrilateral recombination, prints warnings with
       * printf, past General.Terminal = 0: stdout goes to /dev/null while
       * gmsh meshes (a single-threaded phase of start-up).
       */
      class SilencedStdout
      {
      public:
        SilencedStdout()
        {
          std::cout.flush();
          std::fflush(stdout);
          saved          = ::dup(STDOUT_FILENO);
          const int null = ::open("/dev/null", O_WRONLY);
          if (saved >= 0 && null >= 0)
            ::dup2(null, STDOUT_FILENO);
          if (null >= 0)
            ::close(null);
        }

        ~SilencedStdout()
        {
          std::fflush(stdout);
          if (saved >= 0)
            {
              ::dup2(saved, STDOUT_FILENO);
              ::close(saved);
            }
        }

        SilencedStdout(const SilencedStdout &)            = delete;
        SilencedStdout &operator=(const SilencedStdout &) = delete;

      private:
        int saved;
      };

      /** Jacobian d x / d xi of a quadrilateral, hexahedron or prism at the
       * reference point @p xi (gmsh's reference cells). */
      Tensor<2, 3>
      jacobian(const GmshCellType &type, const Point<3> *x, const Point<3> &xi)
      {
        Tensor<2, 3> J;
        const auto   add = [&](const Point<3> &xn, const Tensor<1, 3> &dN) {
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              J[i][j] += xn[i] * dN[j];
        };
        if (type.gmsh_type == 3 || type.gmsh_type == 5)
          {
            static const double s[8][3] = {{-1, -1, -1},
                                           {1, -1, -1},
                                           {1, 1, -1},
                                           {-1, 1, -1},
                                           {-1, -1, 1},
                                           {1, -1, 1},
                                           {1, 1, 1},
                                           {-1, 1, 1}};
            const bool          hex     = type.gmsh_type == 5;
            const double        factor  = hex ? 0.125 : 0.25;
            for (unsigned int n = 0; n < type.n_vertices; ++n)
              {
                const double a = 1 + s[n][0] * xi[0];
                const double b = 1 + s[n][1] * xi[1];
                const double c = hex ? 1 + s[n][2] * xi[2] : 1.;
                Tensor<1, 3> dN;
                dN[0] = factor * s[n][0] * b * c;
                dN[1] = factor * a * s[n][1] * c;
                dN[2] = hex ? factor * a * b * s[n][2] : 0.;
                add(x[n], dN);
              }
          }
        else // prism: (1 - xi - eta, xi, eta) times (1 -+ zeta) / 2
          {
            const double L[3]     = {1 - xi[0] - xi[1], xi[0], xi[1]};
            const double dL[3][2] = {{-1, -1}, {1, 0}, {0, 1}};
            const double z[2]     = {0.5 * (1 - xi[2]), 0.5 * (1 + xi[2])};
            const double dz[2]    = {-0.5, 0.5};
            for (unsigned int layer = 0; layer < 2; ++layer)
              for (unsigned int k = 0; k < 3; ++k)
                {
                  Tensor<1, 3> dN;
                  dN[0] = dL[k][0] * z[layer];
                  dN[1] = dL[k][1] * z[layer];
                  dN[2] = L[k] * dz[layer];
                  add(x[3 * layer + k], dN);
                }
          }
        if (type.dim == 2)
          J[2][2] = 1; // so that det J is the in-plane determinant
        return J;
      }

      /**
       * Reference points at which the Jacobian of a quadrilateral,
       * hexahedron or prism is checked: first the corners, then the Gauss
       * points (2 per direction; 3 x 2 for the prism).
       */
      const std::vector<Point<3>> &
      check_points(const int gmsh_type)
      {
        static const std::vector<Point<3>> quad = [] {
          const double          g = 1. / std::sqrt(3.);
          std::vector<Point<3>> p = {Point<3>(-1, -1, 0),
                                     Point<3>(1, -1, 0),
                                     Point<3>(1, 1, 0),
                                     Point<3>(-1, 1, 0)};
          for (const double eta : {-g, g})
            for (const double xi : {-g, g})
              p.emplace_back(xi, eta, 0);
          return p;
        }();
        static const std::vector<Point<3>> hex = [] {
          const double          g = 1. / std::sqrt(3.);
          std::vector<Point<3>> p;
          for (const double z : {-1., 1.})
            for (const auto &c : quad)
              if (std::abs(c[0]) == 1)
                p.emplace_back(c[0], c[1], z);
          for (const double z : {-g, g})
            for (unsigned int k = 4; k < 8; ++k)
              p.emplace_back(quad[k][0], quad[k][1], z);
          return p;
        }();
        static const std::vector<Point<3>> prism = [] {
          const double          g = 1. / std::sqrt(3.);
          std::vector<Point<3>> p;
          for (const double z : {-1., 1.})
            {
              p.emplace_back(0, 0, z);
              p.emplace_back(1, 0, z);
              p.emplace_back(0, 1, z);
            }
          for (const double z : {-g, g})
            {
              p.emplace_back(1. / 6, 1. / 6, z);
              p.emplace_back(2. / 3, 1. / 6, z);
              p.emplace_back(1. / 6, 2. / 3, z);
            }
          return p;
        }();
        return gmsh_type == 3 ? quad : gmsh_type == 5 ? hex : prism;
      }

      double
      triple(const Tensor<1, 3> &a,
             const Tensor<1, 3> &b,
             const Tensor<1, 3> &c)
      {
        return a * cross_product_3d(b, c);
      }

      /**
       * Orientation of a cell from its Jacobian determinant at the corners
       * and Gauss points: +1 or -1 if it has one sign everywhere, 0 (and a
       * description of the problem) if the cell is degenerate or folded.
       */
      int
      orientation(const CellTypeData &data,
                  const Point<3>     *x,
                  std::string        &problem)
      {
        const GmshCellType    &type = data.type;
        std::array<double, 16> det;
        unsigned int           n_det = 0, n_corners = 0;
        switch (type.gmsh_type)
          {
            case 2:
              {
                const Tensor<1, 3> a = x[1] - x[0], b = x[2] - x[0];
                det[n_det++] = a[0] * b[1] - a[1] * b[0];
                break;
              }
            case 4:
              det[n_det++] = triple(x[1] - x[0], x[2] - x[0], x[3] - x[0]);
              break;
            case 7: // the tetrahedra at the base corners
              for (unsigned int k = 0; k < 4; ++k)
                det[n_det++] = triple(x[(k + 1) % 4] - x[k],
                                      x[(k + 3) % 4] - x[k],
                                      x[4] - x[k]);
              n_corners = 4;
              break;
            default:
              n_corners = type.n_vertices;
              for (const Point<3> &xi : check_points(type.gmsh_type))
                det[n_det++] = determinant(jacobian(type, x, xi));
          }
        const auto where = [&](const unsigned int i) {
          std::ostringstream out;
          out << "Jacobian determinant " << det[i] << " at ";
          if (n_det == 1)
            out << "all points";
          else if (i < n_corners)
            out << "corner " << i;
          else
            out << "Gauss point " << i - n_corners;
          return out.str();
        };

        double diameter = 0;
        for (unsigned int i = 0; i < type.n_vertices; ++i)
          for (unsigned int j = i + 1; j < type.n_vertices; ++j)
            diameter = std::max(diameter, (x[i] - x[j]).norm());
        if (!(diameter > 0))
          {
            problem = "is degenerate (all its nodes coincide)";
            return 0;
          }
        const double scale =
          data.reference_measure / std::pow(diameter, type.dim);
        for (unsigned int i = 0; i < n_det; ++i)
          if (!(std::abs(det[i] * scale) > degenerate_tolerance))
            {
              problem = "is degenerate (" + where(i) +
                        ", zero to within the tolerance)";
              return 0;
            }
        for (unsigned int i = 1; i < n_det; ++i)
          if ((det[i] > 0) != (det[0] > 0))
            {
              problem = "is inverted (folded: " + where(i) +
                        " has the opposite sign of the " + where(0) + ")";
              return 0;
            }
        return det[0] > 0 ? 1 : -1;
      }

      Point<3>
      vertex_mean(const Point<3> *x, const unsigned int n)
      {
        Point<3> c;
        for (unsigned int i = 0; i < n; ++i)
          c += x[i];
        return c / n;
      }

      /** "element 12 (tetrahedron, centroid (0.25, 0.25, 0.25))". */
      std::string
      describe_cell(const std::size_t   tag,
                    const GmshCellType &type,
                    const Point<3>     &centroid)
      {
        const double coordinates[3] = {centroid[0], centroid[1], centroid[2]};
        return "element " + std::to_string(tag) + " (" + type.name +
               ", centroid " + point_string(coordinates, type.dim) + ")";
      }

      /**
       * Volume (area) of a cell with nodes @p x of @p type, exact for its
       * (bi-, tri-)linear map: det J is linear in each reference coordinate
       * of a quadrilateral, of degree 2 in each of a hexahedron, linear in
       * (xi, eta) and quadratic in zeta of a prism, so the Gauss points of
       * check_points() integrate it exactly. The pyramid's volume is
       * (1/3) int_base (x - apex) . n dA (its triangles contain the apex),
       * cubic in each coordinate of the bilinear base.
       */
      double
      measure(const GmshCellType &type, const Point<3> *x)
      {
        switch (type.gmsh_type)
          {
            case 2:
              {
                const Tensor<1, 3> a = x[1] - x[0], b = x[2] - x[0];
                return 0.5 * (a[0] * b[1] - a[1] * b[0]);
              }
            case 4:
              return triple(x[1] - x[0], x[2] - x[0], x[3] - x[0]) / 6;
            case 7:
              {
                // Base 0, 3, 2, 1 (outward) as a bilinear a, b, c, d.
                const Point<3> &a = x[0], &b = x[3], &c = x[2], &d = x[1];
                const double    g = 1. / std::sqrt(3.);
                double          v = 0;
                for (const double eta : {-g, g})
                  for (const double xi : {-g, g})
                    {
                      const Point<3> p(
                        0.25 *
                        ((1 - xi) * (1 - eta) * a + (1 + xi) * (1 - eta) * b +
                         (1 + xi) * (1 + eta) * c + (1 - xi) * (1 + eta) * d));
                      const Tensor<1, 3> p_xi =
                        0.25 * ((1 - eta) * (b - a) + (1 + eta) * (c - d));
                      const Tensor<1, 3> p_eta =
                        0.25 * ((1 - xi) * (d - a) + (1 + xi) * (c - b));
                      v += (p - x[4]) * cross_product_3d(p_xi, p_eta);
                    }
                return v / 3;
              }
            default:
              {
                // Gauss points follow the corners; weight 1 per point on
                // [-1, 1]^dim, 1/6 per point of the prism's triangle rule.
                const std::vector<Point<3>> &points =
                  check_points(type.gmsh_type);
                const double weight = type.gmsh_type == 6 ? 1. / 6 : 1.;
                double       v      = 0;
                for (unsigned int q = type.n_vertices; q < points.size(); ++q)
                  v += weight * determinant(jacobian(type, x, points[q]));
                return v;
              }
          }
      }

      /**
       * Throws unless the current gmsh model has no elements of a dimension
       * above @p dim: read_gmsh_mesh<dim> would silently drop them.
       */
      void
      check_no_higher_dimension(const int dim, const std::string &where)
      {
        for (int d = dim + 1; d <= 3; ++d)
          {
            std::vector<int> types;
            gmsh::model::mesh::getElementTypes(types, d);
            if (!types.empty())
              throw std::runtime_error(where + " has " + std::to_string(d) +
                                       "-dimensional elements; " +
                                       "read_gmsh_mesh<" + std::to_string(dim) +
                                       "> needs a mesh of dimension " +
                                       std::to_string(dim));
          }
      }

      /**
       * Our index of each gmsh node tag (gmsh tags need not be contiguous):
       * a table when they nearly are, the usual case, and a hash map when
       * the largest tag is far above the number of nodes.
       */
      class NodeIndex
      {
      public:
        /** Tag node_tags[i] is node i; @p where names the mesh. */
        NodeIndex(const std::vector<std::size_t> &node_tags,
                  const std::string              &where)
          : where(where)
        {
          const std::size_t max_tag =
            node_tags.empty()
              ? 0
              : *std::max_element(node_tags.begin(), node_tags.end());
          dense = max_tag <= 4 * node_tags.size() + 1024;
          if (dense)
            {
              dense_index.assign(max_tag + 1, no_node);
              for (unsigned int i = 0; i < node_tags.size(); ++i)
                dense_index[node_tags[i]] = i;
            }
          else
            for (unsigned int i = 0; i < node_tags.size(); ++i)
              sparse_index[node_tags[i]] = i;
        }

        /**
         * The index of the node with @p tag; throws if the mesh defines no
         * such node.
         */
        unsigned int
        operator()(const std::size_t tag) const
        {
          unsigned int i = no_node;
          if (dense)
            i = tag < dense_index.size() ? dense_index[tag] : no_node;
          else
            {
              const auto it = sparse_index.find(tag);
              if (it != sparse_index.end())
                i = it->second;
            }
          if (i == no_node)
            throw std::runtime_error(where + ": an element refers to node " +
                                     std::to_string(tag) +
                                     ", which the mesh does not define");
          return i;
        }

      private:
        static constexpr unsigned int no_node =
          std::numeric_limits<unsigned>::max();

        std::string                                   where;
        bool                                          dense = true;
        std::vector<unsigned int>                     dense_index;
        std::unordered_map<std::size_t, unsigned int> sparse_index;
      };

      /**
       * The nodes of the current gmsh model into mesh.nodes, in gmsh's
       * order; returns their tags.
       */
      std::vector<std::size_t>
      read_nodes(GmshMesh &mesh)
      {
        std::vector<std::size_t> node_tags;
        std::vector<double>      coordinates, parametric;
        gmsh::model::mesh::getNodes(
          node_tags, coordinates, parametric, -1, -1, false, false);
        mesh.nodes.resize(node_tags.size());
        for (unsigned int i = 0; i < node_tags.size(); ++i)
          mesh.nodes[i] = Point<3>(coordinates[3 * i],
                                   coordinates[3 * i + 1],
                                   coordinates[3 * i + 2]);
        return node_tags;
      }

      /**
       * The smallest tag of the physical groups that gmsh entity (@p d,
       * @p tag) belongs to, or -1 if none.
       */
      int
      smallest_physical_tag(const int d, const int tag)
      {
        std::vector<int> physical_tags;
        gmsh::model::getPhysicalGroupsForEntity(d, tag, physical_tags);
        return physical_tags.empty() ? -1
                                     : *std::min_element(physical_tags.begin(),
                                                         physical_tags.end());
      }

      /**
       * The names of the physical groups of dimension mesh.dim (materials)
       * and mesh.dim - 1 (boundaries) that have one.
       */
      void
      read_physical_names(GmshMesh &mesh)
      {
        const int dim = mesh.dim;
        for (const int d : {dim, dim - 1})
          {
            gmsh::vectorpair groups;
            gmsh::model::getPhysicalGroups(groups, d);
            for (const auto &group : groups)
              {
                std::string name;
                gmsh::model::getPhysicalName(d, group.second, name);
                if (!name.empty())
                  (d == dim ? mesh.material_names
                            : mesh.boundary_names)[group.second] = name;
              }
          }
      }

      /**
       * Orient the cells [@p first_cell, mesh.n_cells()) of one gmsh entity
       * positively, given that @p n_positive of them are positive and
       * @p first_negative is the tag of the first negative one (0 if none).
       * gmsh meshes an entity with one orientation: if every cell is
       * negative the entity is mirrored and its cells are renumbered; cells
       * of both signs mean a folded mesh, which is refused.
       */
      void
      orient_entity_cells(GmshMesh          &mesh,
                          const unsigned int first_cell,
                          const unsigned int n_positive,
                          const std::size_t  first_negative,
                          const std::string &where)
      {
        const int dim = mesh.dim;
        if (first_negative != 0 && n_positive > 0)
          {
            const unsigned int c = std::find(mesh.cell_tag.begin() + first_cell,
                                             mesh.cell_tag.end(),
                                             first_negative) -
                                   mesh.cell_tag.begin();
            throw std::runtime_error(
              where + ": " + mesh.cell_description(c) +
              " is inverted (negative Jacobian determinant, unlike " +
              std::to_string(n_positive) + " of the " +
              std::to_string(mesh.n_cells() - first_cell) +
              " elements of its gmsh entity)");
          }
        if (first_negative != 0) // the whole entity is mirrored
          for (unsigned int c = first_cell; c < mesh.n_cells(); ++c)
            {
              const std::vector<unsigned int> &reversed =
                find_cell_type(mesh.cell_type[c], dim)->reversed;
              unsigned int *v = &mesh.cell_nodes[mesh.cell_node_start[c]];
              std::array<unsigned int, 8> old;
              std::copy(v, v + reversed.size(), old.begin());
              for (unsigned int k = 0; k < reversed.size(); ++k)
                v[k] = old[reversed[k]];
            }
      }

      /**
       * Append the cells of dimension mesh.dim of gmsh entity @p entity_tag
       * to @p mesh, with material id @p material, each checked to be
       * neither degenerate nor folded; then orient them all positively
       * (orient_entity_cells()).
       */
      void
      read_entity_cells(GmshMesh          &mesh,
                        const int          entity_tag,
                        const unsigned int material,
                        const NodeIndex   &node_index,
                        const std::string &where)
      {
        const int                             dim = mesh.dim;
        std::vector<int>                      types;
        std::vector<std::vector<std::size_t>> element_tags, element_nodes;
        gmsh::model::mesh::getElements(
          types, element_tags, element_nodes, dim, entity_tag);

        const unsigned int first_cell     = mesh.n_cells();
        unsigned int       n_positive     = 0;
        std::size_t        first_negative = 0;
        for (unsigned int t = 0; t < types.size(); ++t)
          {
            const CellTypeData *data = find_cell_type(types[t], dim);
            if (data == nullptr)
              throw std::runtime_error(
                where + " contains elements of type '" +
                gmsh_type_name(types[t]) + "' (gmsh type " +
                std::to_string(types[t]) + "), which read_gmsh_mesh<" +
                std::to_string(dim) + "> does not support; it reads linear " +
                (dim == 2 ? "triangles and quadrilaterals"
                          : "tetrahedra, hexahedra, prisms and pyramids"));
            const GmshCellType &type = data->type;
            const unsigned int  n    = type.n_vertices;
            for (unsigned int e = 0; e < element_tags[t].size(); ++e)
              {
                std::array<Point<3>, 8>     x;
                std::array<unsigned int, 8> local;
                for (unsigned int k = 0; k < n; ++k)
                  {
                    local[k] = node_index(element_nodes[t][n * e + k]);
                    x[k]     = mesh.nodes[local[k]];
                  }
                std::string problem;
                const int   sign = orientation(*data, x.data(), problem);
                if (sign == 0)
                  throw std::runtime_error(
                    where + ": " +
                    describe_cell(element_tags[t][e],
                                  type,
                                  vertex_mean(x.data(), n)) +
                    " " + problem);
                if (sign > 0)
                  ++n_positive;
                else if (first_negative == 0)
                  first_negative = element_tags[t][e];
                mesh.cell_type.push_back(type.gmsh_type);
                mesh.cell_nodes.insert(mesh.cell_nodes.end(),
                                       local.begin(),
                                       local.begin() + n);
                mesh.cell_node_start.push_back(mesh.cell_nodes.size());
                mesh.cell_tag.push_back(element_tags[t][e]);
                mesh.material_id.push_back(material);
              }
          }

        orient_entity_cells(
          mesh, first_cell, n_positive, first_negative, where);
      }

      /**
       * The cells of dimension mesh.dim of every gmsh entity, or only of
       * those in a physical group if the model has any (material id: the
       * smallest tag of the entity's groups, 0 without groups).
       */
      void
      read_cells(GmshMesh          &mesh,
                 const NodeIndex   &node_index,
                 const std::string &where)
      {
        const int        dim = mesh.dim;
        gmsh::vectorpair physical_groups;
        gmsh::model::getPhysicalGroups(physical_groups, dim);
        const bool only_physical = !physical_groups.empty();

        gmsh::vectorpair entities;
        gmsh::model::getEntities(entities, dim);
        mesh.cell_node_start.push_back(0);
        for (const auto &entity : entities)
          {
            const int physical = smallest_physical_tag(dim, entity.second);
            if (only_physical && physical < 0)
              continue;
            const unsigned int material = physical < 0 ? 0 : physical;
            read_entity_cells(mesh, entity.second, material, node_index, where);
          }
        if (mesh.n_cells() == 0)
          throw std::runtime_error(
            where + " has no elements of dimension " + std::to_string(dim) +
            (only_physical ? " in a physical group" : ""));
      }

      /**
       * Throws unless the nodes of the cells of a 2D @p mesh lie in a plane
       * z = const, to round-off relative to its extent.
       */
      void
      check_planar(const GmshMesh &mesh, const std::string &where)
      {
        const double big = std::numeric_limits<double>::max();
        Point<3>     low(big, big, big), high(-big, -big, -big);
        for (const unsigned int i : mesh.cell_nodes)
          for (unsigned int d = 0; d < 3; ++d)
            {
              low[d]  = std::min(low[d], mesh.nodes[i][d]);
              high[d] = std::max(high[d], mesh.nodes[i][d]);
            }
        const double extent = std::max(high[0] - low[0], high[1] - low[1]);
        if (high[2] - low[2] > 1e-10 * extent)
          throw std::runtime_error(
            where +
            ": the 2D mesh does not lie in a plane z = const (z "
            "ranges over [" +
            std::to_string(low[2]) + ", " + std::to_string(high[2]) + "])");
      }

      /**
       * Boundary ids from the physical groups of (dim-1) entities; an
       * element in several groups (or entities) is listed once, with the
       * smallest tag.
       */
      void
      read_boundary_faces(GmshMesh &mesh, const NodeIndex &node_index)
      {
        const int                       dim = mesh.dim;
        std::map<FaceKey, unsigned int> face_index;
        mesh.face_node_start.push_back(0);
        gmsh::vectorpair boundary_entities;
        gmsh::model::getEntities(boundary_entities, dim - 1);
        for (const auto &entity : boundary_entities)
          {
            const int physical = smallest_physical_tag(dim - 1, entity.second);
            if (physical < 0)
              continue;
            std::vector<int>                      types;
            std::vector<std::vector<std::size_t>> element_tags, element_nodes;
            gmsh::model::mesh::getElements(
              types, element_tags, element_nodes, dim - 1, entity.second);
            for (unsigned int t = 0; t < types.size(); ++t)
              {
                std::string         name;
                int                 edim, order, n_nodes, n_primary;
                std::vector<double> local_coordinates;
                gmsh::model::mesh::getElementProperties(types[t],
                                                        name,
                                                        edim,
                                                        order,
                                                        n_nodes,
                                                        local_coordinates,
                                                        n_primary);
                if (n_primary > 4)
                  continue;
                for (unsigned int e = 0; e < element_tags[t].size(); ++e)
                  {
                    std::array<unsigned int, 4> local;
                    for (int k = 0; k < n_primary; ++k)
                      local[k] = node_index(element_nodes[t][n_nodes * e + k]);
                    const FaceKey key = make_key(local.data(), n_primary);
                    const auto    inserted =
                      face_index.emplace(key, mesh.boundary_id.size());
                    if (inserted.second)
                      {
                        mesh.face_nodes.insert(mesh.face_nodes.end(),
                                               local.begin(),
                                               local.begin() + n_primary);
                        mesh.face_node_start.push_back(mesh.face_nodes.size());
                        mesh.boundary_id.push_back(physical);
                      }
                    else
                      {
                        unsigned int &id =
                          mesh.boundary_id[inserted.first->second];
                        id = std::min<unsigned int>(id, physical);
                      }
                  }
              }
          }
      }

      /**
       * Reads the cells of dimension dim, their nodes and the tagged
       * boundary faces from the current gmsh model.
       */
      template <int dim>
      GmshMesh
      read_model(const std::string &source)
      {
        const std::string where = "'" + source + "'";
        check_no_higher_dimension(dim, where);

        GmshMesh mesh;
        mesh.dim    = dim;
        mesh.source = source;
        const NodeIndex node_index(read_nodes(mesh), where);
        read_physical_names(mesh);
        read_cells(mesh, node_index, where);
        if (dim == 2)
          check_planar(mesh, where);
        read_boundary_faces(mesh, node_index);
        return mesh;
      }

      bool
      ends_with(const std::string &s, const std::string &suffix)
      {
        return s.size() >= suffix.size() &&
               s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
      }

      /** Runs @p f, turning gmsh's string exceptions into runtime_errors. */
      template <typename F>
      auto
      guarded(GmshSession &session, const std::string &context, F &&f)
        -> decltype(f())
      {
        try
          {
            return f();
          }
        catch (const std::string &message)
          {
            session.recover();
            throw std::runtime_error(context + ": gmsh: " + message);
          }
      }
    } // namespace



    const GmshCellType &
    gmsh_cell_type(const int gmsh_type)
    {
      for (const CellTypeData &data : cell_type_data())
        if (data.type.gmsh_type == gmsh_type)
          return data.type;
      throw std::runtime_error("gmsh element type " +
                               std::to_string(gmsh_type) +
                               " is not a linear triangle, quadrilateral, "
                               "tetrahedron, hexahedron, prism or pyramid");
    }



    Point<3>
    GmshMesh::vertex_mean(const unsigned int c) const
    {
      Point<3> x;
      for (unsigned int k = cell_node_start[c]; k < cell_node_start[c + 1]; ++k)
        x += nodes[cell_nodes[k]];
      return x / (cell_node_start[c + 1] - cell_node_start[c]);
    }



    double
    GmshMesh::cell_measure(const unsigned int c) const
    {
      // In the frame of the cell's first vertex: the Jacobian's entries,
      // sums of shape-function derivatives times coordinates, then carry a
      // round-off of O(eps h), not O(eps |x|), wherever the mesh lies.
      std::array<Point<3>, 8> x;
      const unsigned int      n = cell_node_start[c + 1] - cell_node_start[c];
      const Point<3>         &origin = nodes[cell_nodes[cell_node_start[c]]];
      for (unsigned int k = 0; k < n; ++k)
        x[k] = Point<3>(nodes[cell_nodes[cell_node_start[c] + k]] - origin);
      return measure(gmsh_cell_type(cell_type[c]), x.data());
    }



    std::string
    GmshMesh::cell_description(const unsigned int c) const
    {
      return describe_cell(cell_tag[c],
                           gmsh_cell_type(cell_type[c]),
                           vertex_mean(c));
    }



    namespace
    {
      bool
      is_geo_file(const std::string &filename)
      {
        return ends_with(filename, ".geo") ||
               ends_with(filename, ".geo_unrolled");
      }

      void
      check_readable(const std::string &filename)
      {
        std::ifstream file(filename);
        if (!file)
          throw std::runtime_error("read_gmsh_mesh: cannot open mesh file '" +
                                   filename + "'");
      }
    } // namespace



    std::vector<std::string>
    geo_parameter_names(const std::string   &filename,
                        const GeoParameters &parameters)
    {
      check_readable(filename);
      const std::string context = "geo_parameter_names('" + filename + "')";
      if (!is_geo_file(filename))
        throw std::runtime_error(context + ": not a .geo file");
      GmshSession session;
      return guarded(session, context, [&] {
        for (const auto &[name, value] : parameters)
          gmsh::onelab::setNumber(parameter_prefix + name, {value});
        gmsh::merge(filename);
        return declared_parameters();
      });
    }



    template <int dim>
    GmshMesh
    read_gmsh_mesh(const std::string   &filename,
                   const double         mesh_size,
                   const GeoParameters &parameters)
    {
      check_readable(filename);
      const bool        is_geo  = is_geo_file(filename);
      const std::string context = "read_gmsh_mesh('" + filename + "')";
      if (!is_geo && !parameters.empty())
        throw std::runtime_error(context +
                                 ": ONELAB parameters can only be set on a "
                                 ".geo file; a mesh file has nothing to set");
      if (mesh_size > 0 && parameters.count("h"))
        throw std::runtime_error(context +
                                 ": the parameter 'h' is the mesh size; "
                                 "give it once, as the mesh size");

      GmshSession session;
      return guarded(session, context, [&] {
        if (is_geo && mesh_size > 0)
          {
            gmsh::onelab::setNumber(mesh_size_parameter, {mesh_size});
            gmsh::option::setNumber("Mesh.MeshSizeMax", mesh_size);
          }
        for (const auto &[name, value] : parameters)
          gmsh::onelab::setNumber(parameter_prefix + name, {value});
        gmsh::merge(filename);
        if (!parameters.empty())
          {
            const std::vector<std::string> declared = declared_parameters();
            for (const auto &parameter : parameters)
              if (!std::binary_search(declared.begin(),
                                      declared.end(),
                                      parameter.first))
                throw std::runtime_error(
                  context + ": the file declares no ONELAB parameter '" +
                  parameter_prefix + parameter.first +
                  "'; the parameters it declares are: " + comma_list(declared));
          }
        if (is_geo)
          {
            std::vector<int> types;
            gmsh::model::mesh::getElementTypes(types, dim);
            if (types.empty()) // unless the file says "Mesh dim;" itself
              {
                const SilencedStdout silence;
                gmsh::model::mesh::generate(dim);
              }
          }
        GmshMesh mesh = read_model<dim>(filename);
        if (is_geo && mesh_size > 0)
          mesh.mesh_size = mesh_size;
        mesh.parameters = parameters;
        return mesh;
      });
    }



    GmshMesh
    mesh_cylinder(const Point<3>    &base_center,
                  const unsigned int axis,
                  const double       radius,
                  const double       length,
                  const double       spacing)
    {
      if (axis > 2)
        throw std::runtime_error("mesh_cylinder: axis must be 0, 1 or 2, not " +
                                 std::to_string(axis));
      if (!(radius > 0) || !(length > 0) || !(spacing > 0) ||
          !(spacing <= radius))
        throw std::runtime_error(
          "mesh_cylinder: need radius, length > 0 and 0 < spacing <= radius "
          "(got radius " +
          std::to_string(radius) + ", length " + std::to_string(length) +
          ", spacing " + std::to_string(spacing) + ")");

      // (e1, e2, axis) right-handed, so that extruded cells stay positive.
      Tensor<1, 3> e1, e2, ea;
      e1[(axis + 1) % 3]          = 1;
      e2[(axis + 2) % 3]          = 1;
      ea[axis]                    = 1;
      const unsigned int n_layers = std::max(1L, std::lround(length / spacing));

      const std::string context = "mesh_cylinder";
      GmshSession       session;
      return guarded(session, context, [&] {
        gmsh::model::add("spall_cylinder");
        const auto point = [&](const Point<3> &x) {
          return gmsh::model::geo::addPoint(x[0], x[1], x[2], spacing);
        };
        const int        center = point(base_center);
        std::vector<int> rim;
        for (unsigned int k = 0; k < 4; ++k)
          {
            const double phi = k * M_PI / 2;
            rim.push_back(
              point(Point<3>(base_center + radius * (std::cos(phi) * e1 +
                                                     std::sin(phi) * e2))));
          }
        std::vector<int> arcs;
        for (unsigned int k = 0; k < 4; ++k)
          arcs.push_back(
            gmsh::model::geo::addCircleArc(rim[k], center, rim[(k + 1) % 4]));
        const int loop = gmsh::model::geo::addCurveLoop(arcs);
        const int base = gmsh::model::geo::addPlaneSurface({loop});
        gmsh::model::geo::mesh::setRecombine(2, base);
        gmsh::vectorpair   extruded;
        const Tensor<1, 3> height = length * ea;
        gmsh::model::geo::extrude({{2, base}},
                                  height[0],
                                  height[1],
                                  height[2],
                                  extruded,
                                  {static_cast<int>(n_layers)},
                                  {},
                                  true);
        gmsh::model::geo::synchronize();
        // extruded = {top surface, volume, lateral surfaces...}
        gmsh::model::addPhysicalGroup(2, {base}, 1);
        gmsh::model::addPhysicalGroup(2, {extruded[0].second}, 2);

        // Frontal-Delaunay triangles recombined by Blossom. (The
        // quad-oriented Frontal-Delaunay, Mesh.Algorithm = 8, crashes in
        // gmsh 4.8.4's background mesh lookup.)
        gmsh::option::setNumber("Mesh.Algorithm", 6);
        gmsh::option::setNumber("Mesh.RecombinationAlgorithm", 1);
        gmsh::option::setNumber("Mesh.MeshSizeMax", spacing);
        {
          const SilencedStdout silence;
          gmsh::model::mesh::generate(3);
        }
        return read_model<3>(context);
      });
    }



#define SPALL_INSTANTIATE_GMSH_MESH(dim)                     \
  template GmshMesh read_gmsh_mesh<dim>(const std::string &, \
                                        double,              \
                                        const GeoParameters &);
    SPALL_INSTANTIATE(SPALL_INSTANTIATE_GMSH_MESH)
#undef SPALL_INSTANTIATE_GMSH_MESH
  } // namespace Mesh
} // namespace Spall
