#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <spall/base/effects.h>
#include <spall/output/atomic_file.h>
#include <spall/output/summary_json.h>
#include <spall/scene/sweep_parameters.h>
#include <spall/study/driver_tools.h>
#include <spall/study/sweep.h>
#include <spall/study/variant_runs.h>


#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

namespace Spall
{
  namespace Study
  {
    namespace
    {
      /**
       * The cells of one CSV line (RFC 4180 quotes, no line breaks inside
       * a cell), trimmed; throws the message of an unterminated quote.
       */
      std::vector<std::string>
      csv_cells(const std::string &line)
      {
        std::vector<std::string> cells(1);
        bool                     quoted = false, was_quoted = false;
        for (std::size_t i = 0; i < line.size(); ++i)
          {
            const char c = line[i];
            if (quoted)
              {
                if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
                  {
                    cells.back() += '"';
                    ++i;
                  }
                else if (c == '"')
                  quoted = false;
                else
                  cells.back() += c;
              }
            else if (c == '"' && dealii::Utilities::trim(cells.back()).empty())
              {
                cells.back().clear();
                quoted = was_quoted = true;
              }
            else if (c == ',')
              {
                cells.back() = was_quoted
                                 ? cells.back()
                                 : dealii::Utilities::trim(cells.back());
                cells.emplace_back();
                was_quoted = false;
              }
            else if (!(was_quoted && (c == ' ' || c == '\t' || c == '\r')))
              cells.back() += c;
          }
        if (quoted)
          throw std::string("a quoted cell is not closed (a citation may "
                            "hold commas inside quotes, not line breaks)");
        if (!was_quoted)
          cells.back() = dealii::Utilities::trim(cells.back());
        return cells;
      }
    } // namespace



    std::vector<ExperimentalPoint>
    read_experimental_points(const std::string &filename)
    {
      std::ifstream in(filename);
      if (!in || std::filesystem::is_directory(filename))
        throw InputError("", filename + ": cannot open the CSV file");
      const auto error = [&](const unsigned int line, const std::string &what) {
        return InputError("",
                          filename + ":" + std::to_string(line) + ": " + what);
      };
      std::vector<ExperimentalPoint> points;
      const std::vector<std::string> wanted = {"striking_velocity",
                                               "residual_velocity",
                                               "citation"};
      std::vector<int>               column(wanted.size(), -1);
      std::size_t                    n_cells = 0;
      bool                           header  = true;
      std::string                    line;
      for (unsigned int number = 1; std::getline(in, line); ++number)
        {
          const std::string text = dealii::Utilities::trim(line);
          if (text.empty() || text[0] == '#')
            continue;
          std::vector<std::string> cells;
          try
            {
              cells = csv_cells(line);
            }
          catch (const std::string &what)
            {
              throw error(number, what);
            }
          if (header)
            {
              for (std::size_t c = 0; c < cells.size(); ++c)
                {
                  // "striking_velocity [m/s]" names striking_velocity.
                  std::string name = dealii::Utilities::trim(
                    cells[c].substr(0, cells[c].find('[')));
                  std::transform(name.begin(),
                                 name.end(),
                                 name.begin(),
                                 [](const unsigned char x) {
                                   return std::tolower(x);
                                 });
                  for (std::size_t w = 0; w < wanted.size(); ++w)
                    if (name == wanted[w])
                      {
                        if (column[w] >= 0)
                          throw error(number,
                                      "the column '" + wanted[w] +
                                        "' is named twice");
                        column[w] = c;
                      }
                }
              for (std::size_t w = 0; w < wanted.size(); ++w)
                if (column[w] < 0)
                  throw error(number,
                              "the header has no column '" + wanted[w] +
                                "' (it needs striking_velocity, "
                                "residual_velocity, citation, in any order)");
              n_cells = cells.size();
              header  = false;
              continue;
            }
          if (cells.size() != n_cells)
            throw error(number,
                        "the line has " + std::to_string(cells.size()) +
                          " cells, the header " + std::to_string(n_cells));
          ExperimentalPoint point;
          for (unsigned int w = 0; w < 2; ++w)
            {
              const std::string &cell  = cells[column[w]];
              double             value = 0;
              std::size_t        used  = 0;
              try
                {
                  value = std::stod(cell, &used);
                }
              catch (...)
                {
                  used = 0;
                }
              if (cell.empty() || used != cell.size() || !std::isfinite(value))
                throw error(number,
                            wanted[w] + ": '" + cell +
                              "' is not a finite number (m/s)");
              if (w == 0 && !(value > 0))
                throw error(number,
                            "striking_velocity: " + cell + " must be > 0");
              if (w == 1 && value < 0)
                throw error(number,
                            "residual_velocity: " + cell +
                              " must be >= 0 (0 for a shot that did not "
                              "perforate)");
              (w == 0 ? point.striking_velocity : point.residual_velocity) =
                value;
            }
          point.citation = cells[column[2]];
          if (point.citation.empty())
            throw error(number,
                        "the citation is empty: say where the point comes "
                        "from");
          points.push_back(point);
        }
      if (header)
        throw error(1, "the file is empty (it needs a header line and points)");
      if (points.empty())
        throw error(1, "the file has a header but no points");
      return points;
    }



