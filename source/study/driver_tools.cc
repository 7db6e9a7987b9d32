#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <spall/base/effects.h>
#include <spall/output/python_plot.h>
#include <spall/study/driver_tools.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <stdexcept>

namespace Spall
{
  namespace Study
  {
    void
    refuse_override(const std::vector<std::string> &overrides,
                    const std::string              &entry,
                    const std::string              &why)
    {
      for (const std::string &o : overrides)
        {
          // "Sub / Entry = v" names the same entry as "Sub/Entry=v".
          std::string path;
          for (const std::string &part :
               dealii::Utilities::split_string_list(o.substr(0, o.find('=')),
                                                    '/'))
            path += (path.empty() ? "" : "/") + part;
          if (path == entry)
            throw InputError("", "--set '" + o + "': " + why);
        }
    }



    DriverOutput::DriverOutput(std::ostream &out)
      : rank(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD))
      , n_ranks(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD))
      , root(rank == 0)
      , silent(nullptr)
      , talk(root ? out : silent)
    {}



    bool
    finished(const RunResult &result)
    {
      return result.status == "completed" || result.status == "step limit";
    }



    std::string
    exact_text(const double value)
    {
      char       buffer[64];
      const auto end = std::to_chars(buffer, buffer + sizeof(buffer), value);
      return std::string(buffer, end.ptr);
    }



    std::string
    fixed_text(const double value)
    {
      char       buffer[400];
      const auto end = std::to_chars(buffer,
                                     buffer + sizeof(buffer),
                                     value,
                                     std::chars_format::fixed);
      return std::string(buffer, end.ptr);
    }



    void
    require_free_projectile(const Scene &scene, const std::string &command)
    {
      Effects effects;
      effects.parse_parameters(scene.prm);
      if (!effects.contact)
        throw InputError("Effects/Contact",
                         command +
                           " varies the striking velocity of the projectile, "
                           "and this scene has none: set Effects/Contact = "
                           "true and describe the projectile in subsection "
                           "Projectile");
      scene.prm.enter_subsection("Projectile");
      const bool prescribed = scene.prm.get_bool("Prescribed path");
      scene.prm.leave_subsection();
      if (prescribed)
        throw InputError("Projectile/Prescribed path",
                         "a projectile on a prescribed path keeps its striking "
                         "velocity, so " +
                           command + " would measure nothing: set it to false");
    }



    std::string
    parent_output_directory(const Scene &scene)
    {
      scene.prm.enter_subsection("Output");
      const std::string parent = scene.prm.get("Output directory");
      scene.prm.leave_subsection();
      if (parent.empty())
        throw InputError("",
                         scene.location("Output/Output directory") +
                           ": Output/Output directory: the output directory "
                           "must not be empty");
      return parent;
    }



    std::string
    located(const Scene                              &base,
            const InputError                         &error,
            const std::map<std::string, std::string> &set_by_driver)
    {
      if (error.entry().empty())
        return error.what();
      const auto        driver = set_by_driver.find(error.entry());
      const std::string where  = driver != set_by_driver.end()
                                   ? driver->second
                                   : base.location(error.entry());
      return where + ": " + error.entry() + ": " + error.what();
    }



    CsvColumns
    read_csv_columns(const std::string &filename)
    {
      CsvColumns    columns;
      std::ifstream in(filename);
      std::string   line;
      if (!std::getline(in, line))
        return columns;
      std::vector<std::string> names;
      for (const std::string &cell : dealii::Utilities::split_string_list(line))
        {
          names.push_back(cell.substr(0, cell.find(" [")));
          columns[names.back()];
        }
      while (std::getline(in, line))
        {
          const auto cells = dealii::Utilities::split_string_list(line);
          if (cells.size() != names.size())
            break;
          for (std::size_t i = 0; i < cells.size(); ++i)
            columns[names[i]].push_back(std::strtod(cells[i].c_str(), nullptr));
        }
      return columns;
    }



    std::string
    csv_number(const std::optional<double> &value, const bool integer)
    {
      if (!value || !std::isfinite(*value))
        return "";
      char buffer[64];
      // + 0.: no "-0".
      std::snprintf(buffer,
                    sizeof(buffer),
                    integer ? "%.0f" : "%.9e",
                    *value + 0.);
      return buffer;
    }



    std::string
    csv_string(std::string text)
    {
      for (char &c : text)
        if (c == '\n' || c == '\r')
          c = ' ';
      if (text.find_first_of(",\"") == std::string::npos)
        return text;
      std::string quoted = "\"";
      for (const char c : text)
        quoted += (c == '"' ? std::string("\"\"") : std::string(1, c));
      return quoted + "\"";
    }



    bool
    run_plot_script(const std::string              &command,
                    const std::string              &script,
                    const std::vector<std::string> &arguments,
                    const std::string              &written,
                    std::ostream                   &out,
                    std::ostream                   &err)
    {
      std::string arguments_text;
      for (const std::string &a : arguments)
        arguments_text += " " + a;
      const std::string python = Output::find_python_with_matplotlib();
      if (python.empty())
        {
          std::string tried;
          for (const std::string &p : Output::python_candidates())
            tried += (tried.empty() ? "" : ", ") + p;
          err << command
              << ": NO PLOT MADE: no Python interpreter with matplotlib was "
                 "found (tried "
              << tried << "). " << written
              << " are written. Install matplotlib (e.g. apt-get install "
                 "python3-matplotlib) or set SPALL_PYTHON to an interpreter "
                 "that has it, then run\n  python3 "
              << script << arguments_text << "\n";
          return false;
        }
      out << std::flush;
      err << std::flush;
      std::vector<std::string> argv = {python, script};
      argv.insert(argv.end(), arguments.begin(), arguments.end());
      const int status = Output::run_program(argv, false);
      if (status != 0)
        throw std::runtime_error("the plot script " + script + " run with " +
                                 python + " failed (exit status " +
                                 std::to_string(status) + "); " + written +
                                 " are written");
      return true;
    }
  } // namespace Study
} // namespace Spall
