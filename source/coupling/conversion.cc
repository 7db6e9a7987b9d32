#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <spall/base/config.h>
#include <spall/base/input_error.h>
#include <spall/coupling/conversion.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

namespace Spall
{
  namespace Coupling
  {
    using namespace dealii;

    void
    Parameters::declare_parameters(ParameterHandler &prm)
    {
      const auto point = Patterns::List(Patterns::Double(), 2, 3);
      prm.enter_subsection("Coupling");
      {
        prm.declare_entry("Zone shape",
                          "box",
                          Patterns::Selection("box|cylinder|sphere"),
                          "Shape of the EFG zone for Discretization = "
                          "coupled: the cells whose centroid lies inside "
                          "become particles. 'cylinder' is 3D only (in the "
                          "axisymmetric section the zone around the axis "
                          "is a box in r-z); 'sphere' (a disc in 2D) has "
                          "its centre at Zone base center and the radius "
                          "Zone radius.");
        prm.declare_entry("Zone lower corner",
                          "0, 0, 0",
                          point,
                          "Lower corner of a box zone. Units: m.");
        prm.declare_entry("Zone upper corner",
                          "0, 0, 0",
                          point,
                          "Upper corner of a box zone. Units: m.");
        prm.declare_entry("Zone base center",
                          "0, 0, 0",
                          point,
                          "Centre of the base of a cylinder zone, or the "
                          "centre of a sphere zone. Units: m.");
        prm.declare_entry("Zone axis",
                          "z",
                          Patterns::Selection("x|y|z"),
                          "Axis of a cylinder zone.");
        prm.declare_entry("Zone radius",
                          "0",
                          Patterns::Double(0),
                          "Radius of a cylinder or sphere zone. Units: m.");
        prm.declare_entry("Zone length",
                          "0",
                          Patterns::Double(0),
                          "Length of a cylinder zone along its axis. "
                          "Units: m.");
        prm.declare_entry("Overlap width",
                          "0",
                          Patterns::Double(0),
                          "Width of the overlap band at the edge of the EFG "
                          "zone, covered by both discretisations, where the "
                          "bridging-domain weights blend them. 0 means two "
                          "particle support radii: 2 x EFG/Dilation x the "
                          "mean size of the zone cells at the interface "
                          "(doc/design.md §5; with Particles per cell edge "
                          "k, 2k support radii of the particles). Units: "
                          "m.");
        prm.declare_entry(
          "Weight profile",
          "layers",
          Patterns::Selection("layers|depth"),
          "How the bridging-domain weight alpha, constant on each cell, "
          "falls across the overlap band. 'layers': by the cell's layer, "
          "counted in cells from the far field (a zone cell that shares a "
          "vertex with a far-field cell is in layer 0, one that shares a "
          "vertex with layer k in layer k + 1), alpha = 1 - (k + 1/2) h / w "
          "with h the mean size of the zone cells at the interface and w "
          "the Overlap width: the weight jumps only between layers, so on "
          "a staircase interface (a curved zone cut from a hex mesh) the "
          "ties stay as few as on a plane one. 'depth': alpha = 1 - d / w "
          "with d the distance of the cell's centre to the interface; on a "
          "staircase every cell has its own weight, the ties sit on almost "
          "every face of the band and over-constrain it (doc/coupling.md, "
          "'Oblique, shear and curved'). On a plane interface of a "
          "structured mesh the two are the same.");
        prm.declare_entry(
          "Tie rows",
          "face mean",
          Patterns::Selection("face mean|face points"),
          "How the two velocity fields are tied on each particle-cell face "
          "across which the weight jumps. 'face mean': one constraint per "
          "face and component, the mean of v_FE - v_EFG over the face's "
          "points (EFG/Face quadrature points per direction): a piecewise "
          "constant multiplier, which is the patch test's, so the patch "
          "test stays exact on flat faces, and the ties are as many as the "
          "faces whatever the face rule. 'face points': one constraint per "
          "face point; with 2 points per direction they are 2 (2D) or 4 "
          "(3D) per face and lock the band (doc/coupling.md, 'Oblique, "
          "shear and curved').");
        prm.declare_entry(
          "Particles per cell edge",
          "1",
          Patterns::Integer(1, 8),
          "How many particles a converted zone cell becomes along each of "
          "its edges: k^dim particles, the cell's reference cube cut into "
          "k^dim equal parts, each a particle with its own faces (the "
          "smoothed-gradient cells). So a far field k times coarser than "
          "the particles meets the zone at the interface; the band's FE "
          "cells are the coarse ones. With Geometry/Region = box the FE "
          "mesh of a coupled run has cells of k x Geometry/Particle spacing "
          "(the particles keep the spacing, as in Discretization = efg); "
          "with Region = mesh the mesh is the far field's and the zone's "
          "particles are k times finer. 1: one particle per cell.");
      }
      prm.leave_subsection();
    }



