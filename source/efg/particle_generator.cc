#include <deal.II/base/utilities.h>

#include <spall/base/input_error.h>
#include <spall/efg/lattice_particles.h>
#include <spall/efg/mesh_particles.h>
#include <spall/efg/particle_generator.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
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
          prm.declare_entry(
            "Cells",
            "mesh",
            dealii::Patterns::Selection("mesh|lattice"),
            "mesh: hexahedra of about the spacing from a gmsh mesh of the "
            "disk, extruded (a polygonal surface). lattice: the cubic cells "
            "of edge Particle spacing centred on the simple-cubic lattice "
            "points, counted from the base centre, that lie in the closed "
            "cylinder (a staircase surface; the cells reach half a spacing "
            "beyond base and top), as a lattice code such as LAMMPS "
            "(lattice sc, region cylinder) places its particles.");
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
          prm.declare_entry(
            "Parameters",
            "",
            dealii::Patterns::Anything(),
            "For a .geo file: ONELAB numbers set before it is meshed, as "
            "'name=value, ...' (e.g. 'T=0.3, R=0.5'). Each sets "
            "\"Parameters/<name>\", which the .geo must declare with "
            "DefineConstant (meshes/README.md lists those of the shipped "
            "meshes: the Hanchak slabs take T, R, a, qr, qz). Units: those "
            "of the .geo (m for lengths in Spall's meshes; growth factors "
            "have none). The mesh size h is Mesh size's, not set here. "
            "Refused for a .msh file (it has nothing to set).");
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

      std::string
      trimmed(const std::string &s)
      {
        const auto first = s.find_first_not_of(" \t");
        if (first == std::string::npos)
          return "";
        return s.substr(first, s.find_last_not_of(" \t") - first + 1);
      }

      bool
      is_identifier(const std::string &name)
      {
        if (name.empty() ||
            !(std::isalpha(static_cast<unsigned char>(name[0])) ||
              name[0] == '_'))
          return false;
        for (const char c : name)
          if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
            return false;
        return true;
      }

      /** Geometry/Mesh/Parameters: "name=value, ..." -> the numbers. */
      Mesh::GeoParameters
      parse_mesh_parameters(const std::string &text)
      {
        const std::string entry = "Geometry/Mesh/Parameters";
        const std::string allowed =
          "; expected 'name=value' pairs separated by commas, e.g. 'T=0.3, "
          "R=0.5' (a name of letters, digits and '_' not starting with a "
          "digit; a value a finite number)";
        Mesh::GeoParameters parameters;
        if (trimmed(text).empty())
          return parameters;
        std::vector<std::string> items;
        std::string::size_type   start = 0;
        while (true)
          {
            const auto comma = text.find(',', start);
            items.push_back(trimmed(text.substr(start, comma - start)));
            if (comma == std::string::npos)
              break;
            start = comma + 1;
          }
        for (const std::string &item : items)
          {
            const auto equals = item.find('=');
            if (item.empty())
              throw InputError(entry,
                               "an empty item in '" + text + "'" + allowed);
            if (equals == std::string::npos)
              throw InputError(entry, "'" + item + "' has no '='" + allowed);
            const std::string name  = trimmed(item.substr(0, equals));
            const std::string value = trimmed(item.substr(equals + 1));
            if (!is_identifier(name))
              throw InputError(entry,
                               "'" + name + "' in '" + item +
                                 "' is not a parameter name" + allowed);
            char        *end    = nullptr;
            const double number = std::strtod(value.c_str(), &end);
            if (value.empty() || end != value.c_str() + value.size() ||
                !std::isfinite(number))
              throw InputError(entry,
                               "the value '" + value + "' of '" + name +
                                 "' is not a finite number" + allowed);
            if (!parameters.emplace(name, number).second)
              throw InputError(entry,
                               "'" + name +
                                 "' is given twice; give each "
                                 "parameter once");
          }
        return parameters;
      }

      bool
      is_geo_file(const std::string &name)
      {
        for (const std::string suffix : {".geo", ".geo_unrolled"})
          if (name.size() >= suffix.size() &&
              name.compare(name.size() - suffix.size(),
                           suffix.size(),
                           suffix) == 0)
            return true;
        return false;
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
        // Only the Region's own entries are read: the Box defaults have
        // three coordinates, which a 2D scene with another Region must not
        // have to override.
        prm.enter_subsection("Box");
        lower_corner.clear();
        upper_corner.clear();
        if (region == Region::box)
          {
            lower_corner =
              get_point(prm, "Lower corner", "Geometry/Box/Lower corner", dim);
            upper_corner =
              get_point(prm, "Upper corner", "Geometry/Box/Upper corner", dim);
          }
        prm.leave_subsection();
        prm.enter_subsection("Cylinder");
        base_center.clear();
        if (region == Region::cylinder)
          base_center =
            get_point(prm, "Base center", "Geometry/Cylinder/Base center", 3);
        axis   = prm.get("Axis") == "x" ? 0 : prm.get("Axis") == "y" ? 1 : 2;
        radius = prm.get_double("Radius");
        length = prm.get_double("Length");
        cylinder_lattice = prm.get("Cells") == "lattice";
        prm.leave_subsection();
        prm.enter_subsection("Mesh");
        mesh_file       = prm.get("File name");
        mesh_size       = prm.get_double("Mesh size");
        mesh_parameters = parse_mesh_parameters(prm.get("Parameters"));
        prm.leave_subsection();
      }
      prm.leave_subsection();

      // A mesh given for another Region would be ignored without a word
      // (issue 14: the default box ran instead).
      if (region != Region::mesh)
        {
          const std::string why =
            " while Geometry/Region = " +
            std::string(region == Region::box ? "box" : "cylinder") +
            ", which does not use it; set Region = mesh to use the mesh, "
            "or leave the entry empty";
          if (!mesh_file.empty())
            throw InputError("Geometry/Mesh/File name",
                             "a mesh file ('" + mesh_file + "') is given" +
                               why);
          if (!mesh_parameters.empty())
            throw InputError("Geometry/Mesh/Parameters",
                             "mesh parameters are given" + why);
        }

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
          if (!mesh_parameters.empty())
            check_mesh_parameters();
        }
    }



    void
    GeometryParameters::check_mesh_parameters() const
    {
      const std::string entry = "Geometry/Mesh/Parameters";
      if (!is_geo_file(mesh_file))
        throw InputError(entry,
                         "'" + mesh_file +
                           "' is a mesh, which has no parameters to set: "
                           "Parameters apply to a .geo file only; leave "
                           "the entry empty");
      if (mesh_parameters.count("h"))
        throw InputError(entry,
                         "'h' is the mesh size: set it with "
                         "Geometry/Mesh/Mesh size, not here");
      // Parsed with the parameters set, so that the file's own checks of
      // their values (gmsh's Error()) are reported against this entry.
      std::vector<std::string> declared;
      try
        {
          declared = Mesh::geo_parameter_names(mesh_file, mesh_parameters);
        }
      catch (const std::exception &e)
        {
          const std::string what = e.what();
          const auto        gmsh = what.find("gmsh: ");
          throw InputError(entry,
                           "'" + mesh_file + "' does not take them: " +
                             (gmsh != std::string::npos ? what.substr(gmsh)
                                                        : what));
        }
      for (const auto &parameter : mesh_parameters)
        if (!std::binary_search(declared.begin(),
                                declared.end(),
                                parameter.first))
          {
            std::string list;
            bool        has_h = false;
            for (const std::string &name : declared)
              if (name != "h")
                list += (list.empty() ? "" : ", ") + name;
              else
                has_h = true;
            throw InputError(entry,
                             "'" + parameter.first +
                               "' is not a parameter "
                               "of '" +
                               mesh_file +
                               "' (no DefineConstant with Name "
                               "\"Parameters/" +
                               parameter.first +
                               "\"); the parameters it declares" +
                               (has_h ? " besides the mesh size h" : "") +
                               " are: " +
                               (list.empty() ? std::string("none") : list));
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
                      cloud = geometry.cylinder_lattice
                                ? particles_in_cylinder_lattice(
                                    c,
                                    geometry.axis,
                                    geometry.radius,
                                    geometry.length,
                                    geometry.spacing,
                                    face_quadrature_points)
                                : particles_in_cylinder(c,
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
              options.geo_parameters         = geometry.mesh_parameters;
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
