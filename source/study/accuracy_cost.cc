#include <deal.II/base/mpi.h>

#include <spall/output/atomic_file.h>
#include <spall/output/summary_json.h>
#include <spall/scene/study_parameters.h>
#include <spall/study/accuracy_cost.h>
#include <spall/study/driver_tools.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>

namespace Spall
{
  namespace Study
  {



    namespace
    {
      /** The quantity of interest of the run in @p directory, if it has it. */
      std::optional<double>
      measure(const std::string &quantity, const std::string &directory)
      {
        const std::string what = quantity.substr(quantity.find(':') + 1);
        if (quantity.rfind("summary:", 0) == 0)
          return RunSummary::number(directory, what);
        const CsvColumns columns = read_csv_columns(directory + "/probes.csv");
        const auto       column  = columns.find(what);
        if (column == columns.end() || column->second.empty())
          return std::nullopt;
        double peak = 0;
        for (const double v : column->second)
          if (std::isfinite(v))
            peak = std::max(peak, std::abs(v));
        return peak;
      }



      void
      write_csv(const std::string        &filename,
                const AccuracyCostResult &result,
                const std::string        &quantity)
      {
        Output::write_atomically(filename, [&](std::ostream &out) {
          out << "series,discretization,zone,spacing [m],status,"
              << csv_string(quantity)
              << ",error,relative_error [-],wall_time [s],peak_memory [MB],"
                 "n_particles [-],n_fe_cells [-],n_steps [-],pareto,"
                 "directory,message\n";
          for (const StudyRun &run : result.runs)
            {
              const StudySeries    &s = result.series[run.series];
              std::optional<double> relative;
              if (run.error && run.quantity && *run.quantity - *run.error != 0)
                relative = *run.error / std::abs(*run.quantity - *run.error);
              out << csv_string(s.name) << ',' << s.discretization << ','
                  << csv_string(s.zone) << ',' << csv_number(run.spacing) << ','
                  << run.result.status << ',' << csv_number(run.quantity) << ','
                  << csv_number(run.error) << ',' << csv_number(relative) << ','
                  << csv_number(run.summary.wall_time) << ','
                  << csv_number(run.summary.peak_memory_mb) << ','
                  << csv_number(run.summary.n_particles, true) << ','
                  << csv_number(run.summary.n_fe_cells, true) << ','
                  << csv_number(run.summary.n_steps, true) << ','
                  << (run.pareto ? "true" : "false") << ','
                  << csv_string(run.result.output_directory) << ','
                  << csv_string(run.result.message) << '\n';
            }
        });
      }
    } // namespace



