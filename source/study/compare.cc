#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <spall/output/atomic_file.h>
#include <spall/output/output_parameters.h>
#include <spall/study/compare.h>
#include <spall/study/driver_tools.h>
#include <spall/study/variant_runs.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>

namespace Spall
{
  PeakArrival
  peak_and_arrival(const std::vector<double> &time,
                   const std::vector<double> &signal)
  {
    AssertDimension(time.size(), signal.size());
    PeakArrival result;
    for (const double s : signal)
      if (std::isfinite(s))
        result.peak = std::max(result.peak, std::abs(s));
    if (!(result.peak > 0) || !std::isfinite(result.peak))
      return result;
    const double half = 0.5 * result.peak;
    // The last finite sample before the crossing, for the interpolation.
    std::optional<std::size_t> before;
    for (std::size_t i = 0; i < signal.size(); ++i)
      {
        if (!std::isfinite(signal[i]) || !std::isfinite(time[i]))
          continue;
        const double magnitude = std::abs(signal[i]);
        if (magnitude >= half)
          {
            result.has_arrival = true;
            if (!before)
              result.arrival = time[i];
            else
              {
                const double m0 = std::abs(signal[*before]);
                const double w  = (half - m0) / (magnitude - m0);
                result.arrival  = time[*before] + w * (time[i] - time[*before]);
              }
            return result;
          }
        before = i;
      }
    return result;
  }



  namespace
  {
    /** The discretisations compared, in the order they run. */
    const std::vector<std::string> discretizations = {"coupled", "efg", "fe"};

    /**
     * The sections of a run's timers that belong to the time loop; the
     * others ("discretization", "stable time step") are set-up. "internal
     * forces" also holds the one evaluation at t = 0 before the first step.
     */
    const std::vector<std::string> loop_timers = {"internal forces",
                                                  "time integration",
                                                  "velocity constraints",
                                                  "output"};

    using Columns = Study::CsvColumns;



    /** What the table shows of one run; empty where unknown. */
    struct Figures
    {
      std::optional<double> n_fe_cells, n_particles, n_steps, wall_time,
        loop_time, output_time, peak_memory_mb, max_energy_error, kinetic,
        internal;
      /** With a damage model: summary.json's dissipated_energy (J) and
       * damaged_volume (m^3). */
      std::optional<double> dissipated, damaged_volume;
      /** "run" or "process" (peak_memory_scope of summary.json). */
      std::string memory_scope;
      /** Per probe point: "FE" or "particles" (summary.json probe_reads). */
      std::vector<std::string> probe_reads;
      /** Per probe point, from probes.csv. */
      std::vector<std::optional<PeakArrival>> probes;
    };



    /** The figures of the run that wrote into @p directory. */
    Figures
    read_figures(const std::string &directory, const unsigned int n_probes)
    {
      Figures figures;
      figures.probes.resize(n_probes);
      const std::string summary_file = directory + "/summary.json";
      if (!std::filesystem::exists(summary_file))
        return figures;
      boost::property_tree::ptree summary;
      boost::property_tree::read_json(summary_file, summary);
      const auto number = [&](const char *key) {
        const auto value = summary.get_optional<double>(key);
        return value ? std::optional<double>(*value) : std::nullopt;
      };
      const Study::RunSummary run = Study::RunSummary::read(directory);
      figures.n_fe_cells          = run.n_fe_cells;
      figures.n_particles         = run.n_particles;
      figures.n_steps             = run.n_steps;
      figures.wall_time           = run.wall_time;
      figures.peak_memory_mb      = run.peak_memory_mb;
      figures.max_energy_error    = number("max_energy_balance_error");
      figures.kinetic             = number("kinetic_energy");
      figures.internal            = number("internal_energy");
      figures.dissipated          = number("dissipated_energy");
      figures.damaged_volume      = number("damaged_volume");
      figures.memory_scope        = summary.get("peak_memory_scope", "process");
      if (const auto reads = summary.get_child_optional("probe_reads"))
        for (const auto &entry : *reads)
          figures.probe_reads.push_back(entry.second.get_value<std::string>());
      figures.probe_reads.resize(n_probes);
      if (const auto timers = summary.get_child_optional("timers"))
        {
          double loop = 0;
          for (const auto &timer : *timers)
            if (std::find(loop_timers.begin(),
                          loop_timers.end(),
                          timer.first) != loop_timers.end())
              loop += timer.second.get_value<double>();
          figures.loop_time = loop;
          figures.output_time =
            timers->get_optional<double>("output")
              ? std::optional<double>(timers->get<double>("output"))
              : std::optional<double>(0.0);
        }

      if (n_probes > 0)
        {
          const Columns probes =
            Study::read_csv_columns(directory + "/probes.csv");
          const auto time = probes.find("time");
          for (unsigned int p = 0; p < n_probes && time != probes.end(); ++p)
            {
              const auto sxx = probes.find("p" + std::to_string(p) + "_sxx");
              if (sxx != probes.end() && !time->second.empty())
                figures.probes[p] = peak_and_arrival(time->second, sxx->second);
            }
        }
      return figures;
    }