    void
    Parameters::parse_parameters(ParameterHandler &prm, const unsigned int dim)
    {
      prm.enter_subsection("Coupling");
      auto get_point = [&](const std::string &entry) {
        std::vector<double> x;
        for (const auto &s : Utilities::split_string_list(prm.get(entry), ','))
          x.push_back(Utilities::string_to_double(s));
        if (x.size() < dim)
          throw InputError("Coupling/" + entry,
                           "needs " + std::to_string(dim) + " coordinates");
        x.resize(dim);
        return x;
      };
      const std::string shape_name = prm.get("Zone shape");
      shape                        = shape_name == "box"        ? Shape::box
                                     : shape_name == "cylinder" ? Shape::cylinder
                                                                : Shape::sphere;
      lower_corner                 = get_point("Zone lower corner");
      upper_corner                 = get_point("Zone upper corner");
      base_center                  = get_point("Zone base center");
      axis                         = prm.get("Zone axis")[0] - 'x';
      radius                       = prm.get_double("Zone radius");
      length                       = prm.get_double("Zone length");
      overlap_width                = prm.get_double("Overlap width");
      tie_rows       = prm.get("Tie rows") == "face mean" ? TieRows::face_mean
                                                          : TieRows::face_points;
      weight_profile = prm.get("Weight profile") == "layers"
                         ? WeightProfile::layers
                         : WeightProfile::depth;
      particles_per_edge = prm.get_integer("Particles per cell edge");
      prm.leave_subsection();
      if (shape == Shape::box)
        {
          for (unsigned int d = 0; d < dim; ++d)
            if (!(upper_corner[d] > lower_corner[d]))
              throw InputError("Coupling/Zone upper corner",
                               "must be above the lower corner in every "
                               "coordinate");
        }
      else if (shape == Shape::sphere)
        {
          if (!(radius > 0))
            throw InputError("Coupling/Zone radius",
                             "a sphere zone needs a positive Zone radius");
        }
      else
        {
          if (dim != 3)
            throw InputError("Coupling/Zone shape",
                             "a cylinder zone needs Dimension = 3; use a box "
                             "(in r-z for the axisymmetric section)");
          if (!(radius > 0) || !(length > 0))
            throw InputError("Coupling/Zone radius",
                             "a cylinder zone needs a positive Zone radius "
                             "and Zone length");
        }
    }



    template <int dim>
    Zone<dim>::Zone(const Parameters &parameters)
      : parameters(parameters)
      , interface(n_parts(), false)
      , part_offset(n_parts(), 0.0)
    {}



    template <int dim>
    unsigned int
    Zone<dim>::n_parts() const
    {
      switch (parameters.shape)
        {
          case Parameters::Shape::box:
            return 2 * dim;
          case Parameters::Shape::cylinder:
            return 3;
          default:
            return 1;
        }
    }



    template <int dim>
    double
    Zone<dim>::signed_distance(const Point<dim> &x) const
    {
      double d = std::numeric_limits<double>::infinity();
      for (unsigned int part = 0; part < n_parts(); ++part)
        d = std::min(d, distance_to_part(x, part));
      return d;
    }



