#include <deal.II/base/tensor.h>

#include <spall/efg/mesh_particles.h>

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cfenv>
#include <cmath>
#include <cstdint>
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
  namespace EFG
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

      /** ONELAB parameter through which a .geo can receive mesh_size. */
      const std::string mesh_size_parameter = "Parameters/h";

      /**
       * The linear cells this reader knows, in gmsh's node numbering. The
       * faces list each face's vertices so that the face's normal
       * (b - a) x (d - a) points out of a positively oriented cell;
       * `reversed' is the node permutation that flips the orientation.
       */
      struct CellType
      {
        int                                    gmsh_type;
        const char                            *name;
        const char                            *plural;
        int                                    dim;
        unsigned int                           n_nodes;
        std::vector<std::vector<unsigned int>> faces;
        std::vector<unsigned int>              reversed;
        /** Measure of the reference cell per unit of the determinant that
         * orientation_problem() computes. */
        double reference_measure;
      };

      const std::vector<CellType> &
      cell_types()
      {
        static const std::vector<CellType> types = {
          {2,
           "triangle",
           "triangles",
           2,
           3,
           {{0, 1}, {1, 2}, {2, 0}},
           {0, 2, 1},
           0.5},
          {3,
           "quadrilateral",
           "quadrilaterals",
           2,
           4,
           {{0, 1}, {1, 2}, {2, 3}, {3, 0}},
           {0, 3, 2, 1},
           4.},
          {4,
           "tetrahedron",
           "tetrahedra",
           3,
           4,
           {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}},
           {0, 2, 1, 3},
           1. / 6.},
          {5,
           "hexahedron",
           "hexahedra",
           3,
           8,
           {{0, 3, 2, 1},
            {4, 5, 6, 7},
            {0, 1, 5, 4},
            {3, 7, 6, 2},
            {0, 4, 7, 3},
            {1, 2, 6, 5}},
           {0, 3, 2, 1, 4, 7, 6, 5},
           8.},
          {6,
           "prism",
           "prisms",
           3,
           6,
           {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {0, 3, 5, 2}, {1, 2, 5, 4}},
           {0, 2, 1, 3, 5, 4},
           1.},
          {7,
           "pyramid",
           "pyramids",
           3,
           5,
           {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}},
           {0, 3, 2, 1, 4},
           1. / 6.}};
        return types;
      }

      /** Index into cell_types(), or -1. */
      int
      find_cell_type(const int gmsh_type, const int dim)
      {
        const auto &types = cell_types();
        for (unsigned int i = 0; i < types.size(); ++i)
          if (types[i].gmsh_type == gmsh_type && types[i].dim == dim)
            return i;
        return -1;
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

      std::string
      format_point(const Point<3> &x, const int dim)
      {
        std::ostringstream out;
        out.precision(6);
        out << '(';
        for (int d = 0; d < dim; ++d)
          out << (d > 0 ? ", " : "") << x[d];
        out << ')';
        return out.str();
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
              gmsh::onelab::clear(mesh_size_parameter);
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
              gmsh::onelab::clear(mesh_size_parameter);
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

      /** Sorted node indices of a face; unused entries hold the maximum. */
      using FaceKey = std::array<unsigned int, 4>;

      struct FaceKeyHash
      {
        std::size_t
        operator()(const FaceKey &key) const
        {
          // splitmix64 finaliser of the four indices packed in two words.
          const auto mix = [](std::uint64_t z) {
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
            return z ^ (z >> 31);
          };
          const std::uint64_t a = (std::uint64_t(key[0]) << 32) | key[1];
          const std::uint64_t b = (std::uint64_t(key[2]) << 32) | key[3];
          return mix(a ^ mix(b));
        }
      };

      FaceKey
      make_key(const unsigned int *nodes, const unsigned int n)
      {
        FaceKey key;
        key.fill(std::numeric_limits<unsigned int>::max());
        for (unsigned int i = 0; i < n && i < 4; ++i) // insertion sort
          {
            unsigned int j = i;
            for (; j > 0 && key[j - 1] > nodes[i]; --j)
              key[j] = key[j - 1];
            key[j] = nodes[i];
          }
        return key;
      }

      /** The cells of a gmsh model, with what the particles need. */
      struct MeshCells
      {
        std::vector<Point<3>>     nodes;
        std::vector<int>          type;       // index into cell_types()
        std::vector<unsigned int> node_start; // CSR into cell_nodes
        std::vector<unsigned int> cell_nodes;
        std::vector<std::size_t>  gmsh_tag;
        std::vector<unsigned int> material_id;
        /** Boundary id of each (dim-1) element in a physical group. */
        std::unordered_map<FaceKey, unsigned int, FaceKeyHash> boundary_id;

        unsigned int
        n_cells() const
        {
          return type.size();
        }
      };

      /** Jacobian d x / d xi of a quadrilateral, hexahedron or prism at the
       * reference point @p xi (gmsh's reference cells). */
      Tensor<2, 3>
      jacobian(const CellType &type, const Point<3> *x, const Point<3> &xi)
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
            for (unsigned int n = 0; n < type.n_nodes; ++n)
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
      orientation(const CellType &type, const Point<3> *x, std::string &problem)
      {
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
              n_corners = type.n_nodes;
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
        for (unsigned int i = 0; i < type.n_nodes; ++i)
          for (unsigned int j = i + 1; j < type.n_nodes; ++j)
            diameter = std::max(diameter, (x[i] - x[j]).norm());
        if (!(diameter > 0))
          {
            problem = "is degenerate (all its nodes coincide)";
            return 0;
          }
        const double scale =
          type.reference_measure / std::pow(diameter, type.dim);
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

      /**
       * Reads the cells of dimension dim from the current gmsh model.
       */
      template <int dim>
      MeshCells
      read_model(const std::string &source)
      {
        const std::string where = "'" + source + "'";
        for (int d = dim + 1; d <= 3; ++d)
          {
            std::vector<int> types;
            gmsh::model::mesh::getElementTypes(types, d);
            if (!types.empty())
              throw std::runtime_error(
                where + " has " + std::to_string(d) +
                "-dimensional elements; particles_from_mesh<" +
                std::to_string(dim) + "> needs a mesh of dimension " +
                std::to_string(dim));
          }

        MeshCells cells;

        // Nodes, and a map from gmsh node tags to our indices.
        std::vector<std::size_t> node_tags;
        std::vector<double>      coordinates, parametric;
        gmsh::model::mesh::getNodes(
          node_tags, coordinates, parametric, -1, -1, false, false);
        cells.nodes.resize(node_tags.size());
        for (unsigned int i = 0; i < node_tags.size(); ++i)
          cells.nodes[i] = Point<3>(coordinates[3 * i],
                                    coordinates[3 * i + 1],
                                    coordinates[3 * i + 2]);
        const std::size_t max_tag =
          node_tags.empty()
            ? 0
            : *std::max_element(node_tags.begin(), node_tags.end());
        constexpr unsigned int no_node = std::numeric_limits<unsigned>::max();
        std::vector<unsigned int>                     dense_index;
        std::unordered_map<std::size_t, unsigned int> sparse_index;
        const bool dense = max_tag <= 4 * node_tags.size() + 1024;
        if (dense)
          {
            dense_index.assign(max_tag + 1, no_node);
            for (unsigned int i = 0; i < node_tags.size(); ++i)
              dense_index[node_tags[i]] = i;
          }
        else
          for (unsigned int i = 0; i < node_tags.size(); ++i)
            sparse_index[node_tags[i]] = i;
        const auto node_index = [&](const std::size_t tag) {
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
        };

        const auto smallest_physical_tag = [](const int d, const int tag) {
          std::vector<int> physical_tags;
          gmsh::model::getPhysicalGroupsForEntity(d, tag, physical_tags);
          return physical_tags.empty()
                   ? -1
                   : *std::min_element(physical_tags.begin(),
                                       physical_tags.end());
        };

        gmsh::vectorpair physical_groups;
        gmsh::model::getPhysicalGroups(physical_groups, dim);
        const bool only_physical = !physical_groups.empty();

        gmsh::vectorpair entities;
        gmsh::model::getEntities(entities, dim);
        cells.node_start.push_back(0);
        for (const auto &entity : entities)
          {
            const int physical = smallest_physical_tag(dim, entity.second);
            if (only_physical && physical < 0)
              continue;
            const unsigned int material = physical < 0 ? 0 : physical;

            std::vector<int>                      types;
            std::vector<std::vector<std::size_t>> element_tags, element_nodes;
            gmsh::model::mesh::getElements(
              types, element_tags, element_nodes, dim, entity.second);

            const unsigned int first_cell     = cells.n_cells();
            unsigned int       n_positive     = 0;
            std::size_t        first_negative = 0;
            for (unsigned int t = 0; t < types.size(); ++t)
              {
                const int type_index = find_cell_type(types[t], dim);
                if (type_index < 0)
                  throw std::runtime_error(
                    where + " contains elements of type '" +
                    gmsh_type_name(types[t]) + "' (gmsh type " +
                    std::to_string(types[t]) + "), which particles_from_mesh<" +
                    std::to_string(dim) +
                    "> does not support; it reads linear " +
                    (dim == 2 ? "triangles and quadrilaterals"
                              : "tetrahedra, hexahedra, prisms and pyramids"));
                const CellType    &type = cell_types()[type_index];
                const unsigned int n    = type.n_nodes;
                for (unsigned int e = 0; e < element_tags[t].size(); ++e)
                  {
                    std::array<Point<3>, 8>     x;
                    std::array<unsigned int, 8> local;
                    for (unsigned int k = 0; k < n; ++k)
                      {
                        local[k] = node_index(element_nodes[t][n * e + k]);
                        x[k]     = cells.nodes[local[k]];
                      }
                    std::string problem;
                    const int   sign = orientation(type, x.data(), problem);
                    if (sign == 0)
                      throw std::runtime_error(
                        where + ": element " +
                        std::to_string(element_tags[t][e]) + " (" + type.name +
                        ", centroid " +
                        format_point(vertex_mean(x.data(), n), dim) + ") " +
                        problem);
                    if (sign > 0)
                      ++n_positive;
                    else if (first_negative == 0)
                      first_negative = element_tags[t][e];
                    cells.type.push_back(type_index);
                    cells.cell_nodes.insert(cells.cell_nodes.end(),
                                            local.begin(),
                                            local.begin() + n);
                    cells.node_start.push_back(cells.cell_nodes.size());
                    cells.gmsh_tag.push_back(element_tags[t][e]);
                    cells.material_id.push_back(material);
                  }
              }

            if (first_negative != 0 && n_positive > 0)
              {
                const unsigned int c =
                  std::find(cells.gmsh_tag.begin() + first_cell,
                            cells.gmsh_tag.end(),
                            first_negative) -
                  cells.gmsh_tag.begin();
                const unsigned int n =
                  cells.node_start[c + 1] - cells.node_start[c];
                std::array<Point<3>, 8> x;
                for (unsigned int k = 0; k < n; ++k)
                  x[k] = cells.nodes[cells.cell_nodes[cells.node_start[c] + k]];
                throw std::runtime_error(
                  where + ": element " + std::to_string(first_negative) + " (" +
                  cell_types()[cells.type[c]].name + ", centroid " +
                  format_point(vertex_mean(x.data(), n), dim) +
                  ") is inverted (negative Jacobian determinant, unlike " +
                  std::to_string(n_positive) + " of the " +
                  std::to_string(cells.n_cells() - first_cell) +
                  " elements of its gmsh entity)");
              }
            if (first_negative != 0) // the whole entity is mirrored
              for (unsigned int c = first_cell; c < cells.n_cells(); ++c)
                {
                  const CellType &type = cell_types()[cells.type[c]];
                  unsigned int   *v    = &cells.cell_nodes[cells.node_start[c]];
                  std::array<unsigned int, 8> old;
                  std::copy(v, v + type.n_nodes, old.begin());
                  for (unsigned int k = 0; k < type.n_nodes; ++k)
                    v[k] = old[type.reversed[k]];
                }
          }
        if (cells.n_cells() == 0)
          throw std::runtime_error(
            where + " has no elements of dimension " + std::to_string(dim) +
            (only_physical ? " in a physical group" : ""));

        if (dim == 2)
          {
            const double big = std::numeric_limits<double>::max();
            Point<3>     low(big, big, big), high(-big, -big, -big);
            for (const unsigned int i : cells.cell_nodes)
              for (unsigned int d = 0; d < 3; ++d)
                {
                  low[d]  = std::min(low[d], cells.nodes[i][d]);
                  high[d] = std::max(high[d], cells.nodes[i][d]);
                }
            const double extent = std::max(high[0] - low[0], high[1] - low[1]);
            if (high[2] - low[2] > 1e-10 * extent)
              throw std::runtime_error(
                where +
                ": the 2D mesh does not lie in a plane z = const (z "
                "ranges over [" +
                std::to_string(low[2]) + ", " + std::to_string(high[2]) + "])");
          }

        // Boundary ids from the physical groups of (dim-1) entities.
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
                    const auto    it  = cells.boundary_id.find(key);
                    if (it == cells.boundary_id.end())
                      cells.boundary_id.emplace(key, physical);
                    else
                      it->second = std::min<unsigned int>(it->second, physical);
                  }
              }
          }
        return cells;
      }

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
       * outward order of faces in CellType, with @p n_points Gauss points
       * per direction.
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
      build_cloud(const MeshCells   &cells,
                  const unsigned int n_points,
                  const std::string &source)
      {
        check_face_quadrature_points(n_points);
        constexpr unsigned int none  = std::numeric_limits<unsigned>::max();
        const std::string      where = "'" + source + "'";

        // A slot is a (cell, local face) pair; slots are numbered cell by
        // cell. Matching slots by their sorted node indices (a sort rather
        // than a hash map, for memory locality) finds the shared faces.
        std::vector<unsigned int> slot_start    = {0};
        std::size_t               n_face_points = 0;
        for (unsigned int c = 0; c < cells.n_cells(); ++c)
          {
            const CellType &type = cell_types()[cells.type[c]];
            slot_start.push_back(slot_start.back() + type.faces.size());
            for (const auto &local : type.faces)
              n_face_points += n_face_rule_points(local.size(), n_points);
          }
        const unsigned int n_slots = slot_start.back();

        const auto face_vertices = [&](const unsigned int               c,
                                       const std::vector<unsigned int> &local,
                                       std::array<unsigned int, 4> &vertex) {
          const unsigned int *nodes = &cells.cell_nodes[cells.node_start[c]];
          for (unsigned int k = 0; k < local.size(); ++k)
            vertex[k] = nodes[local[k]];
        };

        std::vector<std::pair<FaceKey, unsigned int>> keys;
        std::vector<unsigned int>                     slot_cell(n_slots);
        keys.reserve(n_slots);
        for (unsigned int c = 0; c < cells.n_cells(); ++c)
          {
            const CellType &type = cell_types()[cells.type[c]];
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
            cell_types()[cells.type[c]].faces[slot - slot_start[c]];
          std::array<unsigned int, 4>     vertex;
          std::array<const Point<3> *, 4> x;
          face_vertices(c, local, vertex);
          for (unsigned int k = 0; k < local.size(); ++k)
            x[k] = &cells.nodes[vertex[k]];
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
                const auto it = cells.boundary_id.find(keys[i].first);
                boundary[a]   = it == cells.boundary_id.end() ? 0 : it->second;
              }
            else if (j - i == 2)
              {
                const unsigned int b = keys[i + 1].second;
                // In a conforming mesh the neighbour sees the face reversed.
                if (!(area_vector(a) * area_vector(b) < 0))
                  throw std::runtime_error(
                    where + ": elements " +
                    std::to_string(cells.gmsh_tag[slot_cell[a]]) + " and " +
                    std::to_string(cells.gmsh_tag[slot_cell[b]]) +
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
                    std::to_string(cells.gmsh_tag[slot_cell[keys[k].second]]);
                throw std::runtime_error(
                  where + ": elements " + tags +
                  " share one face (duplicated or overlapping elements)");
              }
            i = j;
          }
        std::vector<std::pair<FaceKey, unsigned int>>().swap(keys);

        ParticleCloud<dim> cloud;
        cloud.position.reserve(cells.n_cells());
        cloud.cell_measure.reserve(cells.n_cells());
        cloud.spacing.reserve(cells.n_cells());
        cloud.material_id.reserve(cells.n_cells());
        cloud.face_start.reserve(cells.n_cells() + 1);
        cloud.face_point.reserve(n_face_points);
        cloud.face_weighted_normal.reserve(n_face_points);
        cloud.face_boundary_id.reserve(n_face_points);

        // Where the points of each slot start in the cloud's face arrays.
        std::vector<unsigned int>   slot_offset(n_slots);
        std::vector<Point<dim>>     points, exact_points;
        std::vector<Tensor<1, dim>> normals, exact_normals;
        for (unsigned int c = 0; c < cells.n_cells(); ++c)
          {
            const CellType     &type  = cell_types()[cells.type[c]];
            const unsigned int *nodes = &cells.cell_nodes[cells.node_start[c]];
            std::array<Point<3>, 8> x;
            for (unsigned int k = 0; k < type.n_nodes; ++k)
              x[k] = cells.nodes[nodes[k]];

            cloud.add_particle(Point<dim>(), 0, 0, cells.material_id[c]);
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
            const Point<dim> x0 =
              project<dim>(vertex_mean(x.data(), type.n_nodes));
            double measure = 0;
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
      summary(const MeshCells &cells, const unsigned int n_points)
      {
        std::map<int, unsigned int> count;
        for (const int t : cells.type)
          ++count[t];
        std::ostringstream out;
        out << cells.n_cells() << " particles, one per element (";
        bool first = true;
        for (const auto &c : count)
          {
            out << (first ? "" : ", ") << c.second << ' '
                << (c.second == 1 ? cell_types()[c.first].name
                                  : cell_types()[c.first].plural);
            first = false;
          }
        out << "), " << n_points << " face Gauss point"
            << (n_points == 1 ? "" : "s") << " per direction";
        return out.str();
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



    template <int dim>
    ParticleCloud<dim>
    particles_from_mesh(const std::string         &filename,
                        const MeshParticleOptions &options)
    {
      check_face_quadrature_points(options.face_quadrature_points);
      {
        std::ifstream file(filename);
        if (!file)
          throw std::runtime_error("particles_from_mesh: cannot open mesh "
                                   "file '" +
                                   filename + "'");
      }
      const bool is_geo =
        ends_with(filename, ".geo") || ends_with(filename, ".geo_unrolled");
      const std::string context = "particles_from_mesh('" + filename + "')";

      MeshCells cells;
      {
        GmshSession session;
        cells = guarded(session, context, [&] {
          if (is_geo && options.mesh_size > 0)
            {
              gmsh::onelab::setNumber(mesh_size_parameter, {options.mesh_size});
              gmsh::option::setNumber("Mesh.MeshSizeMax", options.mesh_size);
            }
          gmsh::merge(filename);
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
          return read_model<dim>(filename);
        });
      }
      ParticleCloud<dim> cloud =
        build_cloud<dim>(cells, options.face_quadrature_points, filename);
      std::ostringstream description;
      description << summary(cells, options.face_quadrature_points)
                  << ", from '" << filename << "'";
      if (is_geo && options.mesh_size > 0)
        description << " meshed with size " << options.mesh_size << " m";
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

      // (e1, e2, axis) right-handed, so that extruded cells stay positive.
      Tensor<1, 3> e1, e2, ea;
      e1[(axis + 1) % 3]          = 1;
      e2[(axis + 2) % 3]          = 1;
      ea[axis]                    = 1;
      const unsigned int n_layers = std::max(1L, std::lround(length / spacing));

      const std::string context = "particles_in_cylinder";
      MeshCells         cells;
      {
        GmshSession session;
        cells = guarded(session, context, [&] {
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

      ParticleCloud<3> cloud =
        build_cloud<3>(cells, face_quadrature_points, context);
      double volume = 0;
      for (const double v : cloud.cell_measure)
        volume += v;
      const double       exact = M_PI * radius * radius * length;
      std::ostringstream description;
      description << summary(cells, face_quadrature_points)
                  << ", in a cylinder of radius " << radius << " m and length "
                  << length << " m along axis " << axis << " from "
                  << format_point(base_center, 3) << ", spacing " << spacing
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
