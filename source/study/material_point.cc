#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/interface.h>
#include <spall/material/point_path.h>
#include <spall/output/atomic_file.h>
#include <spall/output/python_plot.h>
#include <spall/study/material_point.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <locale>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace Spall
{
  namespace Study
  {
    using namespace Material;

    namespace
    {
      /** One table: a header of "name [unit]" cells and rows of numbers. */
      struct Table
      {
        std::vector<std::string>         header;
        std::vector<std::vector<double>> rows;
      };

      void
      write_csv(const std::string &filename, const Table &table)
      {
        Output::write_atomically(filename, [&](std::ostream &out) {
          for (std::size_t i = 0; i < table.header.size(); ++i)
            out << (i > 0 ? "," : "") << table.header[i];
          out << '\n';
          char buffer[32];
          for (const std::vector<double> &row : table.rows)
            {
              for (std::size_t i = 0; i < row.size(); ++i)
                {
                  // Ten significant digits, as statistics.csv.
                  // + 0. turns -0 into 0.
                  std::snprintf(buffer, sizeof(buffer), "%.9e", row[i] + 0.);
                  out << (i > 0 ? "," : "") << buffer;
                }
              out << '\n';
            }
        });
      }

      /** The columns of <prefix>.csv after the optional strain rate. */
      std::vector<std::string>
      point_columns(const Interface &model)
      {
        std::vector<std::string> columns = {"time [s]"};
        for (const char *c : {"xx", "yy", "zz", "yz", "xz", "xy"})
          columns.push_back(std::string("eps_") + c + " [-]");
        for (const char *c : {"xx", "yy", "zz", "yz", "xz", "xy"})
          columns.push_back(std::string("sigma_") + c + " [Pa]");
        columns.push_back("pressure [Pa]");
        columns.push_back("von_mises [Pa]");
        // The interface knows no units of state variables: bare names.
        std::vector<std::string> names = model.state_variable_names();
        names.resize(model.n_state_variables());
        for (unsigned int i = 0; i < names.size(); ++i)
          {
            std::string name =
              names[i].empty() ? "state_" + std::to_string(i) : names[i];
            std::replace(name.begin(), name.end(), ',', ';');
            columns.push_back(name);
          }
        return columns;
      }

      /** One row of <prefix>.csv (without the strain rate). */
      std::vector<double>
      point_row(const PointDriver &driver)
      {
        constexpr unsigned int row[6] = {0, 1, 2, 1, 0, 0};
        constexpr unsigned int col[6] = {0, 1, 2, 2, 2, 1};
        const Tensor2          eps    = driver.strain();
        const Tensor2          sigma  = driver.cauchy_stress();
        std::vector<double>    values = {driver.time()};
        for (unsigned int c = 0; c < 6; ++c)
          values.push_back(eps[row[c]][col[c]]);
        for (unsigned int c = 0; c < 6; ++c)
          values.push_back(sigma[row[c]][col[c]]);
        const double p   = -(sigma[0][0] + sigma[1][1] + sigma[2][2]) / 3.;
        double       s_s = 0.;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              const double s = sigma[i][j] + (i == j ? p : 0.);
              s_s += s * s;
            }
        values.push_back(p);
        values.push_back(std::sqrt(1.5 * s_s));
        for (const double q : driver.state())
          values.push_back(q);
        return values;
      }

      /** Join with ", ". */
      std::string
      listed(const std::vector<std::string> &names)
      {
        std::string list;
        for (const std::string &n : names)
          list += (list.empty() ? "" : ", ") + n;
        return list;
      }

      /**
       * Plot the CSV files of @p prefix. Returns false, having said why on
       * @p err, if no interpreter has matplotlib.
       */
      bool
      plot(const PointPathParameters &path,
           std::ostream              &out,
           std::ostream              &err)
      {
        const std::string python = Output::find_python_with_matplotlib();
        if (python.empty())
          {
            err << "spall material-point: NO PLOT MADE: no Python interpreter "
                   "with matplotlib was found (tried "
                << listed(Output::python_candidates())
                << "). The CSV files are written. Install matplotlib (e.g. "
                   "apt-get install python3-matplotlib) or set SPALL_PYTHON "
                   "to an interpreter that has it, then run\n  python3 "
                << SPALL_SOURCE_DIR "/scripts/plot_material_point.py --path '"
                << path.path_name << "'" << (path.rate_sweep ? " --dif" : "")
                << " " << path.output_prefix << "\n";
            return false;
          }

        const std::string script =
          SPALL_SOURCE_DIR "/scripts/plot_material_point.py";
        std::ostringstream fc;
        fc.imbue(std::locale::classic());
        fc.precision(17);
        fc << path.ceb_fip_compressive_strength;
        out << std::flush;
        err << std::flush;
        std::vector<std::string> command = {
          python, script, "--path", path.path_name, "--fc", fc.str()};
        if (path.rate_sweep)
          command.push_back("--dif");
        command.push_back(path.output_prefix);
        const int status = Output::run_program(command, false);
        if (status != 0)
          throw std::runtime_error("the plot script " + script + " run with " +
                                   python + " failed (exit status " +
                                   std::to_string(status) +
                                   "); the CSV files are written");
        return true;
      }
    } // namespace



    void
    declare_point_test_parameters(dealii::ParameterHandler &prm)
    {
      Material::declare_parameters(prm);
      Effects::declare_parameters(prm);
      PointPathParameters::declare_parameters(prm);
    }



    const ParameterFileKind &
    point_test_file_kind()
    {
      static const ParameterFileKind kind{
        &declare_point_test_parameters,
        "material-point file",
        "spall material-point --print-parameters",
        {}};
      return kind;
    }



    double
    ceb_fip_dif(const double strain_rate, const double fc, const bool tension)
    {
      constexpr double fc0 = 10e6;
      if (tension)
        {
          const double ratio = strain_rate / 3e-6;
          const double d     = 1. / (10. + 6. * fc / fc0);
          if (strain_rate <= 30.)
            return std::pow(ratio, 1.016 * d);
          return std::pow(10., 7.11 * d - 2.33) * std::cbrt(ratio);
        }
      const double ratio = strain_rate / 30e-6;
      const double a     = 1. / (5. + 9. * fc / fc0);
      if (strain_rate <= 30.)
        return std::pow(ratio, 1.026 * a);
      return std::pow(10., 6.156 * a - 2.) * std::cbrt(ratio);
    }



    PointTestResult
    run_point_test(const ParameterFile &file,
                   std::ostream        &out,
                   std::ostream        &err)
    {
      // Everything that can be refused is checked before anything runs.
      Effects effects;
      effects.parse_parameters(file.prm);
      const std::vector<std::string> &material_effects =
        Effects::material_effect_names();
      for (const std::string &name : Effects::all_names())
        if (effects.is_on(name) &&
            std::find(material_effects.begin(), material_effects.end(), name) ==
              material_effects.end())
          throw InputError("Effects/" + Effects::entry_name(name),
                           "Effects/" + Effects::entry_name(name) +
                             " = true has no meaning for a single material "
                             "point; only the material effects (" +
                             listed(material_effects) + ") are used");
      {
        file.prm.enter_subsection("Material");
        const std::string regions = file.prm.get("Regions");
        file.prm.leave_subsection();
        if (regions.find_first_not_of(" \t") != std::string::npos)
          throw InputError("Material/Regions",
                           "a material point has one material, the one of "
                           "Material/Model name; leave Regions empty");
      }
      const std::unique_ptr<Interface> model =
        create_material_model(file.prm, effects);
      PointPathParameters path;
      path.parse_parameters(file.prm);

      std::string model_name;
      file.prm.enter_subsection("Material");
      model_name = file.prm.get("Model name");
      file.prm.leave_subsection();
      out << "spall material-point: " << file.name() << ": model '"
          << model_name << "', path '" << path.path_name << "', "
          << effects.banner() << "\n";

      Table table;
      table.header = point_columns(*model);
      if (path.rate_sweep)
        table.header.insert(table.header.begin(), "strain_rate [1/s]");
      Table dif;
      dif.header = {"strain_rate [1/s]",
                    "peak_stress [Pa]",
                    "dif [-]",
                    "ceb_fip_tension [-]",
                    "ceb_fip_compression [-]"};

      PointTestResult                        result;
      std::vector<std::pair<double, double>> peaks;
      for (const double rate : path.strain_rates)
        {
          double     peak   = -std::numeric_limits<double>::infinity();
          const auto first  = table.rows.size();
          const auto record = [&](const PointDriver &driver) {
            std::vector<double> row = point_row(driver);
            if (path.rate_sweep)
              row.insert(row.begin(), rate);
            table.rows.push_back(std::move(row));
            peak = std::max(peak, path.measured_stress(driver.cauchy_stress()));
          };
          try
            {
              path.drive(*model, rate, record);
            }
          catch (const std::runtime_error &error)
            {
              result.completed = false;
              std::ostringstream message;
              message << "at strain rate " << rate << " /s: " << error.what();
              result.message = message.str();
              break;
            }
          out << "  strain rate " << rate
              << " /s: " << table.rows.size() - first - 1
              << " steps, peak stress " << peak << " Pa\n";
          peaks.emplace_back(rate, peak);
        }

      if (result.completed && path.rate_sweep && !(peaks.front().second > 0.))
        {
          result.completed = false;
          std::ostringstream message;
          message << "the peak stress at the slowest rate ("
                  << peaks.front().first << " /s) is " << peaks.front().second
                  << " Pa, not > 0: no dynamic increase factor can be "
                     "formed";
          result.message = message.str();
        }

      const std::filesystem::path directory =
        std::filesystem::path(path.output_prefix).parent_path();
      if (!directory.empty())
        std::filesystem::create_directories(directory);
      const std::string csv = path.output_prefix + ".csv";
      write_csv(csv, table);
      out << "wrote " << csv << " (" << table.rows.size() << " rows)\n";
      if (!result.completed)
        return result;

      if (path.rate_sweep)
        {
          const double fc = path.ceb_fip_compressive_strength;
          for (const auto &[rate, peak] : peaks)
            dif.rows.push_back({rate,
                                peak,
                                peak / peaks.front().second,
                                ceb_fip_dif(rate, fc, true),
                                ceb_fip_dif(rate, fc, false)});
          const std::string dif_csv = path.output_prefix + "-dif.csv";
          write_csv(dif_csv, dif);
          out << "wrote " << dif_csv << "\n";
        }

      if (plot(path, out, err))
        out << "wrote " << path.output_prefix << ".png"
            << (path.rate_sweep ? " and " + path.output_prefix + "-dif.png"
                                : std::string())
            << "\n";
      return result;
    }
  } // namespace Study
} // namespace Spall
