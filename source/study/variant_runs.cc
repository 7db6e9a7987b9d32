#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <spall/output/atomic_file.h>
#include <spall/study/driver_tools.h>
#include <spall/study/variant_runs.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>

namespace Spall
{
  namespace Study
  {
    namespace
    {
      /** summary.json of @p directory; false if there is none to read. */
      bool
      read_summary_tree(const std::string           &directory,
                        boost::property_tree::ptree &summary)
      {
        const std::string file = directory + "/summary.json";
        if (!std::filesystem::exists(file))
          return false;
        try
          {
            boost::property_tree::read_json(file, summary);
          }
        catch (const std::exception &)
          {
            return false;
          }
        return true;
      }



      /** The file in a run's directory that finished_run_of() compares. */
      const std::string run_parameters_file = "run-parameters.prm";

      /** The text of @p file; empty if it cannot be read. */
      std::string
      text_of(const std::filesystem::path &file)
      {
        std::ifstream      in(file);
        std::ostringstream text;
        text << in.rdbuf();
        return text.str();
      }



      /**
       * The message of an input error of @p variant, located in @p base or
       * named by what the driver set.
       */
      std::string
      locate_in(const Scene          &base,
                const InputError     &error,
                const Variant        &variant,
                const VariantOptions &options)
      {
        std::map<std::string, std::string> set_by = options.set_by_driver;
        for (const auto &[entry, description] : variant.set_by)
          set_by[entry] = description;
        return located(base, error, set_by);
      }



      /** The overrides of a variant's scene: the user's, its own, its
       * directory. */
      std::vector<std::string>
      variant_overrides(const std::vector<std::string> &overrides,
                        const Variant                  &variant)
      {
        std::vector<std::string> all = overrides;
        all.insert(all.end(),
                   variant.overrides.begin(),
                   variant.overrides.end());
        all.push_back("Output/Output directory=" + variant.directory);
        return all;
      }
    } // namespace



    RunSummary
    RunSummary::read(const std::string &directory)
    {
      RunSummary                  s;
      boost::property_tree::ptree summary;
      if (!read_summary_tree(directory, summary))
        return s;
      const auto number = [&](const char *key) {
        const auto value = summary.get_optional<double>(key);
        return value ? std::optional<double>(*value) : std::nullopt;
      };
      s.status            = summary.get<std::string>("status", "");
      s.striking_velocity = number("projectile.striking_velocity");
      s.residual_velocity = number("projectile.residual_velocity");
      s.max_penetration   = number("projectile.max_penetration");
      s.wall_time         = number("wall_time");
      if (const auto bytes = number("peak_memory_bytes"))
        s.peak_memory_mb = *bytes / 1e6;
      s.n_steps     = number("n_steps");
      s.n_particles = number("n_particles");
      s.n_fe_cells  = number("n_fe_cells");
      if (const auto p = summary.get_optional<bool>("projectile.perforated"))
        s.perforated = *p;
      return s;
    }



    std::optional<double>
    RunSummary::number(const std::string &directory, const std::string &key)
    {
      boost::property_tree::ptree summary;
      if (!read_summary_tree(directory, summary))
        return std::nullopt;
      const auto value = summary.get_optional<double>(key);
      return value ? std::optional<double>(*value) : std::nullopt;
    }



    void
    validate_variant(const std::string              &scene_file,
                     const std::vector<std::string> &overrides,
                     const Variant                  &variant,
                     const VariantOptions           &options)
    {
      std::ostream silent(nullptr);
      try
        {
          run_scene(Scene(scene_file, variant_overrides(overrides, variant)),
                    RunMode::validate,
                    silent,
                    options.spread ? MPI_COMM_SELF : MPI_COMM_WORLD,
                    silent);
        }
      catch (const InputError &e)
        {
          throw InputError(
            "", locate_in(Scene(scene_file, overrides), e, variant, options));
        }
    }



    std::string
    run_parameters_text(const Scene &scene)
    {
      std::ostringstream listing;
      scene.prm.print_parameters(listing, dealii::ParameterHandler::ShortPRM);
      // Without the drivers' own subsections, which a run ignores.
      std::istringstream in(listing.str());
      std::ostringstream text;
      std::string        line;
      unsigned int       depth = 0, skip_below = 0;
      bool               skipping = false;
      while (std::getline(in, line))
        {
          const std::string l = dealii::Utilities::trim(line);
          if (l.rfind("subsection ", 0) == 0)
            {
              ++depth;
              const std::string name = dealii::Utilities::trim(l.substr(11));
              if (!skipping && depth == 1 &&
                  (name == "Stochastic" || name == "Sweep" || name == "Study"))
                {
                  skipping   = true;
                  skip_below = depth;
                }
            }
          else if (l == "end")
            {
              if (skipping && depth == skip_below)
                {
                  skipping = false;
                  --depth;
                  continue;
                }
              --depth;
            }
          if (!skipping)
            text << line << '\n';
        }
      return text.str();
    }



