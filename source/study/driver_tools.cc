#include <deal.II/base/utilities.h>

#include <spall/output/python_plot.h>
#include <spall/study/driver_tools.h>

#include <cmath>
#include <cstdio>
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