    template <int dim>
    double
    Zone<dim>::distance_to_part(const Point<dim>  &x,
                                const unsigned int part) const
    {
      const auto &p = parameters;
      if (p.shape == Parameters::Shape::box)
        {
          const unsigned int d = part / 2;
          return part % 2 == 0 ? x[d] - p.lower_corner[d]
                               : p.upper_corner[d] - x[d];
        }
      if (p.shape == Parameters::Shape::sphere)
        {
          double r2 = 0;
          for (unsigned int d = 0; d < dim; ++d)
            r2 += (x[d] - p.base_center[d]) * (x[d] - p.base_center[d]);
          return p.radius - std::sqrt(r2);
        }
      // Cylinder (3D): signed distances, positive inside.
      const double s = x[p.axis] - p.base_center[p.axis];
      if (part == 1)
        return s;
      if (part == 2)
        return p.length - s;
      double r2 = 0;
      for (unsigned int d = 0; d < dim; ++d)
        if (d != p.axis)
          r2 += (x[d] - p.base_center[d]) * (x[d] - p.base_center[d]);
      return p.radius - std::sqrt(r2);
    }



    template <int dim>
    double
    Zone<dim>::depth(const Point<dim> &x) const
    {
      double d = std::numeric_limits<double>::infinity();
      for (unsigned int part = 0; part < n_parts(); ++part)
        if (interface[part])
          d = std::min(d, distance_to_part(x, part) - part_offset[part]);
      return d;
    }



    template <int dim>
    double
    Conversion<dim>::fe_weight(const Point<dim> &x) const
    {
      if (!zone->contains(x))
        return 1.0;
      // The band cells by the first coordinate of their centres; a centre
      // recomputed from the same vertices matches to round-off.
      const double tolerance = 1e-9 * overlap_width;
      auto         k         = std::lower_bound(band_cell_weight.begin(),
                                band_cell_weight.end(),
                                x[0] - tolerance,
                                [](const std::pair<Point<dim>, double> &a,
                                   const double b) { return a.first[0] < b; });
      for (; k != band_cell_weight.end() && k->first[0] <= x[0] + tolerance;
           ++k)
        if (k->first.distance(x) <= tolerance)
          return k->second;
      // Not a band cell's centre: a deeper zone cell (no FE left there).
      return 0.0;
    }



    template <int dim>
    Warnings
    Conversion<dim>::plausibility_warnings() const
    {
      // Above half, more of the zone is covered twice than is particles
      // alone.
      constexpr double largest_fraction = 0.5;
      const double     fraction         = band_fraction;
      Warnings         warnings;
      if (fraction <= largest_fraction)
        return warnings;
      std::ostringstream message;
      message << std::setprecision(3) << "the overlap band, " << overlap_width
              << " m wide (" << n_band_cells << " of the zone's "
              << n_zone_cells << " cells), takes " << 100 * fraction
              << " % of the EFG zone's volume, where at most "
              << 100 * largest_fraction
              << " % is usual: most of the zone is then covered twice and "
                 "little of it is particles alone. Enlarge the zone so that "
                 "it reaches a band width beyond the region the particles "
                 "must resolve, or set a narrower Coupling/Overlap width "
                 "(its default is 2 x EFG/Dilation x the zone's cell size "
                 "at the interface)";
      warnings.emplace_back("Coupling/Overlap width", message.str());
      return warnings;
    }



    namespace
    {
      /**
       * One particle for @p cell: faces from FEFaceValues with
       * @p n_face_points Gauss points per direction, measure from the
       * divergence theorem over those points (equal to the cell volume to
       * round-off for trilinear cells with 2 or more points), centroid from
       * a volume quadrature. @p face_id gives the boundary id of each face.
       */
      template <int dim, typename Iterator, typename FaceId>
      void
      add_cell_particle(const Iterator          &cell,
                        FEFaceValues<dim>       &face_values,
                        FEValues<dim>           &cell_values,
                        const FaceId            &face_id,
                        EFG::ParticleCloud<dim> &cloud)
      {
        cell_values.reinit(cell);
        double           volume = 0;
        Tensor<1, dim>   moment;
        const Point<dim> x0 = cell->vertex(0);
        for (unsigned int q = 0; q < cell_values.n_quadrature_points; ++q)
          {
            volume += cell_values.JxW(q);
            moment +=
              cell_values.JxW(q) * (cell_values.quadrature_point(q) - x0);
          }
        cloud.add_particle(x0 + moment / volume,
                           0.0,
                           std::pow(volume, 1.0 / dim),
                           cell->material_id());
        double measure = 0;
        for (const unsigned int f : cell->face_indices())
          {
            face_values.reinit(cell, f);
            const unsigned int id = face_id(f);
            for (unsigned int q = 0; q < face_values.n_quadrature_points; ++q)
              {
                const Tensor<1, dim> wn =
                  face_values.JxW(q) * face_values.normal_vector(q);
                cloud.add_face_point(face_values.quadrature_point(q), wn, id);
                measure += (face_values.quadrature_point(q) - x0) * wn;
              }
          }
        cloud.cell_measure.back() = measure / dim;
      }