    bool
    finished_run_of(const Scene &scene, const std::string &directory)
    {
      if (!finished({RunSummary::read(directory).status, "", directory}))
        return false;
      return text_of(std::filesystem::path(directory) / run_parameters_file) ==
             run_parameters_text(scene);
    }



    std::vector<VariantRun>
    run_variants(const std::string              &scene_file,
                 const std::vector<std::string> &overrides,
                 const std::vector<Variant>     &variants,
                 const VariantOptions           &options,
                 std::ostream                   &out)
    {
      const Scene        base(scene_file, overrides);
      const MPI_Comm     world = MPI_COMM_WORLD;
      DriverOutput       speak(out);
      const unsigned int rank    = speak.rank;
      const unsigned int n_ranks = options.spread ? speak.n_ranks : 1;
      const bool         root    = speak.root;
      std::ostream      &talk    = speak.talk;

      std::vector<VariantRun> runs(variants.size());
      for (std::size_t i = 0; i < variants.size(); ++i)
        runs[i].result.output_directory = variants[i].directory;

      // Every rank decides the same: what is done is read before anything
      // runs, and the runs to do are taken in the list's order.
      std::vector<std::size_t> todo;
      for (std::size_t i = 0; i < variants.size(); ++i)
        {
          if (options.resume)
            {
              try
                {
                  const Scene scene(scene_file,
                                    variant_overrides(overrides, variants[i]));
                  if (finished_run_of(scene, variants[i].directory))
                    {
                      runs[i].reused = true;
                      runs[i].result.status =
                        RunSummary::read(variants[i].directory).status;
                      talk << options.command << ": " << variants[i].label
                           << ": already done, not recomputed ("
                           << variants[i].directory << "/summary.json)\n";
                      continue;
                    }
                }
              catch (const InputError &)
                {
                  // Not done: the run below reports the error.
                }
            }
          if (options.run_limit == 0 || todo.size() < options.run_limit)
            todo.push_back(i);
          else
            runs[i].result.status = "not run";
        }
      if (options.run_limit > 0 &&
          todo.size() +
              std::count_if(runs.begin(),
                            runs.end(),
                            [](const VariantRun &r) { return r.reused; }) <
            variants.size())
        talk << options.command << ": Run limit " << options.run_limit
             << ": computing " << todo.size() << " of the runs not done; "
             << "run the same command again to go on\n";
      MPI_Barrier(world);

      // Rank r computes the runs r, r + K, ... of the list to do.
      std::vector<std::string> mine; // index, status, message per run
      for (std::size_t k = options.spread ? rank : 0; k < todo.size();
           k += n_ranks)
        {
          const std::size_t i       = todo[k];
          const Variant    &variant = variants[i];
          VariantRun       &run     = runs[i];
          (options.spread ? out : talk)
            << "\n"
            << options.command << ": run " << k + 1 << " of " << todo.size()
            << ": " << variant.label << " -> " << variant.directory << "/"
            << (n_ranks > 1 ? " (rank " + std::to_string(rank) + ")" : "")
            << "\n";
          const MPI_Comm communicator =
            options.spread ? MPI_COMM_SELF : MPI_COMM_WORLD;
          std::unique_ptr<Scene> scene;
          try
            {
              scene =
                std::make_unique<Scene>(scene_file,
                                        variant_overrides(overrides, variant));
            }
          catch (const InputError &e)
            {
              run.result.status  = "failed";
              run.result.message = locate_in(base, e, variant, options);
            }
          if (scene)
            {
              run.result =
                run_variant(*scene,
                            variant.directory,
                            talk,
                            communicator,
                            [&](const InputError &e) {
                              return locate_in(base, e, variant, options);
                            });
              // What a later invocation compares to resume: written after
              // the run's summary, so that a run cut off before has none.
              const bool writer =
                options.spread ||
                dealii::Utilities::MPI::this_mpi_process(communicator) == 0;
              if (writer && finished(run.result))
                Output::write_atomically(variant.directory + "/" +
                                           run_parameters_file,
                                         [&](std::ostream &o) {
                                           o << run_parameters_text(*scene);
                                         });
            }
          if (n_ranks > 1)
            out << options.command << ": run " << k + 1 << " (rank " << rank
                << "): " << run.result.status << "\n";
          mine.insert(mine.end(),
                      {std::to_string(i),
                       run.result.status,
                       run.result.message});
        }
      if (n_ranks > 1)
        {
          const auto all = dealii::Utilities::MPI::gather(world, mine, 0);
          if (root)
            for (const auto &from : all)
              for (std::size_t k = 0; k + 2 < from.size(); k += 3)
                {
                  RunResult &r = runs[std::stoul(from[k])].result;
                  r.status     = from[k + 1];
                  r.message    = from[k + 2];
                }
        }
      return runs;
    }
  } // namespace Study
} // namespace Spall
