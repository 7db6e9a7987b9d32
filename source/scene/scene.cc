#include <deal.II/base/exceptions.h>

#include <spall/base/effects.h>
#include <spall/checkpoint/parameters.h>
#include <spall/constraints/boundary_conditions.h>
#include <spall/contact/projectile.h>
#include <spall/coupling/conversion.h>
#include <spall/efg/particle_generator.h>
#include <spall/efg/subdomain.h>
#include <spall/fe/parameters.h>
#include <spall/fracture/cracking_particles.h>
#include <spall/material/interface.h>
#include <spall/material/library.h>
#include <spall/output/output_parameters.h>
#include <spall/scene/scene.h>
#include <spall/scene/study_parameters.h>
#include <spall/scene/sweep_parameters.h>
#include <spall/stochastic/parameters.h>
#include <spall/time/time_parameters.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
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



    /** @p parts joined by @p separator. */
    std::string
    join(const std::vector<std::string> &parts, const std::string &separator)
    {
      std::string text;
      for (const std::string &p : parts)
        text += (text.empty() ? "" : separator) + p;
      return text;
    }



    /** Join path parts with '/'. */
    std::string
    join_path(const std::vector<std::string> &parts)
    {
      return join(parts, "/");
    }



    /** The entries and subsections declared in one subsection. */
    struct DeclaredSection
    {
      std::vector<std::string> entries;
      std::vector<std::string> subsections;
    };



    /**
     * The parameter tree that @p kind declares, keyed by subsection path (""
     * for the top level, "Material/Linear elastic" and so on), read back from
     * the ShortPRM listing of a fresh ParameterHandler.
     */
    std::map<std::string, DeclaredSection>
    declared_tree(const ParameterFileKind &kind)
    {
      dealii::ParameterHandler prm;
      kind.declare_parameters(prm);
      std::ostringstream listing;
      prm.print_parameters(listing,
                           dealii::ParameterHandler::ShortPRM |
                             dealii::ParameterHandler::KeepDeclarationOrder);
      std::map<std::string, DeclaredSection> tree;
      std::vector<std::string>               stack;
      std::istringstream                     in(listing.str());
      std::string                            line;
      while (std::getline(in, line))
        {
          const std::string l = trim(line);
          if (l.rfind("subsection ", 0) == 0)
            {
              const std::string name = trim(l.substr(11));
              tree[join_path(stack)].subsections.push_back(name);
              stack.push_back(name);
              tree[join_path(stack)];
            }
          else if (l == "end" && !stack.empty())
            stack.pop_back();
          else if (l.rfind("set ", 0) == 0)
            tree[join_path(stack)].entries.push_back(
              trim(l.substr(4, l.find('=') - 4)));
        }
      return tree;
    }



    /** "a, b, c". */
    std::string
    comma_list(const std::vector<std::string> &names)
    {
      const std::string list = join(names, ", ");
      return list.empty() ? std::string("(none)") : list;
    }



    /** Edit distance of two names, ignoring case. */
    unsigned int
    edit_distance(const std::string &a, const std::string &b)
    {
      std::vector<unsigned int> row(b.size() + 1);
      for (unsigned int j = 0; j <= b.size(); ++j)
        row[j] = j;
      for (unsigned int i = 1; i <= a.size(); ++i)
        {
          unsigned int diagonal = row[0];
          row[0]                = i;
          for (unsigned int j = 1; j <= b.size(); ++j)
            {
              const unsigned int above = row[j];
              const bool         same =
                std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
              row[j] = std::min(
                {row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
              diagonal = above;
            }
        }
      return row[b.size()];
    }



    /**
     * "no such entry|subsection in ...; the entries of ... are: ...", with a
     * "did you mean" when one declared name is close to @p name.
     */
    std::string
    unknown_name_message(const ParameterFileKind &file_kind,
                         const std::string       &section_path,
                         const std::string       &name,
                         const bool               is_subsection,
                         const std::string       &hint = "")
    {
      const auto        tree    = declared_tree(file_kind);
      const auto        section = tree.find(section_path);
      const std::string where   = section_path.empty()
                                    ? std::string("at the top level")
                                    : "in subsection '" + section_path + "'";
      const std::string kind    = is_subsection ? "subsection" : "entry";
      if (section == tree.end())
        return "no " + kind + " '" + name + "' " + where;
      const std::vector<std::string> &names =
        is_subsection ? section->second.subsections : section->second.entries;
      std::string  closest;
      unsigned int best = std::max<std::size_t>(2, name.size() / 3) + 1;
      for (const std::string &n : names)
        if (const unsigned int d = edit_distance(n, name); d < best)
          {
            best    = d;
            closest = n;
          }
      const std::string kinds = is_subsection ? "subsections" : "entries";
      return "no " + kind + " '" + name + "' " + where +
             (closest.empty() ? std::string()
                              : " (did you mean '" + closest + "'?)") +
             hint +
             (names.empty()
                ? "; there are no " + kinds + " there"
                : "; the " + kinds + " there are: " + comma_list(names)) +
             " (" + file_kind.listing_command + " lists them all)";
    }



    /** "the value 'v' is not allowed; allowed: pattern". */
    std::string
    bad_value_message(const std::string &value, const std::string &pattern)
    {
      std::string lower;
      for (const char c : value)
        lower += std::tolower(c);
      const bool not_finite = lower.find("nan") != std::string::npos ||
                              lower.find("inf") != std::string::npos;
      return "the value '" + value + "' is " +
             (not_finite ? "not a finite number" : "not allowed") +
             "; allowed: " + pattern;
    }



    /**
     * The subsections open before line @p line_number of the parameter text,
     * and (for @p line_number beyond the end) the lines where each was opened.
     */
    std::vector<std::pair<std::string, unsigned int>>
    open_subsections(const std::string &text, const unsigned int line_number)
    {
      std::vector<std::pair<std::string, unsigned int>> stack;
      std::istringstream                                in(text);
      std::string                                       line;
      for (unsigned int n = 1; n < line_number && std::getline(in, line); ++n)
        {
          const std::string l = trim(line.substr(0, line.find('#')));
          if (l.rfind("subsection ", 0) == 0)
            stack.emplace_back(trim(l.substr(11)), n);
          else if (l == "end" && !stack.empty())
            stack.pop_back();
        }
      return stack;
    }



    std::vector<std::string>
    names_of(const std::vector<std::pair<std::string, unsigned int>> &stack)
    {
      std::vector<std::string> names;
      for (const auto &s : stack)
        names.push_back(s.first);
      return names;
    }



    /**
     * The message for an error of deal.II's parser in @p text (read from
     * @p file): "file:line: Sub/Entry: what is wrong; what is allowed".
     * Unrecognised messages are passed on with their location.
     */
    std::string
    parse_error_message(const ParameterFileKind     &kind,
                        const dealii::ExceptionBase &e,
                        const std::string           &file,
                        const std::string           &text)
    {
      const std::string message = message_of(e);
      std::smatch       m;
      using PH = dealii::ParameterHandler;

      if (dynamic_cast<const PH::ExcUnbalancedSubsections *>(&e) != nullptr)
        {
          const auto open =
            open_subsections(text, std::numeric_limits<unsigned int>::max());
          if (!open.empty())
            return file + ":" + std::to_string(open.back().second) +
                   ": subsection '" + join_path(names_of(open)) +
                   "' is opened here but never closed: an 'end' is missing";
          return file + ": " + message;
        }

      if (!std::regex_search(message, m, std::regex("^Line <([0-9]+)> ")))
        return message;
      const unsigned int line_number = std::stoul(m[1]);
      const std::string  where       = file + ":" + std::to_string(line_number);
      const std::vector<std::string> stack =
        names_of(open_subsections(text, line_number));

      if (dynamic_cast<const PH::ExcInvalidEntryForPattern *>(&e) != nullptr &&
          std::regex_search(message,
                            m,
                            std::regex("The entry value (.*) for the entry "
                                       "named (.*) does not match the given "
                                       "pattern: (.*)$")))
        {
          std::vector<std::string> path = stack;
          path.push_back(m[2]);
          return where + ": " + join_path(path) + ": " +
                 bad_value_message(m[1], m[3]);
        }

      if (dynamic_cast<const PH::ExcNoSubsection *>(&e) != nullptr)
        {
          std::string        name = "?";
          std::istringstream in(text);
          std::string        line;
          for (unsigned int n = 1; std::getline(in, line); ++n)
            if (n == line_number)
              {
                const std::string l = trim(line.substr(0, line.find('#')));
                name = trim(l.substr(std::min<std::size_t>(l.size(), 11)));
              }
          if (stack == std::vector<std::string>{"Material"} &&
              name.rfind("Region ", 0) == 0)
            return where + ": Material/" + name +
                   ": a region's subsection exists only for a region that "
                   "Material/Regions names; add '" +
                   name.substr(7) + "' to Material/Regions";
          return where + ": " +
                 unknown_name_message(kind,
                                      join_path(stack),
                                      name,
                                      true,
                                      stack.empty()
                                        ? ""
                                        : " (or is an 'end' missing above "
                                          "this line?)");
        }

      if (dynamic_cast<const PH::ExcCannotParseLine *>(&e) != nullptr)
        {
          if (std::regex_search(message,
                                m,
                                std::regex("No entry with name <(.*)> was "
                                           "declared")))
            {
              std::vector<std::string> path = stack;
              path.push_back(m[1]);
              return where + ": " + join_path(path) + ": " +
                     unknown_name_message(kind, join_path(stack), m[1], false);
            }
          if (message.find("no subsection to leave") != std::string::npos)
            return where +
                   ": 'end' without a matching 'subsection' (each 'end' "
                   "closes the subsection opened last)";
          const std::string expected =
            "each line must be 'set Entry = value', 'subsection Name', "
            "'end', 'include File' or a # comment";
          if (std::regex_search(message,
                                m,
                                std::regex("The line <(.*)> could not be "
                                           "parsed")))
            return where + ": cannot parse the line '" + m[1].str() + "'" +
                   (stack.empty()
                      ? std::string()
                      : " in subsection '" + join_path(stack) + "'") +
                   ": " + expected;
          if (message.find("Invalid format of 'set'") != std::string::npos)
            return where + ": invalid 'set' statement: expected 'set Entry "
                           "= value'";
        }

      // Anything else: deal.II's own text after the location.
      const auto colon = message.find(">: ");
      return where + ": " +
             (colon == std::string::npos ? message : message.substr(colon + 3));
    }



    /**
     * The message for an error of ParameterHandler::set() for the entry
     * @p path of an override.
     */
    std::string
    override_error_message(const ParameterFileKind        &kind,
                           const dealii::ExceptionBase    &e,
                           const std::vector<std::string> &path)
    {
      const std::string              message = message_of(e);
      const std::vector<std::string> section(path.begin(), path.end() - 1);
      if (dynamic_cast<const dealii::ParameterHandler::ExcEntryUndeclared *>(
            &e) != nullptr)
        {
          // Report the first part of the path that does not exist.
          const auto               tree = declared_tree(kind);
          std::vector<std::string> known;
          for (const std::string &p : section)
            {
              const auto &subsections = tree.at(join_path(known)).subsections;
              if (std::find(subsections.begin(), subsections.end(), p) ==
                  subsections.end())
                return unknown_name_message(kind, join_path(known), p, true);
              known.push_back(p);
            }
          return unknown_name_message(kind,
                                      join_path(section),
                                      path.back(),
                                      false);
        }
      std::smatch m;
      if (std::regex_search(message,
                            m,
                            std::regex("The string <(.*)> does not match the "
                                       "given pattern <(.*)>")))
        return bad_value_message(m[1], m[2]);
      return message;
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
                      dealii::Patterns::Selection("efg|fe|coupled"),
                      "How the body is discretised. efg: element-free "
                      "Galerkin particles everywhere; fe: Q1 finite "
                      "elements everywhere (runs on several MPI ranks); "
                      "coupled: FE far field with the EFG zone of "
                      "subsection 'Coupling' and a bridging-domain overlap "
                      "band. The same scene runs all three ways.");
    EFG::GeometryParameters::declare_parameters(prm);
    EFG::Parameters::declare_parameters(prm);
    FE::Parameters::declare_parameters(prm);
    Coupling::Parameters::declare_parameters(prm);
    Contact::ProjectileParameters::declare_parameters(prm);
    Fracture::Parameters::declare_parameters(prm);
    Material::declare_parameters(prm);
    Effects::declare_parameters(prm);
    Constraints::BoundaryConditionParameters::declare_parameters(prm);
    Time::Parameters::declare_parameters(prm);
    Output::Parameters::declare_parameters(prm);
    Checkpoint::Parameters::declare_parameters(prm);
    SweepParameters::declare_parameters(prm);
    StudyParameters::declare_parameters(prm);
    Stochastic::Parameters::declare_parameters(prm);
  }



  const ParameterFileKind &
  Scene::file_kind()
  {
    static const ParameterFileKind kind{&Scene::declare_parameters,
                                        "scene file",
                                        "spall --print-parameters",
                                        &Material::declare_region_subsections};
    return kind;
  }



  Scene::Scene(const std::string              &file,
               const std::vector<std::string> &overrides)
    : ParameterFile(file_kind(),
                    file.empty() ? "<default scene>" : file,
                    file.empty() ? default_scene_text()
                                 : read_text(file, file_kind().description),
                    overrides)
  {
    dim                 = prm.get_integer("Dimension");
    discretization_name = prm.get("Discretization");
  }



  std::vector<std::string>
  ParameterFile::entries() const
  {
    std::ostringstream listing;
    prm.print_parameters(listing,
                         dealii::ParameterHandler::ShortPRM |
                           dealii::ParameterHandler::KeepDeclarationOrder);
    std::vector<std::string> result, stack;
    std::istringstream       in(listing.str());
    std::string              line;
    while (std::getline(in, line))
      {
        const std::string l = trim(line);
        if (l.rfind("subsection ", 0) == 0)
          stack.push_back(trim(l.substr(11)));
        else if (l == "end" && !stack.empty())
          stack.pop_back();
        else if (l.rfind("set ", 0) == 0)
          {
            const std::size_t eq   = l.find('=');
            const std::string path = join_path(stack);
            result.push_back((path.empty() ? "" : path + "/") +
                             trim(l.substr(4, eq - 4)) + " = " +
                             (eq == std::string::npos
                                ? std::string()
                                : trim(l.substr(eq + 1))));
          }
      }
    return result;
  }



  std::string
  ParameterFile::read_text(const std::string &file,
                           const std::string &description)
  {
    errno = 0;
    std::ifstream in(file);
    if (!in)
      throw InputError("",
                       "cannot open the " + description + " '" + file + "'" +
                         (errno != 0 ? std::string(": ") + std::strerror(errno)
                                     : std::string()));
    // An ifstream opens a directory without complaint and reads nothing.
    if (std::filesystem::is_directory(file))
      throw InputError("",
                       "the " + description + " '" + file +
                         "' is a directory; give a .prm file");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }



  ParameterFile::ParameterFile(const ParameterFileKind        &kind,
                               const std::string              &file,
                               const std::vector<std::string> &overrides)
    : ParameterFile(kind, file, read_text(file, kind.description), overrides)
  {}



  ParameterFile::ParameterFile(const ParameterFileKind        &kind,
                               const std::string              &name,
                               const std::string              &text,
                               const std::vector<std::string> &overrides)
    : filename(name)
    , input_text(text)
    , set_overrides(overrides)
  {
    kind.declare_parameters(prm);
    if (kind.declare_dependent)
      {
        // A lenient first pass for the values the dependent entries follow
        // (its errors are those of the strict pass below, which reports
        // them with the file's line).
        try
          {
            std::istringstream in(input_text);
            prm.parse_input(in, filename, "", true);
            apply_overrides(kind, overrides, true);
          }
        catch (const dealii::ExceptionBase &)
          {}
        catch (const InputError &)
          {}
        try
          {
            kind.declare_dependent(prm);
          }
        catch (const InputError &e)
          {
            throw InputError("",
                             describe(e).substr(std::string("error: ").size()));
          }
      }
    try
      {
        std::istringstream in(input_text);
        prm.parse_input(in, filename);
      }
    catch (const dealii::ExceptionBase &e)
      {
        throw InputError("",
                         parse_error_message(kind, e, filename, input_text));
      }

    apply_overrides(kind, overrides, false);
  }



  bool
  ParameterFile::region_is_named(const std::string &name) const
  {
    try
      {
        for (const Material::RegionKey &key : Material::parse_region_keys(prm))
          if (key.text() == name)
            return true;
      }
    catch (const InputError &)
      {}
    return false;
  }



  void
  ParameterFile::apply_overrides(const ParameterFileKind        &kind,
                                 const std::vector<std::string> &overrides,
                                 const bool                      lenient)
  {
    for (const std::string &o : overrides)
      {
        const auto eq = o.find('=');
        if (eq == std::string::npos)
          throw InputError("",
                           "--set '" + o +
                             "': expected \"Subsection/Entry=value\"");
        const std::vector<std::string> path  = split_path(o.substr(0, eq));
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
            if (lenient)
              continue;
            if (path.size() > 2 && path[0] == "Material" &&
                path[1].rfind("Region ", 0) == 0 &&
                dynamic_cast<
                  const dealii::ParameterHandler::ExcEntryUndeclared *>(&e) !=
                  nullptr &&
                !region_is_named(path[1].substr(7)))
              {
                std::string regions;
                prm.enter_subsection("Material");
                regions = prm.get("Regions");
                prm.leave_subsection();
                throw InputError("",
                                 "--set '" + o + "': Material/" + path[1] +
                                   ": a region's subsection exists only for "
                                   "a region that Material/Regions names "
                                   "(now '" +
                                   regions + "'); add '" + path[1].substr(7) +
                                   "' to it");
              }
            throw InputError("",
                             "--set '" + o + "': " + join_path(path) + ": " +
                               override_error_message(kind, e, path));
          }
        for (; depth > 0; --depth)
          prm.leave_subsection();
      }
  }



  std::string
  ParameterFile::location(const std::string &entry) const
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
  ParameterFile::describe(const InputError &error) const
  {
    if (error.entry().empty())
      return std::string("error: ") + error.what();
    return "error: " + location(error.entry()) + ": " + error.entry() + ": " +
           error.what();
  }



  const std::string &
  Scene::default_scene_text()
  {
    static const std::string text =
      R"(# The default scene of Spall: a 3D concrete bar (linear elastic, the elastic
# constants of the 48 MPa Hanchak concrete) struck at one end by a smooth
# velocity pulse of 1 m/s. A compressive wave runs along the bar; the lateral
# faces are symmetry planes, so the pulse travels at the p-wave speed.
# Run it with `spall` (no argument) and open spall-output/solution.pvd.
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