      /**
       * The Q1 map of @p vertices (lexicographic, as deal.II orders a
       * hypercube's) at the reference point @p xi of [0, 1]^dim: the point
       * and the Jacobian dx/dxi.
       */
      template <int dim>
      std::pair<Point<dim>, Tensor<2, dim>>
      q1_map(const std::array<Point<dim>, GeometryInfo<dim>::vertices_per_cell>
                              &vertices,
             const Point<dim> &xi)
      {
        Point<dim>     x;
        Tensor<2, dim> J;
        for (unsigned int v = 0; v < vertices.size(); ++v)
          {
            double         N = 1;
            Tensor<1, dim> dN;
            for (unsigned int e = 0; e < dim; ++e)
              dN[e] = 1;
            for (unsigned int d = 0; d < dim; ++d)
              {
                const bool   upper = (v >> d) & 1;
                const double f     = upper ? xi[d] : 1 - xi[d];
                N *= f;
                for (unsigned int e = 0; e < dim; ++e)
                  dN[e] *= (e == d) ? (upper ? 1.0 : -1.0) : f;
              }
            for (unsigned int i = 0; i < dim; ++i)
              {
                x[i] += N * vertices[v][i];
                for (unsigned int e = 0; e < dim; ++e)
                  J[i][e] += vertices[v][i] * dN[e];
              }
          }
        return {x, J};
      }



      /**
       * The points and outward weighted normals (JxW n) of the face of
       * sub-cube @p index (of the k^dim of the reference cube, k =
       * @p per_edge) normal to reference direction @p e on @p side (0: low,
       * 1: high), mapped by the Q1 map of @p vertices, with @p face_rule
       * per direction.
       */
      template <int dim>
      std::vector<std::pair<Point<dim>, Tensor<1, dim>>>
      sub_face_points(
        const std::array<Point<dim>, GeometryInfo<dim>::vertices_per_cell>
                                            &vertices,
        const unsigned int                   per_edge,
        const std::array<unsigned int, dim> &index,
        const unsigned int                   e,
        const unsigned int                   side,
        const Quadrature<1>                 &face_rule)
      {
        const double                                       k = per_edge;
        const unsigned int                                 m = face_rule.size();
        std::vector<std::pair<Point<dim>, Tensor<1, dim>>> points;
        for (unsigned int q = 0; q < Utilities::pow(m, dim - 1); ++q)
          {
            Point<dim> xi;
            double     w = 1;
            for (unsigned int d = 0, rest = q; d < dim; ++d)
              if (d == e)
                xi[d] = (index[e] + side) / k;
              else
                {
                  const unsigned int j = rest % m;
                  rest /= m;
                  xi[d] = (index[d] + face_rule.point(j)[0]) / k;
                  w *= face_rule.weight(j) / k;
                }
            const auto [x, J] = q1_map(vertices, xi);
            // Outward weighted normal: +-(cofactor of J) e_e.
            const Tensor<2, dim> cofactor =
              determinant(J) * transpose(invert(J));
            Tensor<1, dim> wn;
            for (unsigned int i = 0; i < dim; ++i)
              wn[i] = (side == 1 ? w : -w) * cofactor[i][e];
            points.emplace_back(x, wn);
          }
        return points;
      }