    bool
    SweepRun::finished() const
    {
      return Study::finished(result);
    }



    namespace
    {
      /** The figures of a run's summary.json, if it wrote one. */
      void
      read_summary(SweepRun &run)
      {
        const RunSummary summary =
          RunSummary::read(run.result.output_directory);
        run.summary_striking_velocity = summary.striking_velocity;
        run.residual_velocity         = summary.residual_velocity;
        run.max_penetration           = summary.max_penetration;
        run.wall_time                 = summary.wall_time;
        run.perforated                = summary.perforated;
      }



      void
      write_csv(const std::string &filename, const SweepResult &result)
      {
        Output::write_atomically(filename, [&](std::ostream &out) {
          out << "striking_velocity [m/s],residual_velocity [m/s],"
                 "perforated,status,wall_time [s],max_penetration [m],"
                 "directory,message\n";
          for (const SweepRun &run : result.runs)
            out << csv_number(run.summary_striking_velocity
                                ? run.summary_striking_velocity
                                : std::optional<double>(run.striking_velocity))
                << ',' << csv_number(run.residual_velocity) << ','
                << (run.perforated ? (*run.perforated ? "true" : "false") : "")
                << ',' << run.result.status << ',' << csv_number(run.wall_time)
                << ',' << csv_number(run.max_penetration) << ','
                << csv_string(run.result.output_directory) << ','
                << csv_string(run.result.message) << '\n';
        });
      }



