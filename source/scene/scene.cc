#include <deal.II/base/exceptions.h>

#include <spall/efg/particle_generator.h>
#include <spall/efg/subdomain.h>
#include <spall/material/interface.h>
#include <spall/output/output_parameters.h>
#include <spall/scene/effects.h>
#include <spall/scene/scene.h>
#include <spall/time/boundary_conditions.h>
#include <spall/time/time_parameters.h>

#include <fstream>
#include <sstream>

namespace Spall
{
  namespace
  {
    /** Trim blanks at both ends. */
    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t\r");
      return s.substr(b, e - b + 1);
    }



    /** The message part of a deal.II exception, without its source line. */
    std::string
    message_of(const dealii::ExceptionBase &e)
    {
      std::ostringstream out;
      e.print_info(out);
      std::string m = trim(out.str());
      // Collapse deal.II's multi-line pattern messages into one line.
      std::string one_line;
      bool        space = false;
      for (const char c : m)
        if (c == '\n' || c == ' ' || c == '\t')
          space = true;
        else
          {
            if (space && !one_line.empty())
              one_line += ' ';
            one_line += c;
            space = false;
          }
      return one_line;
    }



    /** Split "Sub/Sub/Entry" into its parts. */
    std::vector<std::string>
    split_path(const std::string &path)
    {
      std::vector<std::string> parts;
      std::string              part;
      for (const char c : path)
        if (c == '/')
          {
            parts.push_back(trim(part));
            part.clear();
          }
        else
          part += c;
      parts.push_back(trim(part));
      return parts;
    }
  } // namespace



  void
  Scene::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Dimension",
                      "3",
                      dealii::Patterns::Integer(2, 3),
                      "Spatial dimension of the model: 2 (plane strain or "
                      "axisymmetric, see 'Two-dimensional model') or 3.");
    prm.declare_entry("Two-dimensional model",
                      "plane strain",
                      dealii::Patterns::Selection("plane strain|axisymmetric"),
                      "Idealisation of a 2D model: plane strain with unit "
                      "thickness (coordinates x, y), or axisymmetric about "
                      "the y axis (coordinates r = x >= 0, z = y). Ignored "
                      "in 3D.");
    prm.declare_entry("Discretization",
                      "efg",
                      dealii::Patterns::Selection("efg"),
                      "How the body is discretised. efg: element-free "
                      "Galerkin particles everywhere. (coupled and fe come "
                      "with the FE far field.)");
    EFG::GeometryParameters::declare_parameters(prm);
    EFG::Parameters::declare_parameters(prm);
    Material::declare_parameters(prm);
    Effects::declare_parameters(prm);
    Time::BoundaryConditionParameters::declare_parameters(prm);
    Time::Parameters::declare_parameters(prm);
    Output::Parameters::declare_parameters(prm);
  }



  Scene::Scene(const std::string              &file,
               const std::vector<std::string> &overrides)
    : filename(file.empty() ? "<default scene>" : file)
    , set_overrides(overrides)
  {
    if (file.empty())
      input_text = default_scene_text();
    else
      {
        std::ifstream in(file);
        if (!in)
          throw InputError("", "cannot open the scene file '" + file + "'");
        std::ostringstream buffer;
        buffer << in.rdbuf();
        input_text = buffer.str();
      }

    declare_parameters(prm);
    try
      {
        std::istringstream in(input_text);
        prm.parse_input(in, filename);
      }
    catch (const dealii::ExceptionBase &e)
      {
        throw InputError("", message_of(e));
      }

    for (const std::string &o : overrides)
      {
        const auto eq = o.find('=');
        if (eq == std::string::npos)
          throw InputError("",
                           "--set '" + o +
                             "': expected \"Subsection/Entry=value\"");
        const std::vector<std::string> path = split_path(o.substr(0, eq));
        const std::string              value = trim(o.substr(eq + 1));
        unsigned int                   depth = 0;
        try
          {
            for (; depth + 1 < path.size(); ++depth)
              prm.enter_subsection(path[depth]);
            prm.set(path.back(), value);
          }
        catch (const dealii::ExceptionBase &e)
          {
            for (; depth > 0; --depth)
              prm.leave_subsection();
            throw InputError("",
                             "--set '" + o + "': " + message_of(e) +
                               " (is the entry's path right? Use "
                               "--print-parameters to list them)");
          }
        for (; depth > 0; --depth)
          prm.leave_subsection();
      }

    dim                 = prm.get_integer("Dimension");
    discretization_name = prm.get("Discretization");
  }



  std::string
  Scene::location(const std::string &entry) const
  {
    const std::vector<std::string> target = split_path(entry);
    for (auto o = set_overrides.rbegin(); o != set_overrides.rend(); ++o)
      {
        const auto eq = o->find('=');
        if (eq != std::string::npos && split_path(o->substr(0, eq)) == target)
          return "--set";
      }

    std::istringstream       in(input_text);
    std::string              line;
    std::vector<std::string> stack;
    unsigned int             line_number = 0, found = 0;
    while (std::getline(in, line))
      {
        ++line_number;
        std::string l = line.substr(0, line.find('#'));
        l             = trim(l);
        if (l.rfind("subsection ", 0) == 0)
          stack.push_back(trim(l.substr(11)));
        else if (l == "end")
          {
            if (!stack.empty())
              stack.pop_back();
          }
        else if (l.rfind("set ", 0) == 0)
          {
            const auto eq = l.find('=');
            if (eq == std::string::npos)
              continue;
            std::vector<std::string> path = stack;
            path.push_back(trim(l.substr(4, eq - 4)));
            if (path == target)
              found = line_number;
          }
      }
    if (found > 0)
      return filename + ":" + std::to_string(found);
    // A subsection may be named without an entry (e.g. "Geometry").
    if (target.size() >= 1 && !entry.empty())
      return filename + " (entry '" + entry + "' not set: default value)";
    return filename;
  }



  std::string
  Scene::describe(const InputError &error) const
  {
    if (error.entry().empty())
      return std::string("error: ") + error.what();
    return "error: " + location(error.entry()) + ": " + error.entry() + ": " +
           error.what();
  }



  const std::string &
  Scene::default_scene_text()
  {
    static const std::string text = R"(# The default scene of Spall: a 3D concrete bar (linear elastic, the elastic
# constants of the 48 MPa Hanchak concrete) struck at one end by a smooth
# velocity pulse of 1 m/s. A compressive wave runs along the bar; the lateral
# faces are symmetry planes, so the pulse travels at the p-wave speed.
# Run it with `spall` (no argument) and open spall-output/particles.pvd.
set Dimension      = 3
set Discretization = efg

subsection Geometry
  set Region           = box
  set Particle spacing = 0.005
  subsection Box
    set Lower corner = 0, 0, 0
    set Upper corner = 0.4, 0.04, 0.04
  end
end

subsection Material
  set Model name = linear elastic
  subsection Linear elastic
    set Density         = 2440
    set Young's modulus = 35.7e9
    set Poisson's ratio = 0.2
  end
end

subsection Boundary conditions
  set Symmetry boundaries = 2, 3, 4, 5
  set Velocity boundaries = 0
  subsection Prescribed velocity
    set Function constants  = T=4e-5
    set Function expression = if(t < T, sin(pi*t/T)^2, 0); 0; 0
    set Components          = x
  end
end

subsection Time
  set End time = 1.2e-4
end

subsection Output
  set Output directory = spall-output
  set Output interval  = 2e-5
end
)";
    return text;
  }
} // namespace Spall