      /**
       * The face points of face @p f of @p cell as the k^dim particles of
       * the cell see it (k = @p per_edge): those of its k^(dim-1) sub-faces.
       */
      template <int dim, typename Iterator>
      std::vector<std::pair<Point<dim>, Tensor<1, dim>>>
      cell_face_points(const Iterator    &cell,
                       const unsigned int f,
                       const unsigned int per_edge,
                       const unsigned int n_face_points)
      {
        constexpr unsigned int     nv = GeometryInfo<dim>::vertices_per_cell;
        std::array<Point<dim>, nv> vertices;
        for (unsigned int v = 0; v < nv; ++v)
          vertices[v] = cell->vertex(v);
        const QGauss<1>    face_rule(std::max(1u, n_face_points));
        const unsigned int e = f / 2, side = f % 2;
        std::vector<std::pair<Point<dim>, Tensor<1, dim>>> all;
        for (unsigned int s = 0; s < Utilities::pow(per_edge, dim - 1); ++s)
          {
            std::array<unsigned int, dim> index;
            for (unsigned int d = 0, rest = s; d < dim; ++d)
              if (d == e)
                index[d] = side == 0 ? 0 : per_edge - 1;
              else
                {
                  index[d] = rest % per_edge;
                  rest /= per_edge;
                }
            const auto points = sub_face_points<dim>(
              vertices, per_edge, index, e, side, face_rule);
            all.insert(all.end(), points.begin(), points.end());
          }
        return all;
      }



      /**
       * The k^dim particles of @p cell (k = @p per_edge): its reference
       * cube cut into k^dim equal sub-cubes, each a particle at the
       * centroid of its image (2 Gauss points per direction), with the
       * faces of its image (@p n_face_points Gauss points per direction)
       * and the measure from the divergence theorem over them, as
       * add_cell_particle() makes one. A sub-cube's face on the cell's face
       * f gets @p face_id(f), the others are interior faces.
       */
      template <int dim, typename Iterator, typename FaceId>
      void
      add_cell_particles(const Iterator          &cell,
                         const unsigned int       per_edge,
                         const unsigned int       n_face_points,
                         const FaceId            &face_id,
                         EFG::ParticleCloud<dim> &cloud)
      {
        constexpr unsigned int     nv = GeometryInfo<dim>::vertices_per_cell;
        std::array<Point<dim>, nv> vertices;
        for (unsigned int v = 0; v < nv; ++v)
          vertices[v] = cell->vertex(v);
        const double     k = per_edge;
        const QGauss<1>  volume_rule(2), face_rule(std::max(1u, n_face_points));
        const Point<dim> x0      = vertices[0];
        const unsigned int n_sub = Utilities::pow(per_edge, dim);
        for (unsigned int s = 0; s < n_sub; ++s)
          {
            std::array<unsigned int, dim> index;
            for (unsigned int d = 0, rest = s; d < dim; ++d, rest /= per_edge)
              index[d] = rest % per_edge;
            // Volume and centroid of the sub-cube's image.
            double         volume = 0;
            Tensor<1, dim> moment;
            for (unsigned int q = 0; q < Utilities::pow(2u, dim); ++q)
              {
                Point<dim> xi;
                double     w = 1;
                for (unsigned int d = 0; d < dim; ++d)
                  {
                    const unsigned int j = (q >> d) & 1;
                    xi[d] = (index[d] + volume_rule.point(j)[0]) / k;
                    w *= volume_rule.weight(j) / k;
                  }
                const auto [x, J] = q1_map(vertices, xi);
                const double dV   = determinant(J) * w;
                volume += dV;
                moment += dV * (x - x0);
              }
            cloud.add_particle(x0 + moment / volume,
                               0.0,
                               std::pow(volume, 1.0 / dim),
                               cell->material_id());
            // Its faces: normal e, side 0 (xi_e low) or 1 (high).
            double measure = 0;
            for (unsigned int e = 0; e < dim; ++e)
              for (unsigned int side = 0; side < 2; ++side)
                {
                  const unsigned int plane = index[e] + side;
                  const unsigned int id    = plane == 0 ? face_id(2 * e)
                                             : plane == per_edge
                                               ? face_id(2 * e + 1)
                                               : EFG::interior_face;
                  for (const auto &[x, wn] : sub_face_points<dim>(
                         vertices, per_edge, index, e, side, face_rule))
                    {
                      cloud.add_face_point(x, wn, id);
                      measure += (x - x0) * wn;
                    }
                }
            cloud.cell_measure.back() = measure / dim;
          }
      }
    } // namespace