      void
      write_json(const std::string                    &filename,
                 const std::string                    &scene,
                 const SweepResult                    &result,
                 const SweepParameters                &parameters,
                 const std::vector<ExperimentalPoint> &experiment)
      {
        Output::JsonObject json;
        json.set("scene", scene);
        json.set("output_directory", result.output_directory);
        std::vector<double>      vs, vr;
        std::vector<std::string> status;
        unsigned int             n_failed = 0, n_finished = 0;
        for (const SweepRun &run : result.runs)
          {
            vs.push_back(run.striking_velocity);
            vr.push_back(run.residual_velocity ? *run.residual_velocity
                                               : std::nan(""));
            status.push_back(run.result.status);
            n_failed += run.result.status == "failed";
            n_finished += run.finished() && run.perforated.has_value();
          }
        json.set("n_runs", static_cast<unsigned int>(result.runs.size()));
        json.set("n_failed", n_failed);
        // The runs the fit and the bracket use.
        json.set("n_finished", n_finished);
        json.set("striking_velocities", vs);
        json.set("residual_velocities", vr);
        json.set("statuses", status);

        const auto optional = [&](Output::JsonObject          &object,
                                  const std::string           &key,
                                  const std::optional<double> &value) {
          if (value)
            object.set(key, *value);
          else
            object.set_null(key);
        };
        if (result.fit)
          {
            const RechtIpsonFit &fit = *result.fit;
            Output::JsonObject   ri;
            ri.set("a", fit.a);
            ri.set("p", fit.p);
            ri.set("p_fixed", fit.p_fixed);
            ri.set("ballistic_limit", fit.ballistic_limit);
            ri.set("rms_residual", fit.rms_residual);
            ri.set("n_points", fit.n_points);
            ri.set("n_perforating", fit.n_perforating);
            json.set("recht_ipson", ri);
            json.set("fit_note",
                     std::string("least squares of Vr = a (Vs^p - Vbl^p)^(1/p) "
                                 "over the finished runs, a run that did not "
                                 "perforate counted as Vr = 0") +
                       (fit.p_fixed ? "; p held at 2: fewer than three runs "
                                      "perforated"
                                    : ""));
          }
        else
          {
            json.set_null("recht_ipson");
            json.set("fit_note",
                     "no fit: fewer than two finished runs perforated; the "
                     "bracket only");
          }
        optional(json, "ballistic_limit", result.limit.value);
        optional(json, "ballistic_limit_uncertainty", result.limit.uncertainty);
        json.set("ballistic_limit_method", result.limit.method);
        json.set("ballistic_limit_note", result.limit.note);
        Output::JsonObject bracket;
        optional(bracket,
                 "highest_non_perforating",
                 result.bracket.highest_non_perforating);
        optional(bracket,
                 "lowest_perforating",
                 result.bracket.lowest_perforating);
        bracket.set("mixed_results", result.bracket.mixed_results());
        json.set("bracket", bracket);
        if (parameters.reference_band)
          {
            json.set("reference_band",
                     std::vector<double>{parameters.reference_band->first,
                                         parameters.reference_band->second});
            json.set("reference_band_label", parameters.reference_band_label);
          }
        if (!parameters.experimental_data.empty())
          {
            Output::JsonObject       data;
            std::vector<double>      evs, evr;
            std::vector<std::string> citation;
            for (const ExperimentalPoint &point : experiment)
              {
                evs.push_back(point.striking_velocity);
                evr.push_back(point.residual_velocity);
                citation.push_back(point.citation);
              }
            data.set("file", parameters.experimental_data);
            data.set("striking_velocity", evs);
            data.set("residual_velocity", evr);
            data.set("citation", citation);
            json.set("experimental_data", data);
          }
        json.write(filename);
      }



      /** "434 m/s": a velocity as the sweep names it. */
      std::string
      speed(const double v)
      {
        return fixed_text(v) + " m/s";
      }



      /** "4.881 m/s": a result, to four digits (the tables have all). */
      std::string
      rounded(const double v)
      {
        char buffer[40];
        std::snprintf(buffer, sizeof(buffer), "%.4g m/s", v + 0.);
        return buffer;
      }
    } // namespace



