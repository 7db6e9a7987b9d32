#ifndef spall_efg_particle_generator_h
#define spall_efg_particle_generator_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <spall/base/idealization.h>
#include <spall/efg/particle_cloud.h>
#include <spall/mesh/gmsh_mesh.h>

#include <string>
#include <vector>

namespace Spall
{
  namespace EFG
  {
    /** Parameters of subsection "Geometry": where the particles are. */
    struct GeometryParameters
    {
      enum class Region
      {
        box,
        cylinder,
        mesh
      };
      Region              region  = Region::box;
      double              spacing = 0.01;
      std::vector<double> lower_corner, upper_corner;
      std::vector<double> base_center;
      unsigned int        axis   = 2;
      double              radius = 0, length = 0;
      /** Cylinder: cells on a simple-cubic lattice (true) or from a gmsh
       * mesh of the disk (false). */
      bool        cylinder_lattice = false;
      std::string mesh_file;
      double      mesh_size = 0;
      /** Geometry/Mesh/Parameters: ONELAB numbers set on a .geo. */
      Mesh::GeoParameters mesh_parameters;

      static void declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read and check the entries for a model of dimension @p dim. A
       * relative mesh file name is taken relative to @p scene_directory
       * when the file exists there, else relative to the working directory.
       * The entries of a region are checked only when it is the Region; a
       * mesh file name or mesh parameters given with another Region are
       * refused (they would be ignored). The names in Mesh/Parameters are
       * checked against those the .geo declares (the file is parsed, not
       * meshed).
       */
      void parse_parameters(dealii::ParameterHandler &prm,
                            const unsigned int        dim,
                            const std::string        &scene_directory);

    private:
      /** Mesh/Parameters against the .geo: a .geo, no "h", each name one
       * the file declares. */
      void check_mesh_parameters() const;
    };

    /**
     * Create the particles the geometry parameters describe. Throws
     * InputError naming the responsible entry (a missing or invalid mesh,
     * an empty region).
     */
    template <int dim>
    ParticleCloud<dim>
    make_particle_cloud(const GeometryParameters &geometry,
                        const Idealization        idealization,
                        const unsigned int        face_quadrature_points);
  } // namespace EFG
} // namespace Spall

#endif