    template <int dim>
    Conversion<dim>
    convert_zone(const Triangulation<dim> &mesh,
                 const Parameters         &parameters,
                 const double              default_width,
                 const unsigned int        face_quadrature_points)
    {
      Conversion<dim> result;
      result.tie_rows = parameters.tie_rows;
      result.coupling_face_start.push_back(0);
      result.zone     = std::make_unique<Zone<dim>>(parameters);
      Zone<dim> &zone = *result.zone;

      std::vector<bool> in_zone(mesh.n_active_cells(), false);
      unsigned int      n_zone = 0;
      for (const auto &cell : mesh.active_cell_iterators())
        if (zone.contains(cell->center()))
          {
            in_zone[cell->active_cell_index()] = true;
            ++n_zone;
          }
      if (n_zone == 0)
        throw InputError("Coupling/Zone shape",
                         "the EFG zone contains no cell centroid of the "
                         "mesh; check the zone's position and size");

      // Interface parts: where a zone cell meets a far-field cell, and how
      // far inside the part the mesh faces there lie on average.
      std::vector<double>       offset_sum(zone.n_parts(), 0.0);
      std::vector<unsigned int> n_faces(zone.n_parts(), 0);
      for (const auto &cell : mesh.active_cell_iterators())
        if (in_zone[cell->active_cell_index()])
          for (const unsigned int f : cell->face_indices())
            if (!cell->face(f)->at_boundary() &&
                !in_zone[cell->neighbor(f)->active_cell_index()])
              {
                const Point<dim> c    = cell->face(f)->center();
                unsigned int     best = 0;
                for (unsigned int part = 1; part < zone.n_parts(); ++part)
                  if (std::abs(zone.distance_to_part(c, part)) <
                      std::abs(zone.distance_to_part(c, best)))
                    best = part;
                offset_sum[best] += zone.distance_to_part(c, best);
                ++n_faces[best];
              }
      for (unsigned int part = 0; part < zone.n_parts(); ++part)
        if (n_faces[part] > 0)
          zone.set_interface(part, offset_sum[part] / n_faces[part]);

      // The default width: in units of the size of the zone cells at the
      // interface (graded meshes are fine there, coarse far away).
      double       size_sum = 0;
      unsigned int n_sizes  = 0;
      for (const auto &cell : mesh.active_cell_iterators())
        if (in_zone[cell->active_cell_index()])
          for (const unsigned int f : cell->face_indices())
            if (!cell->face(f)->at_boundary() &&
                !in_zone[cell->neighbor(f)->active_cell_index()])
              {
                size_sum += std::pow(cell->measure(), 1.0 / dim);
                ++n_sizes;
                break;
              }
      result.overlap_width = parameters.overlap_width > 0
                               ? parameters.overlap_width
                             : n_sizes > 0 ? default_width * size_sum / n_sizes
                                           : default_width;

      const double width = result.overlap_width;
      // The weight of each zone cell, from which the band follows (alpha >
      // 0).
      std::vector<double> alpha(mesh.n_active_cells(), 1.0);
      const auto          clamped = [](const double a) {
        return std::clamp(a,
                          0.0,
                          1.0 - Conversion<dim>::minimum_particle_weight);
      };
      if (parameters.weight_profile == Parameters::WeightProfile::depth)
        {
          for (const auto &cell : mesh.active_cell_iterators())
            if (in_zone[cell->active_cell_index()])
              alpha[cell->active_cell_index()] =
                zone.depth(cell->center()) < width
                  ? clamped(1.0 - zone.depth(cell->center()) / width)
                  : 0.0;
        }
      else
        {
          // Layers counted in cells from the far field, across vertices
          // (so that at a convex corner of a box zone they are the
          // depth's L-shaped layers, and a staircase has as many layers as
          // a plane interface, not one weight per cell).
          const double layer_size   = n_sizes > 0 ? size_sum / n_sizes : width;
          const auto   vertex_cells = GridTools::vertex_to_cell_map(mesh);
          constexpr unsigned int    none = numbers::invalid_unsigned_int;
          std::vector<unsigned int> layer(mesh.n_active_cells(), none);
          std::vector<typename Triangulation<dim>::active_cell_iterator> front;
          for (const auto &cell : mesh.active_cell_iterators())
            if (in_zone[cell->active_cell_index()])
              {
                bool at_far_field = false;
                for (const unsigned int v : cell->vertex_indices())
                  for (const auto &other : vertex_cells[cell->vertex_index(v)])
                    at_far_field |= !in_zone[other->active_cell_index()];
                if (at_far_field)
                  {
                    layer[cell->active_cell_index()] = 0;
                    front.push_back(cell);
                  }
              }
          for (unsigned int k = 0;
               !front.empty() && (k + 0.5) * layer_size < width;
               ++k)
            {
              std::vector<typename Triangulation<dim>::active_cell_iterator>
                next;
              for (const auto &cell : front)
                {
                  alpha[cell->active_cell_index()] =
                    clamped(1.0 - (k + 0.5) * layer_size / width);
                  for (const unsigned int v : cell->vertex_indices())
                    for (const auto &other :
                         vertex_cells[cell->vertex_index(v)])
                      if (in_zone[other->active_cell_index()] &&
                          layer[other->active_cell_index()] == none)
                        {
                          layer[other->active_cell_index()] = k + 1;
                          next.push_back(other);
                        }
                }
              front = std::move(next);
            }
          for (const auto &cell : mesh.active_cell_iterators())
            if (in_zone[cell->active_cell_index()] &&
                (layer[cell->active_cell_index()] == none ||
                 (layer[cell->active_cell_index()] + 0.5) * layer_size >=
                   width))
              alpha[cell->active_cell_index()] = 0.0;
        }
      std::vector<bool> keep(mesh.n_active_cells(), true);
      for (const auto &cell : mesh.active_cell_iterators())
        if (in_zone[cell->active_cell_index()])
          {
            const bool band = alpha[cell->active_cell_index()] > 0;
            keep[cell->active_cell_index()] = band;
            result.n_band_cells += band;
            if (band)
              result.band_cell_weight.emplace_back(
                cell->center(), alpha[cell->active_cell_index()]);
          }
      std::sort(result.band_cell_weight.begin(),
                result.band_cell_weight.end(),
                [](const auto &a, const auto &b) {
                  return a.first[0] < b.first[0];
                });

      // Particles of the zone cells.
      const FE_Q<dim>      fe(1);
      const MappingQ1<dim> mapping;
      FEFaceValues<dim>    face_values(
        mapping,
        fe,
        QGauss<dim - 1>(std::max(1u, face_quadrature_points)),
        update_quadrature_points | update_normal_vectors | update_JxW_values);
      FEValues<dim>      cell_values(mapping,
                                fe,
                                QGauss<dim>(2),
                                update_quadrature_points | update_JxW_values);
      const unsigned int per_edge = parameters.particles_per_edge;
      for (const auto &cell : mesh.active_cell_iterators())
        if (in_zone[cell->active_cell_index()])
          {
            const auto face_id = [&](const unsigned int f) -> unsigned int {
              if (cell->face(f)->at_boundary())
                return cell->face(f)->boundary_id();
              return in_zone[cell->neighbor(f)->active_cell_index()]
                       ? EFG::interior_face
                       : interface_boundary_id;
            };
            if (per_edge == 1)
              add_cell_particle<dim>(
                cell, face_values, cell_values, face_id, result.particles);
            else
              add_cell_particles<dim>(cell,
                                      per_edge,
                                      face_quadrature_points,
                                      face_id,
                                      result.particles);
          }
      // Weights per cell (each particle has its cell's), and the coupling
      // points: the face points of every face across which the particles'
      // weight 1 - alpha jumps (including the zone's interface, where it
      // jumps from 0).
      const unsigned int per_cell = Utilities::pow(per_edge, dim);
      for (const auto &cell : mesh.active_cell_iterators())
        if (in_zone[cell->active_cell_index()])
          for (unsigned int p = 0; p < per_cell; ++p)
            result.particle_fe_weight.push_back(
              alpha[cell->active_cell_index()]);
      for (const auto &cell : mesh.active_cell_iterators())
        if (in_zone[cell->active_cell_index()])
          for (const unsigned int f : cell->face_indices())
            {
              if (cell->face(f)->at_boundary())
                continue;
              const auto         other = cell->neighbor(f);
              const unsigned int i     = cell->active_cell_index(),
                                 j     = other->active_cell_index();
              const double w_other     = in_zone[j] ? 1 - alpha[j] : 0.0;
              if (std::abs((1 - alpha[i]) - w_other) < 1e-12 ||
                  (in_zone[j] && j < i))
                continue;
              // The tie points are the particles' face points on f (the
              // points of the smoothed-gradient integrals whose weight
              // jumps there), so that the multipliers balance both sides
              // exactly (the patch test).
              if (per_edge == 1)
                {
                  face_values.reinit(cell, f);
                  for (unsigned int q = 0; q < face_values.n_quadrature_points;
                       ++q)
                    {
                      result.coupling_points.push_back(
                        face_values.quadrature_point(q));
                      result.coupling_point_weight.push_back(
                        face_values.JxW(q));
                    }
                }
              else
                for (const auto &[x, wn] : cell_face_points<dim>(
                       cell, f, per_edge, face_quadrature_points))
                  {
                    result.coupling_points.push_back(x);
                    result.coupling_point_weight.push_back(wn.norm());
                  }
              result.coupling_face_start.push_back(
                result.coupling_points.size());
            }
      {
        std::ostringstream s;
        s << result.particles.n_particles()
          << " particles converted from the FE cells of the EFG zone";
        if (per_cell > 1)
          s << " (" << per_cell << " per cell)";
        result.particles.description = s.str();
      }

      // The FE mesh that remains: the cells kept, with the original
      // boundary ids and the interface id on faces that lose their
      // neighbour.
      std::vector<CellData<dim>> cells;
      SubCellData                subcell_data;
      for (const auto &cell : mesh.active_cell_iterators())
        if (keep[cell->active_cell_index()])
          {
            CellData<dim> data(cell->n_vertices());
            for (const unsigned int v : cell->vertex_indices())
              data.vertices[v] = cell->vertex_index(v);
            data.material_id = cell->material_id();
            cells.push_back(data);
            for (const unsigned int f : cell->face_indices())
              {
                unsigned int id;
                if (cell->face(f)->at_boundary())
                  id = cell->face(f)->boundary_id();
                else if (!keep[cell->neighbor(f)->active_cell_index()])
                  id = interface_boundary_id;
                else
                  continue;
                if (id == 0)
                  continue; // the default
                CellData<dim - 1> face(cell->face(f)->n_vertices());
                for (unsigned int v = 0; v < cell->face(f)->n_vertices(); ++v)
                  face.vertices[v] = cell->face(f)->vertex_index(v);
                face.boundary_id = id;
                if constexpr (dim == 2)
                  subcell_data.boundary_lines.push_back(face);
                else
                  subcell_data.boundary_quads.push_back(face);
              }
          }
      double band = 0, all = 0;
      for (unsigned int i = 0; i < result.particles.n_particles(); ++i)
        {
          all += result.particles.cell_measure[i];
          if (result.particle_fe_weight[i] > 0)
            band += result.particles.cell_measure[i];
        }
      result.band_fraction = all > 0 ? band / all : 0;
      result.n_zone_cells  = result.particles.n_particles() / per_cell;
      std::vector<Point<dim>> vertices = mesh.get_vertices();
      GridTools::delete_unused_vertices(vertices, cells, subcell_data);
      result.fe_mesh = std::make_unique<Triangulation<dim>>();
      if (!cells.empty())
        result.fe_mesh->create_triangulation(vertices, cells, subcell_data);
      return result;
    }



#define INSTANTIATE(dim)                                                 \
  template class Zone<dim>;                                              \
  template struct Conversion<dim>;                                       \
  template Conversion<dim> convert_zone<dim>(const Triangulation<dim> &, \
                                             const Parameters &,         \
                                             const double,               \
                                             const unsigned int);
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace Coupling
} // namespace Spall