    SweepResult
    sweep_scene(const std::string              &scene_file,
                const std::vector<std::string> &overrides,
                std::ostream                   &out,
                std::ostream                   &err)
    {
      // Rank 0 speaks for all; the other ranks only say what they run.
      DriverOutput speak(out);

      const Scene                              base(scene_file, overrides);
      const std::map<std::string, std::string> set_by_driver = {
        {"Projectile/Striking velocity",
         "spall sweep (from Sweep/Striking velocities)"}};
      const auto locate = [&](const InputError &e) {
        return located(base, e, set_by_driver);
      };
      refuse_override(overrides,
                      "Projectile/Striking velocity",
                      "spall sweep sets the striking velocity of each run from "
                      "Sweep/Striking velocities; drop this --set (set the "
                      "velocities with --set \"Sweep/Striking velocities=v1, "
                      "v2, ...\")");
      const std::string parent = parent_output_directory(base);

      SweepParameters parameters;
      {
        const std::string scene_directory =
          std::filesystem::path(base.name()).parent_path().string();
        try
          {
            parameters.parse_parameters(base.prm, scene_directory);
            require_free_projectile(base, "spall sweep");
          }
        catch (const InputError &e)
          {
            throw InputError("", locate(e));
          }
      }
      const std::vector<double> &velocities = parameters.striking_velocities;
      if (velocities.empty())
        throw InputError("",
                         base.location("Sweep/Striking velocities") +
                           ": Sweep/Striking velocities: spall sweep needs the "
                           "velocities to run: set Sweep/Striking velocities "
                           "= v1, v2, ... (m/s) in the scene or with --set");
      std::vector<ExperimentalPoint> experiment;
      if (!parameters.experimental_data.empty())
        {
          try
            {
              experiment =
                read_experimental_points(parameters.experimental_data);
            }
          catch (const InputError &e)
            {
              throw InputError("",
                               std::string(e.what()) +
                                 " (the file of Sweep/Experimental data, " +
                                 base.location("Sweep/Experimental data") +
                                 ")");
            }
        }

      // One variant per velocity; the first is checked before anything runs
      // (the velocity changes nothing that set-up checks).
      SweepResult          result;
      std::vector<Variant> variants;
      for (const double v : velocities)
        {
          SweepRun run;
          run.striking_velocity = v;
          run.result.output_directory =
            (std::filesystem::path(parent) / ("v" + fixed_text(v))).string();
          variants.push_back({"Vs = " + speed(v),
                              {"Projectile/Striking velocity=" + fixed_text(v)},
                              run.result.output_directory});
          result.runs.push_back(run);
        }
      speak.talk << "spall sweep: " << base.name() << ": checking the scene\n";
      VariantOptions options;
      options.command       = "spall sweep";
      options.set_by_driver = set_by_driver;
      validate_variant(scene_file, overrides, variants[0], options);
      speak.talk << "  valid; " << velocities.size() << " striking velocit"
                 << (velocities.size() == 1 ? "y" : "ies");
      if (speak.n_ranks > 1)
        speak.talk << " on " << speak.n_ranks
                   << " MPI ranks, one serial run per rank at a time";
      speak.talk << "\n";

      result.output_directory = parent;
      if (speak.root)
        std::filesystem::create_directories(parent);
      MPI_Barrier(MPI_COMM_WORLD);

      const std::vector<VariantRun> runs =
        run_variants(scene_file, overrides, variants, options, out);
      for (std::size_t i = 0; i < runs.size(); ++i)
        result.runs[i].result = runs[i].result;
      if (!speak.root)
        return result;

      std::vector<BallisticPoint> points;
      for (SweepRun &run : result.runs)
        {
          read_summary(run);
          if (run.finished() && run.perforated && run.residual_velocity)
            points.push_back(
              {run.summary_striking_velocity.value_or(run.striking_velocity),
               *run.residual_velocity,
               *run.perforated});
        }
      result.fit     = fit_recht_ipson(points);
      result.bracket = ballistic_bracket(points);
      result.limit   = ballistic_limit(result.bracket, result.fit);

      const std::string csv  = parent + "/sweep.csv";
      const std::string json = parent + "/sweep.json";
      write_csv(csv, result);
      write_json(json, base.name(), result, parameters, experiment);

      out << "\nspall sweep: " << base.name() << "\n";
      for (const SweepRun &run : result.runs)
        {
          out << "  Vs = " << speed(run.striking_velocity) << ": "
              << run.result.status;
          if (run.residual_velocity)
            out << ", Vr = " << rounded(*run.residual_velocity);
          if (run.perforated)
            out << (*run.perforated ? ", perforated" : ", not perforated");
          if (!run.result.message.empty())
            out << " (" << run.result.message << ")";
          out << "\n";
        }
      if (result.fit)
        out << "  Recht-Ipson fit: a = " << result.fit->a
            << ", p = " << result.fit->p
            << (result.fit->p_fixed ? " (held)" : "")
            << ", Vbl = " << rounded(result.fit->ballistic_limit)
            << ", rms residual " << rounded(result.fit->rms_residual) << "\n";
      else
        out << "  no Recht-Ipson fit: fewer than two finished runs "
               "perforated\n";
      out << "  ballistic limit: ";
      if (result.limit.value)
        out << rounded(*result.limit.value);
      else
        out << "not known";
      if (result.limit.uncertainty)
        out << " +- " << rounded(*result.limit.uncertainty);
      out << " (" << result.limit.note << ")\n"
          << "wrote " << csv << " and " << json << "\n";

      result.plotted =
        run_plot_script("spall sweep",
                        SPALL_SOURCE_DIR "/scripts/plot_sweep.py",
                        {parent},
                        "sweep.csv and sweep.json",
                        out,
                        err);
      if (result.plotted)
        out << "wrote " << parent << "/sweep.png\n";
      return result;
    }
  } // namespace Study
} // namespace Spall