    AccuracyCostResult
    accuracy_cost_study(const std::string              &scene_file,
                        const std::vector<std::string> &overrides,
                        std::ostream                   &out,
                        std::ostream                   &err)
    {
      // Rank 0 speaks for all; the other ranks only say what they run.
      DriverOutput      speak(out);
      const std::string command = "spall study";

      const Scene                              base(scene_file, overrides);
      StudyParameters                          study;
      const std::map<std::string, std::string> set_by_driver;
      try
        {
          study.parse_parameters(base.prm);
        }
      catch (const InputError &e)
        {
          throw InputError("", located(base, e, set_by_driver));
        }
      const std::string why = "spall study sets it in every run (subsection "
                              "Study); drop this --set";
      refuse_override(overrides, "Discretization", why);
      refuse_override(overrides, study.resolution_entry, why);
      if (!study.zone_values.empty())
        refuse_override(overrides, study.zone_entry, why);
      const std::map<std::string, std::string> by_study = {
        {"Discretization", "spall study (Study/Discretizations)"},
        {study.resolution_entry, "spall study (Study/Spacings)"},
        {study.zone_entry, "spall study (Study/Zone values)"}};
      const std::string parent = parent_output_directory(base);

      AccuracyCostResult result;
      result.output_directory                  = parent;
      std::vector<std::string> discretizations = study.discretizations;
      if (discretizations.empty())
        discretizations.push_back(base.discretization());
      std::vector<std::string> folders;
      for (const std::string &d : discretizations)
        if (d == "coupled" && !study.zone_values.empty())
          for (std::size_t z = 0; z < study.zone_values.size(); ++z)
            {
              result.series.push_back({"coupled, zone " + std::to_string(z + 1),
                                       d,
                                       study.zone_values[z],
                                       std::nullopt,
                                       std::nullopt});
              folders.push_back("coupled-zone" + std::to_string(z + 1));
            }
        else
          {
            result.series.push_back({d, d, "", std::nullopt, std::nullopt});
            folders.push_back(d);
          }

      // Finest first: the extrapolation takes the first three finished.
      std::vector<double> spacings = study.spacings;
      std::sort(spacings.begin(), spacings.end());
      std::vector<Variant> variants;
      std::vector<Variant> coarsest;
      for (unsigned int s = 0; s < result.series.size(); ++s)
        {
          const StudySeries       &series = result.series[s];
          const std::string       &folder = folders[s];
          std::vector<std::string> set    = {"Discretization=" +
                                             series.discretization};
          if (!series.zone.empty())
            set.push_back(study.zone_entry + "=" + series.zone);
          for (const double h : spacings)
            {
              std::vector<std::string> run = set;
              run.push_back(study.resolution_entry + "=" + exact_text(h));
              variants.push_back({series.name + ", " + study.resolution_entry +
                                    " = " + exact_text(h),
                                  run,
                                  (std::filesystem::path(parent) / folder /
                                   ("h" + exact_text(h)))
                                    .string()});
              result.runs.push_back({{}, s, h, {}, {}, {}, false});
            }
          coarsest.push_back(variants.back());
        }

      VariantOptions options;
      options.command       = command;
      options.resume        = true;
      options.set_by_driver = by_study;
      speak.talk << command << ": " << base.name() << ": checking the scene";
      for (std::size_t s = 0; s < result.series.size(); ++s)
        {
          try
            {
              validate_variant(scene_file, overrides, coarsest[s], options);
            }
          catch (const InputError &e)
            {
              throw InputError("",
                               std::string(e.what()) + " (series " +
                                 result.series[s].name + ")");
            }
        }
      speak.talk << ": valid; " << result.series.size() << " series x "
                 << spacings.size() << " spacings = " << variants.size()
                 << " runs\n";

      if (speak.root)
        std::filesystem::create_directories(parent);
      MPI_Barrier(MPI_COMM_WORLD);
      const std::vector<VariantRun> runs =
        run_variants(scene_file, overrides, variants, options, out);
      for (std::size_t k = 0; k < runs.size(); ++k)
        static_cast<VariantRun &>(result.runs[k]) = runs[k];
      if (!speak.root)
        return result;

      for (StudyRun &run : result.runs)
        {
          run.summary = RunSummary::read(run.result.output_directory);
          if (finished(run.result))
            run.quantity = measure(study.quantity, run.result.output_directory);
        }
      for (unsigned int s = 0; s < result.series.size(); ++s)
        {
          StudySeries        &series = result.series[s];
          std::vector<double> h, q;
          for (const StudyRun &run : result.runs)
            if (run.series == s && run.quantity && h.size() < 3)
              {
                h.push_back(run.spacing);
                q.push_back(*run.quantity);
              }
          series.richardson = richardson(h, q);
          std::vector<double> hs, errors;
          if (study.analytic_value || series.richardson)
            {
              const double reference = study.analytic_value
                                         ? *study.analytic_value
                                         : series.richardson->value;
              for (StudyRun &run : result.runs)
                if (run.series == s && run.quantity)
                  {
                    run.error = *run.quantity - reference;
                    hs.push_back(run.spacing);
                    errors.push_back(*run.error);
                  }
            }
          series.fitted_order = fitted_order(hs, errors);
        }
      {
        std::vector<double>      cost, error;
        std::vector<std::size_t> index;
        for (std::size_t k = 0; k < result.runs.size(); ++k)
          if (result.runs[k].error && result.runs[k].summary.wall_time)
            {
              cost.push_back(*result.runs[k].summary.wall_time);
              error.push_back(std::abs(*result.runs[k].error));
              index.push_back(k);
            }
        const std::vector<bool> front = pareto_front(cost, error);
        for (std::size_t i = 0; i < index.size(); ++i)
          result.runs[index[i]].pareto = front[i];
      }

      const std::string csv  = parent + "/study.csv";
      const std::string json = parent + "/study.json";
      write_csv(csv, result, study.quantity);
      Output::JsonObject summary;
      summary.set("scene", base.name());
      summary.set("quantity_of_interest", study.quantity);
      summary.set("resolution_entry", study.resolution_entry);
      summary.set("spacings", spacings);
      if (study.analytic_value)
        {
          summary.set("reference", "analytic");
          summary.set("analytic_value", *study.analytic_value);
        }
      else
        summary.set("reference",
                    "each series' Richardson extrapolation of its three "
                    "finest finished runs");
      Output::JsonObject all;
      speak.talk << "\n" << command << ": " << study.quantity << "\n";
      for (const StudySeries &series : result.series)
        {
          Output::JsonObject s;
          s.set("discretization", series.discretization);
          s.set("zone", series.zone);
          if (series.richardson)
            {
              s.set("richardson_value", series.richardson->value);
              s.set("richardson_order", series.richardson->order);
              s.set("finest_error_estimate", series.richardson->finest_error);
            }
          else
            {
              s.set_null("richardson_value");
              s.set_null("richardson_order");
              s.set_null("finest_error_estimate");
            }
          if (series.fitted_order)
            s.set("fitted_order", *series.fitted_order);
          else
            s.set_null("fitted_order");
          all.set(series.name, s);

          char line[400];
          std::snprintf(
            line,
            sizeof(line),
            "  %s: fitted order %s, Richardson %s\n",
            series.name.c_str(),
            series.fitted_order
              ? exact_text(std::round(*series.fitted_order * 1000) / 1000)
                  .c_str()
              : "not known",
            series.richardson
              ? ("q0 = " + exact_text(series.richardson->value) + ", order " +
                 exact_text(std::round(series.richardson->order * 1000) /
                            1000) +
                 ", finest error estimate " +
                 exact_text(series.richardson->finest_error))
                  .c_str()
              : "not known (fewer than three finished runs, or "
                "not monotone)");
          speak.talk << line;
        }
      summary.set("series", all);
      summary.write(json);
      speak.talk << "wrote " << csv << " and " << json << "\n";

      result.plotted =
        run_plot_script(command,
                        SPALL_SOURCE_DIR "/scripts/plot_study.py",
                        {parent},
                        "study.csv and study.json",
                        out,
                        err);
      if (result.plotted)
        speak.talk << "wrote " << parent << "/study.png\n";
      return result;
    }
  } // namespace Study
} // namespace Spall
