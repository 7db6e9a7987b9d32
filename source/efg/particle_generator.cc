#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/efg/lattice_particles.h>
#include <spall/efg/mesh_particles.h>
#include <spall/efg/particle_generator.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace Spall
{
  namespace EFG
  {
    void
    GeometryParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      const auto point =
        dealii::Patterns::List(dealii::Patterns::Double(), 2, 3);
      prm.enter_subsection("Geometry");
      {
        prm.declare_entry("Region",
                          "box",
                          dealii::Patterns::Selection("box|cylinder|mesh"),
                          "What the particles fill: a box (lattice), a "
                          "cylinder (3D, hexahedral mesh through gmsh) or "
                          "the elements of a gmsh mesh (one particle per "
                          "element).");
        prm.declare_entry("Particle spacing",
                          "0.01",
                          dealii::Patterns::Double(0),
                          "Lattice spacing of box and cylinder regions. "
                          "Units: m.");
        prm.enter_subsection("Box");
        {
          prm.declare_entry("Lower corner",
                            "0, 0, 0",
                            point,
                            "Corner with the smallest coordinates, dim "
                            "values. Boundary ids: 2d on the lower face "
                            "normal to axis d, 2d+1 on the upper one. In "
                            "axisymmetric models the coordinates are r, z "
                            "and r must be >= 0. Units: m.");
          prm.declare_entry("Upper corner",
                            "1, 0.1, 0.1",
                            point,
                            "Corner with the largest coordinates, dim "
                            "values. Units: m.");
        }
        prm.leave_subsection();
        prm.enter_subsection("Cylinder");
        {
          prm.declare_entry("Base center",
                            "0, 0, 0",
                            point,
                            "Centre of the base disk (3 values). Units: m.");
          prm.declare_entry("Axis",
                            "z",
                            dealii::Patterns::Selection("x|y|z"),
                            "Direction of the cylinder axis.");
          prm.declare_entry("Radius",
                            "0.1",
                            dealii::Patterns::Double(0),
                            "Radius. Units: m.");
          prm.declare_entry("Length",
                            "0.1",
                            dealii::Patterns::Double(0),
                            "Length along the axis. Boundary ids: 0 lateral "
                            "surface, 1 base, 2 top. Units: m.");
        }
        prm.leave_subsection();
        prm.enter_subsection("Mesh");
        {
          prm.declare_entry("File name",
                            "",
                            dealii::Patterns::Anything(),
                            "A gmsh .msh (format 2 or 4) or .geo file; one "
                            "particle per element. Boundary ids come from "
                            "the physical groups of boundary entities, "
                            "material ids from those of the elements.");
          prm.declare_entry("Mesh size",
                            "0",
                            dealii::Patterns::Double(0),
                            "Characteristic element size for meshing a .geo "
                            "file; 0 keeps the sizes of the file. Units: m.");
        }
        prm.leave_subsection();
      }
      prm.leave_subsection();
    }



    namespace
    {
      std::vector<double>
      get_point(dealii::ParameterHandler &prm,
                const std::string        &entry,
                const std::string        &path,
                const unsigned int        n)
      {
        std::vector<double> values;
        for (const auto &s :
             dealii::Utilities::split_string_list(prm.get(entry), ','))
          values.push_back(dealii::Utilities::string_to_double(s));
        if (values.size() != n)
          throw InputError(path,
                           "expected " + std::to_string(n) +
                             " coordinates, got " +
                             std::to_string(values.size()));
        for (const double v : values)
          if (!std::isfinite(v))
            throw InputError(path, "coordinates must be finite numbers");
        return values;
      }
    } // namespace



    void
    GeometryParameters::parse_parameters(dealii::ParameterHandler &prm,
                                         const unsigned int        dim,
                                         const std::string &scene_directory)
    {
      prm.enter_subsection("Geometry");
      {
        const std::string r = prm.get("Region");
        region              = (r == "box"        ? Region::box
                               : r == "cylinder" ? Region::cylinder
                                                 : Region::mesh);
        spacing             = prm.get_double("Particle spacing");
        if (!(spacing > 0))
          throw InputError("Geometry/Particle spacing",
                           "the particle spacing must be positive");
        prm.enter_subsection("Box");
        lower_corner =
          get_point(prm, "Lower corner", "Geometry/Box/Lower corner", dim);
        upper_corner =
          get_point(prm, "Upper corner", "Geometry/Box/Upper corner", dim);
        prm.leave_subsection();
        prm.enter_subsection("Cylinder");
        base_center =
          get_point(prm, "Base center", "Geometry/Cylinder/Base center", 3);
        axis   = prm.get("Axis") == "x" ? 0 : prm.get("Axis") == "y" ? 1 : 2;
        radius = prm.get_double("Radius");
        length = prm.get_double("Length");
        prm.leave_subsection();
        prm.enter_subsection("Mesh");
        mesh_file = prm.get("File name");
        mesh_size = prm.get_double("Mesh size");
        prm.leave_subsection();
      }
      prm.leave_subsection();

      if (region == Region::box)
        for (unsigned int d = 0; d < dim; ++d)
          if (!(upper_corner[d] > lower_corner[d]))
            {
              std::ostringstream message;
              message << "the box is empty along "
                      << "xyz"[d] << ": the upper corner's "
                      << "xyz"[d] << " (" << upper_corner[d]
                      << ") must exceed the lower corner's (" << lower_corner[d]
                      << ")";
              throw InputError("Geometry/Box/Upper corner", message.str());
            }
      if (region == Region::cylinder)
        {
          if (dim != 3)
            throw InputError("Geometry/Region",
                             "a cylinder region needs Dimension = 3; in 2D "
                             "use an axisymmetric box");
          if (!(radius > 0) || !(length > 0))
            throw InputError("Geometry/Cylinder/Radius",
                             "the cylinder is empty: radius and length "
                             "must be positive");
        }
      if (region == Region::mesh)
        {
          if (mesh_file.empty())
            throw InputError("Geometry/Mesh/File name",
                             "Region = mesh needs a mesh file name");
          if (mesh_file[0] != '/' && !scene_directory.empty())
            {
              const std::string candidate = scene_directory + "/" + mesh_file;
              if (std::ifstream(candidate))
                mesh_file = candidate;
            }
          if (!std::ifstream(mesh_file))
            throw InputError("Geometry/Mesh/File name",
                             "cannot open the mesh file '" + mesh_file +
                               "' (looked beside the scene file and in the "
                               "working directory)");
        }
    }



    template <int dim>
    ParticleCloud<dim>
    make_particle_cloud(const GeometryParameters &geometry,
                        const Idealization        idealization,
                        const unsigned int        face_quadrature_points)
    {
      ParticleCloud<dim> cloud;
      switch (geometry.region)
        {
          case GeometryParameters::Region::box:
            {
              dealii::Point<dim> lower, upper;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  lower[d] = geometry.lower_corner[d];
                  upper[d] = geometry.upper_corner[d];
                }
              if (idealization == Idealization::axisymmetric && lower[0] < 0)
                throw InputError("Geometry/Box/Lower corner",
                                 "an axisymmetric box must have r >= 0");
              cloud = particles_in_box<dim>(
                lower,
                upper,
                lattice_subdivisions<dim>(lower, upper, geometry.spacing),
                face_quadrature_points);
              break;
            }
          case GeometryParameters::Region::cylinder:
            {
              if constexpr (dim == 3)
                {
                  const dealii::Point<3> c(geometry.base_center[0],
                                           geometry.base_center[1],
                                           geometry.base_center[2]);
                  try
                    {
                      cloud = particles_in_cylinder(c,
                                                    geometry.axis,
                                                    geometry.radius,
                                                    geometry.length,
                                                    geometry.spacing,
                                                    face_quadrature_points);
                    }
                  catch (const std::exception &e)
                    {
                      throw InputError("Geometry/Cylinder/Radius", e.what());
                    }
                }
              break;
            }
          case GeometryParameters::Region::mesh:
            {
              MeshParticleOptions options;
              options.mesh_size              = geometry.mesh_size;
              options.face_quadrature_points = face_quadrature_points;
              try
                {
                  cloud = particles_from_mesh<dim>(geometry.mesh_file, options);
                }
              catch (const std::exception &e)
                {
                  throw InputError("Geometry/Mesh/File name", e.what());
                }
              break;
            }
        }
      if (cloud.n_particles() == 0)
        throw InputError("Geometry/Region",
                         "the region holds no particle: check its size "
                         "against the particle spacing or the mesh");
      return cloud;
    }



#define INSTANTIATE(dim)                                \
  template ParticleCloud<dim> make_particle_cloud<dim>( \
    const GeometryParameters &, const Idealization, const unsigned int);
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