    /** (x - reference) / |reference|, if both are known. */
    std::optional<double>
    relative_difference(const std::optional<double> &x,
                        const std::optional<double> &reference)
    {
      if (!x || !reference || !(std::abs(*reference) > 0))
        return std::nullopt;
      return (*x - *reference) / std::abs(*reference);
    }



    std::string
    format(const char *format, const double value)
    {
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), format, value);
      return buffer;
    }



    /** A Markdown cell: @p printf_format of value * scale, "–" if unknown. */
    std::string
    md_cell(const std::optional<double> &value,
            const char                  *printf_format,
            const double                 scale = 1)
    {
      if (!value || !std::isfinite(*value))
        return "–";
      return format(printf_format, *value * scale + 0.);
    }



    /** A relative difference in per cent for the Markdown table. */
    std::string
    md_percent(const std::optional<double> &difference)
    {
      if (!difference)
        return "";
      return " (" + format("%+.2f", 100 * *difference + 0.) + " %)";
    }



    /** A string as one Markdown table cell. */
    std::string
    md_string(std::string text)
    {
      std::string escaped;
      for (const char c : text)
        escaped += c == '|'    ? std::string("\\|")
                   : c == '\n' ? std::string(" ")
                               : std::string(1, c);
      return escaped;
    }



    /** Whether a run got to the end (completed or stopped by the limit). */
    bool
    finished(const ComparedRun &run)
    {
      return Study::finished(run.result);
    }



    /** Everything the table of a comparison needs. */
    struct Table
    {
      std::string                        scene;
      std::string                        directory;
      std::vector<ComparedRun>           runs;
      std::vector<Figures>               figures;
      unsigned int                       n_probes = 0;
      unsigned int                       dim      = 3;
      std::vector<std::array<double, 3>> probe_points;

      /** Whether a run's material tracks dissipation or damage. */
      bool
      has_dissipation() const
      {
        for (const Figures &f : figures)
          if (f.dissipated || f.damaged_volume)
            return true;
        return false;
      }

      /** The index of the coupled run if it finished, the reference. */
      std::optional<std::size_t>
      reference() const
      {
        for (std::size_t i = 0; i < runs.size(); ++i)
          if (runs[i].discretization == "coupled" && finished(runs[i]))
            return i;
        return std::nullopt;
      }

      /** Relative difference of @p get of run @p i to the reference. */
      template <typename Get>
      std::optional<double>
      difference(const std::size_t i, const Get &get) const
      {
        const auto r = reference();
        if (!r || !finished(runs[i]))
          return std::nullopt;
        return relative_difference(get(figures[i]), get(figures[*r]));
      }
    };



    std::optional<double>
    probe_peak(const Figures &f, const unsigned int p)
    {
      if (!f.probes[p])
        return std::nullopt;
      return f.probes[p]->peak;
    }



    std::optional<double>
    probe_arrival(const Figures &f, const unsigned int p)
    {
      if (!f.probes[p] || !f.probes[p]->has_arrival)
        return std::nullopt;
      return f.probes[p]->arrival;
    }



    void
    write_csv(const std::string &filename, const Table &table)
    {
      Output::write_atomically(filename, [&](std::ostream &out) {
        out << "discretization,status,n_fe_cells [-],n_particles [-],"
               "n_steps [-],wall_time [s],step_loop_time [s],"
               "peak_memory [MB],max_energy_balance_error [-]";
        if (table.n_probes > 0)
          for (unsigned int p = 0; p < table.n_probes; ++p)
            {
              const std::string q = "p" + std::to_string(p) + "_";
              out << ',' << q << "peak_abs_sxx [Pa]," << q
                  << "peak_abs_sxx_rel_diff [-]," << q << "arrival_time [s],"
                  << q << "arrival_time_rel_diff [-]";
            }
        else
          out << ",final_kinetic_energy [J],final_kinetic_energy_rel_diff [-],"
                 "final_internal_energy [J],final_internal_energy_rel_diff [-]";
        for (unsigned int p = 0; p < table.n_probes; ++p)
          out << ",p" << p << "_reads";
        if (table.has_dissipation())
          out << ",dissipated_energy [J],damaged_volume [m^3]";
        out << ",message\n";

        for (std::size_t i = 0; i < table.runs.size(); ++i)
          {
            const ComparedRun &run = table.runs[i];
            const Figures     &f   = table.figures[i];
            out << run.discretization << ',' << run.result.status << ','
                << Study::csv_number(f.n_fe_cells, true) << ','
                << Study::csv_number(f.n_particles, true) << ','
                << Study::csv_number(f.n_steps, true) << ','
                << Study::csv_number(f.wall_time) << ','
                << Study::csv_number(f.loop_time) << ','
                << Study::csv_number(f.peak_memory_mb) << ','
                << Study::csv_number(f.max_energy_error);
            if (table.n_probes > 0)
              for (unsigned int p = 0; p < table.n_probes; ++p)
                {
                  const auto peak = [p](const Figures &g) {
                    return probe_peak(g, p);
                  };
                  const auto arrival = [p](const Figures &g) {
                    return probe_arrival(g, p);
                  };
                  out << ',' << Study::csv_number(peak(f)) << ','
                      << Study::csv_number(table.difference(i, peak)) << ','
                      << Study::csv_number(arrival(f)) << ','
                      << Study::csv_number(table.difference(i, arrival));
                }
            else
              {
                const auto kinetic = [](const Figures &g) { return g.kinetic; };
                const auto internal = [](const Figures &g) {
                  return g.internal;
                };
                out << ',' << Study::csv_number(f.kinetic) << ','
                    << Study::csv_number(table.difference(i, kinetic)) << ','
                    << Study::csv_number(f.internal) << ','
                    << Study::csv_number(table.difference(i, internal));
              }
            for (const std::string &reads : f.probe_reads)
              out << ',' << reads;
            if (table.has_dissipation())
              out << ',' << Study::csv_number(f.dissipated) << ','
                  << Study::csv_number(f.damaged_volume);
            out << ',' << Study::csv_string(run.result.message) << '\n';
          }
      });
    }



    /**
     * "coupled is N x cheaper than efg (wall time efg/coupled = N)", or
     * why the ratio is not known.
     */
    std::string
    cost_line(const Table &table, const std::size_t i)
    {
      const std::string &name = table.runs[i].discretization;
      const auto         r    = table.reference();
      if (!r)
        return "Wall time " + name + "/coupled: – (the coupled run failed).";
      if (!finished(table.runs[i]))
        return "Wall time " + name + "/coupled: – (the " + name +
               " run failed).";
      const auto &wall      = table.figures[i].wall_time;
      const auto &reference = table.figures[*r].wall_time;
      if (!wall || !reference || !(*reference > 0) || !(*wall > 0))
        return "Wall time " + name + "/coupled: – (no wall time).";
      const double ratio = *wall / *reference;
      return "Wall time " + name + "/coupled = " + format("%.3g", ratio) +
             ": coupled is " + format("%.3g", ratio >= 1 ? ratio : 1 / ratio) +
             " x " + (ratio >= 1 ? "cheaper" : "more expensive") + " than " +
             name + ".";
    }



    void
    write_markdown(const std::string &filename, const Table &table)
    {
      Output::write_atomically(filename, [&](std::ostream &out) {
        out << "# spall compare: " << table.scene << "\n\n"
            << "Discretization = coupled, efg, fe; each run's own output "
               "is in `"
            << table.directory << "/<discretization>/`.\n\n";

        out << "| discretization | status | FE cells | particles | steps | "
               "wall time [s] | step loop [s] | peak memory [MB] | "
               "max energy balance error |";
        std::string rule = "|---|---|---:|---:|---:|---:|---:|---:|---:|";
        if (table.n_probes > 0)
          for (unsigned int p = 0; p < table.n_probes; ++p)
            {
              out << " p" << p << " peak \\|σxx\\| [MPa] | p" << p
                  << " arrival [µs] |";
              rule += "---:|---:|";
            }
        else
          {
            out << " final kinetic energy [J] | final internal energy [J] |";
            rule += "---:|---:|";
          }
        if (table.n_probes > 0)
          {
            out << " probes read |";
            rule += "---|";
          }
        if (table.has_dissipation())
          {
            out << " dissipated energy [J] | damaged volume [m^3] |";
            rule += "---:|---:|";
          }
        out << "\n" << rule << "\n";

        for (std::size_t i = 0; i < table.runs.size(); ++i)
          {
            const ComparedRun &run    = table.runs[i];
            const Figures     &f      = table.figures[i];
            std::string        status = run.result.status;
            if (!run.result.message.empty())
              status += ": " + run.result.message;
            out << "| " << run.discretization << " | " << md_string(status)
                << " | " << md_cell(f.n_fe_cells, "%.0f") << " | "
                << md_cell(f.n_particles, "%.0f") << " | "
                << md_cell(f.n_steps, "%.0f") << " | "
                << md_cell(f.wall_time, "%.3g") << " | "
                << md_cell(f.loop_time, "%.3g") << " | "
                << md_cell(f.peak_memory_mb, "%.1f") << " | "
                << md_cell(f.max_energy_error, "%.2e") << " |";
            if (table.n_probes > 0)
              for (unsigned int p = 0; p < table.n_probes; ++p)
                {
                  const auto peak = [p](const Figures &g) {
                    return probe_peak(g, p);
                  };
                  const auto arrival = [p](const Figures &g) {
                    return probe_arrival(g, p);
                  };
                  out << ' ' << md_cell(peak(f), "%.4g", 1e-6)
                      << md_percent(table.difference(i, peak)) << " | "
                      << md_cell(arrival(f), "%.4g", 1e6)
                      << md_percent(table.difference(i, arrival)) << " |";
                }
            else
              {
                const auto kinetic = [](const Figures &g) { return g.kinetic; };
                const auto internal = [](const Figures &g) {
                  return g.internal;
                };
                out << ' ' << md_cell(f.kinetic, "%.4g")
                    << md_percent(table.difference(i, kinetic)) << " | "
                    << md_cell(f.internal, "%.4g")
                    << md_percent(table.difference(i, internal)) << " |";
              }
            if (table.n_probes > 0)
              {
                std::string reads;
                for (unsigned int p = 0; p < table.n_probes; ++p)
                  reads += (p > 0 ? ", " : "") + std::string("p") +
                           std::to_string(p) + ": " +
                           (f.probe_reads[p].empty() ? "–" : f.probe_reads[p]);
                out << ' ' << reads << " |";
              }
            if (table.has_dissipation())
              out << ' ' << md_cell(f.dissipated, "%.4g") << " | "
                  << md_cell(f.damaged_volume, "%.4g") << " |";
            out << "\n";
          }

        out << "\n";
        for (std::size_t i = 0; i < table.runs.size(); ++i)
          if (table.runs[i].discretization != "coupled")
            out << cost_line(table, i) << "\n";

        out << "\nHow to read it:\n\n"
            << "- wall time: from the start of the run's set-up to its "
               "summary (summary.json `wall_time`); step loop: the sum of "
               "the time-loop timers of summary.json (";
        for (std::size_t t = 0; t < loop_timers.size(); ++t)
          out << (t > 0 ? ", " : "") << loop_timers[t];
        out << "); the rest of the wall time is set-up (timers "
               "discretization and stable time step, and untimed work such "
               "as probes and opening the output files). Of the step loop, "
               "writing output took";
        for (std::size_t i = 0; i < table.runs.size(); ++i)
          out << (i > 0 ? "," : "") << " " << table.runs[i].discretization
              << " " << md_cell(table.figures[i].output_time, "%.3g") << " s";
        out << " (`--set \"Output/Write particles=false\" --set \"Output/Write "
               "FE mesh=false\"` times the "
               "computation alone).\n"
            << "- peak memory: peak resident set size of the run, 1 MB = "
               "10^6 bytes";
        bool process_scope = false;
        for (const Figures &f : table.figures)
          process_scope |= f.peak_memory_mb && f.memory_scope != "run";
        if (process_scope)
          out << " (could not be reset between the runs here: each value is "
                 "the largest of the process so far, so a later run shows at "
                 "least the peak of an earlier one)";
        out << ".\n";
        if (table.n_probes > 0)
          {
            out << "- probes: ";
            for (unsigned int p = 0; p < table.n_probes; ++p)
              {
                out << (p > 0 ? ", " : "") << "p" << p << " = (";
                for (unsigned int d = 0; d < table.dim; ++d)
                  out << (d > 0 ? ", " : "")
                      << format("%g", table.probe_points[p][d]);
                out << ")";
              }
            out << " m. peak |σxx|: the largest |sxx| of probes.csv; "
                   "arrival: the first time |sxx| reaches half of that "
                   "peak (linear between the rows of probes.csv, so within "
                   "one statistics interval). probes read: whether a probe "
                   "interpolates the FE mesh (its cell's mean stress) or "
                   "the particles (MLS), summary.json `probe_reads`.\n";
          }
        else
          out << "- the scene has no probe points: the quantity of "
                 "interest is the kinetic and internal energy at the end "
                 "(summary.json).\n";
        if (table.has_dissipation())
          out << "- dissipated energy: what the material dissipated at the "
                 "end (summary.json `dissipated_energy`); damaged volume: "
                 "the integral of the damage over the body, the volume of "
                 "fully damaged material it amounts to (summary.json "
                 "`damaged_volume`).\n";
        out << "- (±x %): relative difference to the coupled run, "
               "(value - coupled) / |coupled|.\n";
      });
    }
  } // namespace



  CompareResult
  compare_scene(const std::string              &scene_file,
                const std::vector<std::string> &overrides,
                std::ostream                   &out,
                std::ostream                   &err)
  {
    Study::DriverOutput speak(out);
    const bool          root = speak.root;
    std::ostream       &talk = speak.talk;
    const Scene         base(scene_file, overrides);
    Study::refuse_override(overrides,
                           "Discretization",
                           "spall compare runs the scene with every "
                           "Discretization (coupled, efg, fe) itself; drop "
                           "this --set");
    const std::string parent = Study::parent_output_directory(base);

    // Each run on all ranks (fe runs on several), one after the other.
    Study::VariantOptions options;
    options.command = "spall compare";
    options.spread  = false;

    // Check all three before anything runs or is written.
    CompareResult               result;
    std::vector<Study::Variant> valid;
    std::vector<std::size_t>    valid_index;
    std::vector<std::string>    errors;
    talk << "spall compare: " << base.name() << ": checking the scene with "
         << "Discretization = coupled, efg, fe\n";
    for (const std::string &d : discretizations)
      {
        const Study::Variant variant{
          "Discretization = " + d,
          {"Discretization=" + d},
          (std::filesystem::path(parent) / d).string(),
          {{"Discretization", "spall compare (Discretization = " + d + ")"}}};
        ComparedRun run{d, {"", "", variant.directory}};
        try
          {
            Study::validate_variant(scene_file, overrides, variant, options);
            talk << "  " << d << ": valid\n";
            valid.push_back(variant);
            valid_index.push_back(result.runs.size());
          }
        catch (const InputError &e)
          {
            run.result.status  = "failed";
            run.result.message = e.what();
            errors.push_back(run.result.message);
            talk << "  " << d << ": not valid: " << run.result.message << "\n";
          }
        result.runs.push_back(run);
      }
    if (errors.size() == discretizations.size())
      {
        // One message per different error; the first as usual.
        std::string message = errors[0];
        for (std::size_t i = 1; i < errors.size(); ++i)
          if (std::find(errors.begin(), errors.begin() + i, errors[i]) ==
              errors.begin() + i)
            message +=
              "\nspall: error: with Discretization = " + discretizations[i] +
              ": " + errors[i];
        throw InputError("", message);
      }

    result.output_directory = parent;
    if (root)
      std::filesystem::create_directories(parent);
    for (const ComparedRun &run : result.runs)
      if (run.result.status == "failed")
        talk << "\nspall compare: Discretization = " << run.discretization
             << " skipped (not valid)\n";
    const std::vector<Study::VariantRun> runs =
      Study::run_variants(scene_file, overrides, valid, options, out);
    for (std::size_t k = 0; k < runs.size(); ++k)
      result.runs[valid_index[k]].result = runs[k].result;
    if (!root)
      return result;

    Table table;
    table.scene     = base.name();
    table.directory = parent;
    table.runs      = result.runs;
    table.dim       = base.dimension();
    {
      Output::Parameters output;
      output.parse_parameters(base.prm, base.dimension());
      table.probe_points = output.probe_points;
      table.n_probes     = output.probe_points.size();
    }
    for (const ComparedRun &run : result.runs)
      table.figures.push_back(
        read_figures(run.result.output_directory, table.n_probes));

    const std::string csv = parent + "/compare.csv";
    const std::string md  = parent + "/compare.md";
    write_csv(csv, table);
    write_markdown(md, table);
    out << "\n"
        << std::ifstream(md).rdbuf() << "\nwrote " << csv << " and " << md
        << "\n";

    result.plotted =
      Study::run_plot_script("spall compare",
                             SPALL_SOURCE_DIR "/scripts/plot_compare.py",
                             {parent},
                             "compare.csv and compare.md",
                             out,
                             err);
    if (result.plotted)
      out << "wrote " << parent << "/compare.png\n";
    return result;
  }
} // namespace Spall
