#ifndef spall_coupling_conversion_h
#define spall_coupling_conversion_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <spall/base/plausibility.h>
#include <spall/efg/particle_cloud.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
}

namespace Spall
{
  namespace Coupling
  {
    /**
     * Boundary id of the faces where the FE mesh or the particle cells end
     * at the other discretisation (the inner edge of the overlap band, the
     * outer edge of the EFG zone). No boundary condition acts there.
     */
    constexpr unsigned int interface_boundary_id =
      std::numeric_limits<unsigned int>::max() - 1;

    /** Parameters of subsection "Coupling". */
    struct Parameters
    {
      enum class Shape
      {
        box,
        cylinder,
        /** A ball (a disc in 2D): centre base_center, radius radius. */
        sphere
      };
      Shape               shape = Shape::box;
      std::vector<double> lower_corner, upper_corner;
      std::vector<double> base_center;
      unsigned int        axis   = 2;
      double              radius = 0, length = 0;
      /** Width of the overlap band. Units: m. 0: automatic. */
      double overlap_width = 0;
      /**
       * How alpha falls across the band: by layers of cells counted from
       * the far field, or by the depth of the cell's centre.
       */
      enum class WeightProfile
      {
        layers,
        depth
      };
      WeightProfile weight_profile = WeightProfile::layers;
      /**
       * One tie per face (the mean over its points) or one per face point.
       */
      enum class TieRows
      {
        face_mean,
        face_points
      };
      TieRows tie_rows = TieRows::face_mean;
      /**
       * Particles per edge of a converted cell: each zone cell becomes
       * k^dim particles (its reference cube cut into k^dim), so that a
       * coarse far field meets a fine zone. With Geometry/Region = box the
       * FE mesh then has cells of k times Geometry/Particle spacing.
       */
      unsigned int particles_per_edge = 1;

      static void declare_parameters(dealii::ParameterHandler &prm);
      void        parse_parameters(dealii::ParameterHandler &prm,
                                   const unsigned int        dim);
    };

    /**
     * The EFG zone: a box, a cylinder or a sphere. Its surface is split
     * into parts (the 2 dim faces of a box; the mantle and the two end caps
     * of a cylinder; the sphere is one part); the parts that lie inside the
     * body are the interface to the FE far field, and the depth of a point is
     * its distance to the nearest interface part.
     */
    template <int dim>
    class Zone
    {
    public:
      explicit Zone(const Parameters &parameters);

      bool
      contains(const dealii::Point<dim> &x) const
      {
        return signed_distance(x) >= 0;
      }

      /**
       * Distance of @p x to the zone's surface, positive inside. Units: m.
       */
      double signed_distance(const dealii::Point<dim> &x) const;

      /** Number of surface parts. */
      unsigned int n_parts() const;

      /** Distance of @p x (inside) to surface part @p part. Units: m. */
      double distance_to_part(const dealii::Point<dim> &x,
                              const unsigned int        part) const;

      /**
       * Mark @p part as an interface to the FE side, where the mesh faces
       * between zone and far-field cells lie at the mean signed distance
       * @p offset from it (the staircase of the mesh: the depth is measured
       * from there, so that no zone cell has a centre at depth 0).
       */
      void
      set_interface(const unsigned int part, const double offset)
      {
        interface[part]   = true;
        part_offset[part] = offset;
      }

      /**
       * Distance of @p x to the nearest interface part, measured from the
       * mesh faces (infinity if the zone has none: it is all EFG). Units: m.
       */
      double depth(const dealii::Point<dim> &x) const;

    private:
      Parameters          parameters;
      std::vector<bool>   interface;
      std::vector<double> part_offset;
    };

