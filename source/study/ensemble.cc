#include <deal.II/base/mpi.h>

#include <spall/output/atomic_file.h>
#include <spall/output/summary_json.h>
#include <spall/scene/sweep_parameters.h>
#include <spall/stochastic/parameters.h>
#include <spall/study/driver_tools.h>
#include <spall/study/ensemble.h>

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
    double
    percentile(const std::vector<double> &sorted, const double p)
    {
      const double      h = p * (sorted.size() - 1);
      const std::size_t k = static_cast<std::size_t>(std::floor(h));
      if (k + 1 >= sorted.size())
        return sorted.back();
      return sorted[k] + (h - k) * (sorted[k + 1] - sorted[k]);
    }



    double
    student_t_975(const unsigned int nu)
    {
      // Tabulated where the expansion is not yet within 1e-3.
      static const double exact[] = {12.7062047,
                                     4.30265273,
                                     3.18244631,
                                     2.77644511};
      if (nu >= 1 && nu <= 4)
        return exact[nu - 1];
      // Abramowitz and Stegun 26.7.5 about z = the normal 97.5 % quantile.
      const double z = 1.959963984540054, z2 = z * z, n = nu;
      const double g1 = (z2 + 1) * z / 4;
      const double g2 = ((5 * z2 + 16) * z2 + 3) * z / 96;
      const double g3 = (((3 * z2 + 19) * z2 + 17) * z2 - 15) * z / 384;
      const double g4 =
        ((((79 * z2 + 776) * z2 + 1482) * z2 - 1920) * z2 - 945) * z / 92160;
      return z + g1 / n + g2 / (n * n) + g3 / (n * n * n) +
             g4 / (n * n * n * n);
    }



    SampleStatistics
    SampleStatistics::of(const std::vector<double> &values)
    {
      SampleStatistics s;
      s.n = values.size();
      if (s.n == 0)
        return s;
      std::vector<double> sorted = values;
      std::sort(sorted.begin(), sorted.end());
      // In the samples' order, so that the sum is the same on any machine.
      for (const double v : values)
        s.mean += v;
      s.mean /= s.n;
      if (s.n > 1)
        {
          double squares = 0;
          for (const double v : values)
            squares += (v - s.mean) * (v - s.mean);
          s.sd              = std::sqrt(squares / (s.n - 1));
          s.ci95_half_width = student_t_975(s.n - 1) * s.sd / std::sqrt(s.n);
        }
      s.min = sorted.front();
      s.max = sorted.back();
      s.p5  = percentile(sorted, 0.05);
      s.p50 = percentile(sorted, 0.50);
      s.p95 = percentile(sorted, 0.95);
      return s;
    }



    namespace
    {
      /**
       * The residual velocity as the statistics count it: 0 for a shot
       * that did not perforate (the convention of the ballistic-limit fit);
       * none if the run did not finish or has no projectile.
       */
      std::optional<double>
      counted_residual(const EnsembleRun &run)
      {
        if (!finished(run.result) || !run.summary.residual_velocity ||
            !run.summary.perforated)
          return std::nullopt;
        return *run.summary.perforated ? *run.summary.residual_velocity : 0.;
      }



      /** The runs of one velocity (all, when there is no sweep). */
      std::vector<const EnsembleRun *>
      runs_at(const EnsembleResult &result, const std::optional<double> &v)
      {
        std::vector<const EnsembleRun *> at;
        for (const EnsembleRun &run : result.runs)
          if (run.nominal_velocity == v)
            at.push_back(&run);
        return at;
      }



      void
      write_samples_csv(const std::string            &filename,
                        const Stochastic::Parameters &stochastic,
                        const EnsembleResult         &result,
                        const bool                    test_mode)
      {
        Output::write_atomically(filename, [&](std::ostream &out) {
          out << "sample";
          for (const auto &e : stochastic.entries)
            out << ',' << csv_string(e.entry);
          out << ",striking_velocity [m/s],residual_velocity [m/s],"
                 "perforated,status,wall_time [s],message\n";
          for (const EnsembleRun &run : result.runs)
            {
              if (!run.sample)
                continue;
              out << *run.sample;
              for (const double v : run.values)
                out << ',' << exact_text(v);
              const auto vs   = run.summary.striking_velocity
                                  ? run.summary.striking_velocity
                                  : run.nominal_velocity;
              const bool done = finished(run.result);
              out << ',' << csv_number(done ? vs : std::nullopt) << ','
                  << csv_number(done ? run.summary.residual_velocity
                                     : std::nullopt)
                  << ','
                  << (done && run.summary.perforated
                        ? (*run.summary.perforated ? "true" : "false")
                        : "")
                  << ',' << run.result.status << ','
                  << csv_number(test_mode || !done ? std::nullopt
                                                   : run.summary.wall_time)
                  << ',' << csv_string(run.result.message) << '\n';
            }
        });
      }



      Output::JsonObject
      statistics_json(const SampleStatistics &s)
      {
        Output::JsonObject json;
        json.set("n", s.n);
        if (s.n == 0)
          return json;
        json.set("mean", s.mean);
        json.set("sd", s.sd);
        json.set("min", s.min);
        json.set("max", s.max);
        json.set("p5", s.p5);
        json.set("p50", s.p50);
        json.set("p95", s.p95);
        json.set("mean_ci95_half_width", s.ci95_half_width);
        return json;
      }
    } // namespace



    EnsembleResult
    ensemble_scene(const std::string              &scene_file,
                   const std::vector<std::string> &overrides,
                   std::ostream                   &out,
                   std::ostream                   &err)
    {
      // Rank 0 speaks for all; the other ranks only say what they run.
      DriverOutput      speak(out);
      const std::string command = "spall ensemble";

      const Scene                        base(scene_file, overrides);
      Stochastic::Parameters             stochastic;
      SweepParameters                    sweep;
      std::map<std::string, std::string> set_by_driver = {
        {"Projectile/Striking velocity",
         "spall ensemble (from Sweep/Striking velocities)"}};
      const auto locate = [&](const InputError &e) {
        return located(base, e, set_by_driver);
      };
      try
        {
          stochastic.parse_parameters(base.prm);
          sweep.parse_parameters(
            base.prm,
            std::filesystem::path(base.name()).parent_path().string());
        }
      catch (const InputError &e)
        {
          throw InputError("", locate(e));
        }
      const std::string parent = parent_output_directory(base);
      const std::string list   = "Stochastic/Parameters";
      if (stochastic.entries.empty() && stochastic.fields.empty())
        throw InputError("",
                         base.location(list) + ": " + list +
                           ": spall ensemble needs the entries to sample: "
                           "set Stochastic/Parameters = Sub/Entry: "
                           "distribution; ... (or Stochastic/Random fields) "
                           "in the scene or with --set");
      if (!stochastic.fields.empty())
        {
          refuse_override(overrides,
                          "Stochastic/Field sample",
                          "spall ensemble sets it for each sample (the "
                          "realisation of Stochastic/Random fields); drop "
                          "this --set");
          set_by_driver["Stochastic/Field sample"] =
            "spall ensemble (the sample's realisation of "
            "Stochastic/Random fields)";
        }
      const std::vector<double> &velocities = sweep.striking_velocities;
      if (!velocities.empty())
        {
          try
            {
              require_free_projectile(base, command);
            }
          catch (const InputError &e)
            {
              throw InputError("", locate(e));
            }
          refuse_override(overrides,
                          "Projectile/Striking velocity",
                          "spall ensemble sets the striking velocity of each "
                          "run from Sweep/Striking velocities; drop this "
                          "--set");
        }

      // Each sampled entry must be one of the scene's, set by nobody else;
      // it is set to its median here to find out.
      for (std::size_t j = 0; j < stochastic.entries.size(); ++j)
        {
          const std::string &entry = stochastic.entries[j].entry;
          const std::string  which = base.location(list) + ": " + list +
                                    ": parameter " + std::to_string(j + 1) +
                                    " (" + entry + "): ";
          refuse_override(overrides,
                          entry,
                          "spall ensemble samples this entry "
                          "(Stochastic/Parameters); drop this --set");
          if (entry == "Projectile/Striking velocity" && !velocities.empty())
            throw InputError("",
                             which +
                               "the velocity is also swept (Sweep/Striking "
                               "velocities): sample it or sweep it");
          if (entry.rfind("Stochastic/", 0) == 0 ||
              entry.rfind("Sweep/", 0) == 0 ||
              entry == "Output/Output directory")
            throw InputError("",
                             which + "the ensemble's own entries cannot be "
                                     "sampled");
          std::vector<std::string> check = overrides;
          check.push_back(
            entry + "=" +
            exact_text(stochastic.entries[j].distribution.median()));
          try
            {
              const Scene scene(scene_file, check);
            }
          catch (const InputError &e)
            {
              // "--set 'X=v': X: what" -> "what".
              std::string what = e.what();
              const auto  cut  = what.find(entry + ": ");
              if (what.rfind("--set '", 0) == 0 && cut != std::string::npos)
                what = what.substr(cut + entry.size() + 2);
              throw InputError("", which + what);
            }
          set_by_driver[entry] = "spall ensemble (sample of " + entry +
                                 " from Stochastic/Parameters, " +
                                 base.location(list) + ")";
        }

      // The runs: per velocity, the deterministic one, then the samples.
      const auto     samples = stochastic.samples();
      EnsembleResult result;
      result.output_directory = parent;
      std::vector<Variant>               variants;
      std::vector<std::optional<double>> levels;
      for (const double v : velocities)
        levels.emplace_back(v);
      if (levels.empty())
        levels.emplace_back();
      for (const auto &v : levels)
        {
          const std::filesystem::path dir =
            v ? std::filesystem::path(parent) / ("v" + fixed_text(*v))
              : std::filesystem::path(parent);
          const std::string at = v ? " at Vs = " + fixed_text(*v) + " m/s" : "";
          std::vector<std::string> common;
          if (v)
            common.push_back("Projectile/Striking velocity=" + fixed_text(*v));
          if (stochastic.deterministic_run)
            {
              variants.push_back({"deterministic run" + at,
                                  common,
                                  (dir / "deterministic").string()});
              result.runs.push_back({{}, v, std::nullopt, {}, {}});
            }
          for (unsigned int i = 0; i < stochastic.n_samples; ++i)
            {
              std::vector<std::string> set = common;
              for (std::size_t j = 0; j < stochastic.entries.size(); ++j)
                set.push_back(stochastic.entries[j].entry + "=" +
                              exact_text(samples[i][j]));
              // The fields' realisation of sample i (a function of the
              // seed and i only, as the scalars are).
              if (!stochastic.fields.empty())
                set.push_back("Stochastic/Field sample=" + std::to_string(i));
              variants.push_back(
                {"sample " + std::to_string(i) + at,
                 set,
                 (dir / ("sample-" + std::to_string(i))).string()});
              result.runs.push_back({{}, v, i, samples[i], {}});
            }
        }

      speak.talk << command << ": " << base.name() << ": checking the scene\n";
      VariantOptions options;
      options.command       = command;
      options.resume        = true;
      options.run_limit     = stochastic.run_limit;
      options.set_by_driver = set_by_driver;
      validate_variant(scene_file, overrides, variants.back(), options);
      speak.talk << "  valid; " << stochastic.n_samples << " samples ("
                 << (stochastic.sampling ==
                         Stochastic::Sampling::latin_hypercube
                       ? "latin hypercube"
                       : "monte carlo")
                 << ", seed " << stochastic.seed << ") of";
      for (const auto &e : stochastic.entries)
        speak.talk << " " << e.entry << " ~ " << e.distribution.description()
                   << ";";
      speak.talk << " " << levels.size() << " striking velocit"
                 << (levels.size() == 1 ? "y" : "ies") << ", "
                 << variants.size() << " runs";
      if (speak.n_ranks > 1)
        speak.talk << " on " << speak.n_ranks
                   << " MPI ranks, one serial run per rank at a time";
      speak.talk << "\n";

      if (speak.root)
        std::filesystem::create_directories(parent);
      MPI_Barrier(MPI_COMM_WORLD);
      const std::vector<VariantRun> runs =
        run_variants(scene_file, overrides, variants, options, out);
      for (std::size_t k = 0; k < runs.size(); ++k)
        static_cast<VariantRun &>(result.runs[k]) = runs[k];
      if (!speak.root)
        return result;

      for (EnsembleRun &run : result.runs)
        run.summary = RunSummary::read(run.result.output_directory);

      base.prm.enter_subsection("Output");
      const bool test_mode = base.prm.get_bool("Test mode");
      base.prm.leave_subsection();
      const std::string samples_csv = parent + "/samples.csv";
      const std::string json_file   = parent + "/ensemble.json";
      const std::string mean_csv    = parent + "/running_mean.csv";
      write_samples_csv(samples_csv, stochastic, result, test_mode);

      Output::JsonObject json;
      json.set("scene", base.name());
      json.set("n_samples", stochastic.n_samples);
      json.set("seed", static_cast<unsigned long long>(stochastic.seed));
      json.set("sampling",
               stochastic.sampling == Stochastic::Sampling::latin_hypercube
                 ? "latin hypercube"
                 : "monte carlo");
      {
        std::vector<std::string> entries, distributions;
        for (const auto &e : stochastic.entries)
          {
            entries.push_back(e.entry);
            distributions.push_back(e.distribution.description());
          }
        json.set("parameters", entries);
        json.set("distributions", distributions);
      }
      json.set("residual_velocity_note",
               "statistics of the finished samples' residual velocity "
               "(summary.json projectile.residual_velocity), a sample that "
               "did not perforate counted as 0, as the ballistic-limit fit "
               "of spall sweep counts it; percentiles linear between the "
               "order statistics; the confidence interval of the mean with "
               "Student's t");
      Output::write_atomically(mean_csv, [&](std::ostream &csv) {
        csv << "striking_velocity [m/s],n,mean_residual_velocity [m/s],"
               "ci95_low [m/s],ci95_high [m/s]\n";
        Output::JsonObject all;
        for (const auto &v : levels)
          {
            const auto          at = runs_at(result, v);
            std::vector<double> vr;
            unsigned int        n_failed = 0, n_not_run = 0, n_perforated = 0;
            const EnsembleRun  *deterministic = nullptr;
            for (const EnsembleRun *run : at)
              {
                if (!run->sample)
                  {
                    deterministic = run;
                    continue;
                  }
                n_failed += run->result.status == "failed";
                n_not_run += run->result.status == "not run";
                if (const auto r = counted_residual(*run))
                  {
                    vr.push_back(*r);
                    n_perforated += *run->summary.perforated;
                    const SampleStatistics s = SampleStatistics::of(vr);
                    csv << csv_number(v) << ',' << s.n << ','
                        << csv_number(s.mean) << ','
                        << csv_number(s.n > 1 ? std::optional<double>(
                                                  s.mean - s.ci95_half_width)
                                              : std::nullopt)
                        << ','
                        << csv_number(s.n > 1 ? std::optional<double>(
                                                  s.mean + s.ci95_half_width)
                                              : std::nullopt)
                        << '\n';
                  }
              }
            const SampleStatistics s = SampleStatistics::of(vr);
            Output::JsonObject     level;
            if (v)
              level.set("striking_velocity", *v);
            else
              level.set_null("striking_velocity");
            level.set("n_finished", s.n);
            level.set("n_failed", n_failed);
            level.set("n_not_run", n_not_run);
            level.set("n_perforated", n_perforated);
            level.set("residual_velocity", statistics_json(s));
            if (deterministic)
              {
                Output::JsonObject d;
                d.set("status", deterministic->result.status);
                d.set("directory", deterministic->result.output_directory);
                if (const auto r = counted_residual(*deterministic))
                  {
                    d.set("residual_velocity", *r);
                    if (s.n > 0)
                      d.set("within_p5_p95", *r >= s.p5 && *r <= s.p95);
                  }
                else
                  d.set_null("residual_velocity");
                level.set("deterministic", d);
              }
            else
              level.set_null("deterministic");
            speak.talk << "\n"
                       << command << ": "
                       << (v ? "Vs = " + fixed_text(*v) + " m/s: " : "") << s.n
                       << " of " << stochastic.n_samples << " samples finished";
            if (s.n > 0)
              {
                char line[300];
                std::snprintf(line,
                              sizeof(line),
                              ", Vr mean %.4g m/s (95 %% CI +- %.2g), sd "
                              "%.3g, 5/50/95 %% %.4g / %.4g / %.4g m/s",
                              s.mean,
                              s.ci95_half_width,
                              s.sd,
                              s.p5,
                              s.p50,
                              s.p95);
                speak.talk << line;
              }
            if (deterministic && counted_residual(*deterministic))
              speak.talk << "; deterministic run "
                         << *counted_residual(*deterministic) << " m/s";
            speak.talk << "\n";
            all.set(v ? "v" + fixed_text(*v) : std::string("scene"), level);
          }
        json.set("velocities", all);
      });
      json.write(json_file);
      speak.talk << "wrote " << samples_csv << ", " << json_file << " and "
                 << mean_csv << "\n";

      result.plotted =
        run_plot_script(command,
                        SPALL_SOURCE_DIR "/scripts/plot_ensemble.py",
                        {parent},
                        "samples.csv, ensemble.json and "
                        "running_mean.csv",
                        out,
                        err);
      if (result.plotted)
        speak.talk << "wrote " << parent << "/ensemble-band.png and " << parent
                   << "/running-mean.png\n";
      return result;
    }
  } // namespace Study
} // namespace Spall