    /**
     * The result of converting the EFG zone of a mesh (doc/design.md §5): the
     * particles (one per zone cell, at its centroid, with the cell's volume,
     * material id and faces) and the FE mesh that remains (the cells
     * outside the zone and the zone cells of the overlap band).
     *
     * The bridging-domain energy weight alpha is constant on each cell:
     * alpha_c = fe_weight(centre of c), which is 1 outside the zone and
     * falls linearly with the cell's layer (or the depth of its centre,
     * Parameters::weight_profile) to 0 at the inner edge of the band; the
     * particle of a zone cell carries 1 - alpha_c, at least
     * minimum_particle_weight (so that no particle has a vanishing mass and
     * the stable step stays that of the mesh; any weights per cell keep
     * the patch test exact). The
     * velocities of the two sides are tied at the coupling points: the
     * face points of the particle cells (the same rule the smoothed
     * gradients use) on every face across which the weight jumps. There,
     * for a linear field, the residual the weight jump leaves on either
     * side is the face integral of sigma n times the jump, evaluated with
     * that very rule, so Lagrange multipliers at those points balance both
     * sides exactly: the coupled model passes the patch test.
     */
    template <int dim>
    struct Conversion
    {
      /** Lower bound of the particles' weight 1 - alpha_c. */
      static constexpr double minimum_particle_weight = 0.05;

      EFG::ParticleCloud<dim>                          particles;
      std::unique_ptr<dealii::Triangulation<dim, dim>> fe_mesh;
      /** Width of the overlap band. Units: m. */
      double overlap_width = 0;
      /** Number of zone cells kept in the FE mesh (the band). */
      unsigned int               n_band_cells = 0;
      std::unique_ptr<Zone<dim>> zone;
      /** alpha_c of the cell of each particle. */
      std::vector<double> particle_fe_weight;
      /**
       * alpha_c of the band cells, by the centre of the cell (as
       * CellAccessor::center() gives it), sorted by its first coordinate.
       */
      std::vector<std::pair<dealii::Point<dim>, double>> band_cell_weight;
      /**
       * Where the two velocity fields are tied: the face points of the tie
       * faces, face f's from coupling_face_start[f] to
       * coupling_face_start[f + 1], with their quadrature weights
       * (JxW). Units: m, m^(dim-1).
       */
      std::vector<dealii::Point<dim>> coupling_points;
      std::vector<double>             coupling_point_weight;
      std::vector<unsigned int>       coupling_face_start;
      /** One tie row per face or per face point. */
      Parameters::TieRows tie_rows = Parameters::TieRows::face_mean;

      /**
       * FE energy weight of the cell with centre @p x (1 outside the zone,
       * 0 for a zone cell outside the band).
       */
      double fe_weight(const dealii::Point<dim> &x) const;

      /**
       * Volume fraction of the zone that the overlap band takes: the cells
       * with alpha > 0 (those covered twice) over all cells of the zone.
       * Set by convert_zone() (the particles may be moved out later).
       */
      double band_fraction = 0;
      /** Number of cells of the zone (each made particles_per_edge^dim
       * particles). */
      unsigned int n_zone_cells = 0;

      /**
       * A warning naming Coupling/Overlap width when the band takes more
       * than half of the zone's volume: then most of the zone is covered
       * twice, and little of it is particles alone.
       */
      Warnings plausibility_warnings() const;
    };

    /**
     * Convert the zone of @p parameters in @p mesh (serial, unrefined).
     * When the parameters leave the width at 0, it is @p default_width
     * times the mean size (measure^(1/dim)) of the zone cells at the
     * interface.
     * The particle-cell faces carry @p face_quadrature_points Gauss points
     * per direction; the particle volume follows from them by the
     * divergence theorem, which equals the cell volume to round-off on
     * flat faces. Throws InputError if the zone holds no cell.
     */
    template <int dim>
    Conversion<dim> convert_zone(const dealii::Triangulation<dim, dim> &mesh,
                                 const Parameters  &parameters,
                                 const double       default_width,
                                 const unsigned int face_quadrature_points);

  } // namespace Coupling
} // namespace Spall

#endif
