// The spall command line: parse the arguments, read the scene, run it.
// Everything else lives in libspall.
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>
#include <spall/run/run.h>
#include <spall/scene/scene.h>
#include <spall/study/accuracy_cost.h>
#include <spall/study/compare.h>
#include <spall/study/ensemble.h>
#include <spall/study/material_point.h>
#include <spall/study/sweep.h>

#include <tbb/global_control.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <exception>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  const char *usage = R"(Usage: spall [OPTIONS] [SCENE.prm]

Runs the explicit FE/EFG simulation described by the parameter file SCENE.prm;
without one, runs the embedded default scene (a concrete bar struck by a
velocity pulse) and writes its output to ./spall-output.

Options:
  --help                  this text
  --print-parameters      every entry with its default, allowed values and
                          documentation (units in the text), then exit
  --print-default-scene   the embedded default scene, then exit
  --validate              check the scene (parameters, geometry, shape
                          functions, boundary conditions, time step) without
                          simulating or writing anything
  --resume                continue the run from the last checkpoint in its
                          output directory (Checkpoint/Step interval, Wall
                          time interval), or run from the start if there is
                          none; the scene and overrides must be the ones
                          the checkpoint was written with
  --set "Sub/Entry=value" override an entry (repeatable), e.g.
                          --set "Time/End time=1e-4"
  --threads N             number of threads (default: all cores)

Material-point tests:
  spall material-point [--set "Sub/Entry=value"] FILE.prm
                          drive one material point of the model of FILE.prm
                          along a laboratory path (uniaxial, triaxial,
                          hydrostatic, shear, cycles, rate sweeps); writes
                          CSV files and plots (doc/material-point.md)
  spall material-point --print-parameters
                          every entry of such a file

Comparing discretisations:
  spall compare [--set "Sub/Entry=value"] [--threads N] SCENE.prm
                          run SCENE.prm with Discretization = coupled, efg
                          and fe, each into <Output directory>/<name>/, and
                          write compare.csv, compare.md (cost and probe
                          peaks against the coupled run) and compare.png
                          there (doc/user-guide.md)

Ballistic-limit sweeps:
  spall sweep [--set "Sub/Entry=value"] [--threads N] SCENE.prm
                          run SCENE.prm once per velocity of Sweep/Striking
                          velocities (Projectile/Striking velocity set to
                          it), each into <Output directory>/v<velocity>/
                          (spread over the ranks under mpirun), and write
                          sweep.csv, sweep.json (Recht-Ipson fit, ballistic
                          limit and its uncertainty) and sweep.png there
                          (doc/user-guide.md)

Stochastic ensembles:
  spall ensemble [--set "Sub/Entry=value"] [--threads N] SCENE.prm
                          run SCENE.prm once per sample of the entries of
                          Stochastic/Parameters (and per velocity of
                          Sweep/Striking velocities, if any), each into
                          <Output directory>/[v<velocity>/]sample-<i>/
                          (spread over the ranks under mpirun; finished
                          samples are not recomputed when run again), and
                          write samples.csv, ensemble.json (mean, sd,
                          5/50/95 % of Vr), running_mean.csv and plots
                          there (doc/user-guide.md)

Accuracy-cost studies:
  spall study [--set "Sub/Entry=value"] [--threads N] SCENE.prm
                          run SCENE.prm at each spacing of Study/Spacings
                          for each of Study/Discretizations (coupled: each
                          of Study/Zone values), each into
                          <Output directory>/<series>/h<spacing>/, measure
                          the quantity of interest against Study/Analytic
                          value or a Richardson extrapolation, and write
                          study.csv, study.json (observed orders) and
                          study.png (error against wall time, Pareto
                          front) there (doc/user-guide.md)

Exit status: 0 success, 1 invalid input, 2 the run failed (non-finite
values, energy guard, a material point that failed, e.g. inverted), with
its summary.json written (material-point: a step did not converge, the rows
before it are written; compare: one of the three runs failed or was not
valid, the others ran; sweep, ensemble: a run failed, the others ran),
3 internal error. An ensemble that Stochastic/Run limit stopped early exits
with 0 and says so; run it again to go on.
)";
  /** Break @p text into lines of at most 76 characters after @p prefix. */
  void
  print_wrapped(std::ostream      &out,
                const std::string &prefix,
                const std::string &text)
  {
    std::istringstream words(text);
    std::string        word, line;
    while (words >> word)
      {
        if (!line.empty() && prefix.size() + line.size() + word.size() >= 78)
          {
            out << prefix << line << "\n";
            line.clear();
          }
        line += (line.empty() ? "" : " ") + word;
      }
    if (!line.empty())
      out << prefix << line << "\n";
  }



  /** Undo deal.II's mangling of names in its JSON output ("_20" = ' '). */
  std::string
  demangle(const std::string &s)
  {
    std::string result;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s[i] == '_' && i + 2 < s.size())
        {
          result +=
            static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
          i += 2;
        }
      else
        result += s[i];
    return result;
  }



  /** One subsection of the parameter tree, recursively. */
  void
  print_tree(const boost::property_tree::ptree &tree,
             const std::string                 &indent,
             std::ostream                      &out)
  {
    for (const auto &child : tree)
      {
        const std::string name = demangle(child.first);
        if (child.second.get_optional<std::string>("value"))
          {
            const auto &entry = child.second;
            out << "\n";
            print_wrapped(out,
                          indent + "# ",
                          entry.get<std::string>("documentation", ""));
            print_wrapped(out,
                          indent + "# Allowed: ",
                          entry.get<std::string>("pattern_description", ""));
            out << indent << "set " << name << " = "
                << entry.get<std::string>("default_value", "") << "\n";
          }
        else
          {
            out << "\n" << indent << "subsection " << name << "\n";
            print_tree(child.second, indent + "  ", out);
            out << indent << "end\n";
          }
      }
  }



  /**
   * Every entry with its documentation (units in the text), the values it
   * allows and its default, as a parameter file that parses.
   */
  void
  print_parameters(dealii::ParameterHandler &prm,
                   const std::string        &what,
                   const std::string        &command,
                   std::ostream             &out)
  {
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    out << "# Every entry of " << what
        << ", with its documentation, the values it\n# allows and its "
           "default ("
        << command << ").\n";
    print_tree(tree, "", out);
  }



  /** The value of --threads: a positive integer. */
  int
  parse_threads(const std::string &value)
  {
    int threads = -1;
    try
      {
        threads = std::stoi(value);
      }
    catch (...)
      {
        threads = -1;
      }
    if (threads < 1)
      throw Spall::InputError("",
                              "--threads needs a positive integer, not '" +
                                value + "'");
    return threads;
  }



  /**
   * What the command line gives a command: its file, the --set overrides
   * and --threads.
   */
  struct CommandArguments
  {
    std::string              file;
    std::vector<std::string> overrides;
    /** 0: not given (all cores). */
    int threads = 0;
    /** An option has done the command's work (--help, --print-...). */
    bool done = false;
  };



  /** How a command reads its arguments, and the words of its errors. */
  struct CommandSyntax
  {
    /** The command in "unknown option 'x' of compare": " of compare". */
    std::string of_command;
    /** Its file in "more than one scene file given": "scene file". */
    std::string file_kind;
    /** Whether "--threads N" is one of its options. */
    bool with_threads;
    /** The error if no file is given; empty: the file may be omitted. */
    std::string missing_file;
  };



  /**
   * Read the arguments @p args of a command of @p syntax: "--help" (prints
   * the usage), the command's own options (@p own_option(arg, arguments)
   * returns true if it took @p arg; it may set arguments.done), "--set"
   * (repeatable), "--threads" and the file. Stops after an option that
   * sets done. Throws InputError for anything else and for a missing file.
   */
  template <typename OwnOption>
  CommandArguments
  parse_arguments(const std::vector<std::string> &args,
                  const CommandSyntax            &syntax,
                  OwnOption                     &&own_option)
  {
    CommandArguments arguments;
    for (std::size_t i = 0; i < args.size() && !arguments.done; ++i)
      {
        const std::string &arg  = args[i];
        const auto         next = [&]() -> std::string {
          if (i + 1 >= args.size())
            throw Spall::InputError("", "option " + arg + " needs a value");
          return args[++i];
        };
        if (arg == "--help" || arg == "-h")
          {
            std::cout << usage;
            arguments.done = true;
          }
        else if (own_option(arg, arguments))
          continue; // taken by the command's own option
        else if (arg == "--set")
          arguments.overrides.push_back(next());
        else if (arg.rfind("--set=", 0) == 0)
          arguments.overrides.push_back(arg.substr(6));
        else if (syntax.with_threads && arg == "--threads")
          arguments.threads = parse_threads(next());
        else if (!arg.empty() && arg[0] == '-')
          throw Spall::InputError("",
                                  "unknown option '" + arg + "'" +
                                    syntax.of_command + " (see spall --help)");
        else if (arguments.file.empty())
          arguments.file = arg;
        else
          throw Spall::InputError("",
                                  "more than one " + syntax.file_kind +
                                    " given ('" + arguments.file + "' and '" +
                                    arg + "')");
      }
    if (!arguments.done && arguments.file.empty() &&
        !syntax.missing_file.empty())
      throw Spall::InputError("", syntax.missing_file);
    return arguments;
  }



  /**
   * The limit of --threads on TBB's threads while it lives; none for
   * @p threads = 0. deal.II is given the same limit: by default it takes
   * the cores of the node shared among the MPI ranks there, and its
   * matrix-free loops partition the cells by that count, so that the last
   * digits of a run (and, through fracture, its results) would depend on
   * how many ranks share the node, not on --threads alone.
   */
  std::unique_ptr<tbb::global_control>
  limit_threads(const int threads)
  {
    if (threads > 0)
      {
        dealii::MultithreadInfo::set_thread_limit(threads);
        return std::make_unique<tbb::global_control>(
          tbb::global_control::max_allowed_parallelism, threads);
      }
    return nullptr;
  }



  /**
   * Run @p command and return its exit status, or that of the exception it
   * throws: 1 for invalid input, described by @p file once the file has
   * been read (so that the message names the line and entry), and 3, an
   * internal error, for any other.
   */
  template <typename File, typename Command>
  int
  exit_status(const std::unique_ptr<File> &file, Command &&command)
  {
    try
      {
        return command();
      }
    catch (const Spall::InputError &e)
      {
        std::cerr << "spall: "
                  << (file ? file->describe(e)
                           : std::string("error: ") + e.what())
                  << "\n";
        return 1;
      }
    catch (const std::exception &e)
      {
        std::cerr << "spall: internal error: " << e.what() << "\n";
        return 3;
      }
  }



  /**
   * `spall material-point [--set ...] FILE.prm`: the arguments after
   * "material-point" in @p args.
   */
  int
  material_point(const std::vector<std::string> &args)
  {
    const Spall::ParameterFileKind &kind = Spall::Study::point_test_file_kind();
    std::unique_ptr<Spall::ParameterFile> parameters;
    return exit_status(parameters, [&]() {
      const auto print_parameters_option = [&](const std::string &arg,
                                               CommandArguments  &result) {
        if (arg != "--print-parameters")
          return false;
        dealii::ParameterHandler prm;
        kind.declare_parameters(prm);
        print_parameters(prm,
                         "a material-point file",
                         kind.listing_command,
                         std::cout);
        result.done = true;
        return true;
      };
      const CommandArguments arguments =
        parse_arguments(args,
                        {" of material-point",
                         "material-point file",
                         false,
                         "material-point needs a parameter file: spall "
                         "material-point FILE.prm"},
                        print_parameters_option);
      if (arguments.done)
        return 0;

      parameters = std::make_unique<Spall::ParameterFile>(kind,
                                                          arguments.file,
                                                          arguments.overrides);
      const Spall::Study::PointTestResult result =
        Spall::Study::run_point_test(*parameters, std::cout, std::cerr);
      if (!result.completed)
        {
          std::cerr << "spall material-point: the test failed "
                    << result.message << "\n";
          return 2;
        }
      return 0;
    });
  }


  /**
   * The arguments of the study driver @p name ("compare", "sweep") after
   * its name, into @p arguments: -1 to go on, or the exit status (0 after
   * --help, 1 after an input error, which is printed).
   */
  int
  parse_driver_arguments(const std::vector<std::string> &args,
                         const std::string              &name,
                         CommandArguments               &arguments)
  {
    try
      {
        arguments = parse_arguments(
          args,
          {" of " + name,
           "scene file",
           true,
           name + " needs a scene file: spall " + name + " SCENE.prm"},
          [](const std::string &, CommandArguments &) { return false; });
        return arguments.done ? 0 : -1;
      }
    catch (const Spall::InputError &e)
      {
        std::cerr << "spall: error: " << e.what() << "\n";
        return 1;
      }
  }



  /**
   * A study driver's command (`spall @p name [--set ...] [--threads N]
   * SCENE.prm`): the arguments after its name are @p args; @p argc and
   * @p argv are for MPI. @p drive(file, overrides) runs it (it locates its
   * messages itself) and returns the exit status.
   */
  template <typename Drive>
  int
  driver_command(const std::vector<std::string> &args,
                 const std::string              &name,
                 int                            &argc,
                 char                         **&argv,
                 Drive                         &&drive)
  {
    CommandArguments arguments;
    if (const int status = parse_driver_arguments(args, name, arguments);
        status >= 0)
      return status;

    dealii::Utilities::MPI::MPI_InitFinalize mpi(
      argc, argv, dealii::numbers::invalid_unsigned_int);
    const auto thread_limit = limit_threads(arguments.threads);
    const std::unique_ptr<Spall::ParameterFile> no_file;
    return exit_status(no_file, [&]() {
      return drive(arguments.file, arguments.overrides);
    });
  }



  /** Whether this is rank 0, which knows every run of a driver. */
  bool
  root()
  {
    return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }



  /** `spall compare`: the exit status of compare_scene(). */
  int
  compare(const std::string &file, const std::vector<std::string> &overrides)
  {
    const Spall::CompareResult result =
      Spall::compare_scene(file, overrides, std::cout, std::cerr);
    if (result.any_failed())
      {
        for (const Spall::ComparedRun &run : result.runs)
          if (run.result.status == "failed")
            std::cerr << "spall compare: the " << run.discretization
                      << " run failed: " << run.result.message << "\n";
        std::cerr << "spall compare: not every run completed; the table in "
                  << result.output_directory
                  << "/compare.md says which and why\n";
        return 2;
      }
    return 0;
  }



  /** `spall sweep`: the exit status of sweep_scene(). */
  int
  sweep(const std::string &file, const std::vector<std::string> &overrides)
  {
    const Spall::Study::SweepResult result =
      Spall::Study::sweep_scene(file, overrides, std::cout, std::cerr);
    if (root() && result.any_failed())
      {
        for (const Spall::Study::SweepRun &run : result.runs)
          if (run.result.status == "failed")
            std::cerr << "spall sweep: the run at " << run.striking_velocity
                      << " m/s failed: " << run.result.message << "\n";
        std::cerr << "spall sweep: not every run completed; "
                  << result.output_directory
                  << "/sweep.csv says which and why\n";
      }
    // Rank 0 knows every run; the others their own (no collective here: a
    // rank that threw above is not waiting for it).
    return result.any_failed() ? 2 : 0;
  }



  /** `spall ensemble`: the exit status of ensemble_scene(). */
  int
  ensemble(const std::string &file, const std::vector<std::string> &overrides)
  {
    const Spall::Study::EnsembleResult result =
      Spall::Study::ensemble_scene(file, overrides, std::cout, std::cerr);
    if (root())
      {
        for (const Spall::Study::EnsembleRun &run : result.runs)
          if (run.result.status == "failed")
            std::cerr << "spall ensemble: "
                      << (run.sample ? "sample " + std::to_string(*run.sample)
                                     : std::string("the deterministic run"))
                      << " failed: " << run.result.message << "\n";
        if (result.any_failed())
          std::cerr << "spall ensemble: not every run completed; "
                    << result.output_directory
                    << "/samples.csv says which and why\n";
        if (result.incomplete())
          std::cerr << "spall ensemble: runs were left for later "
                       "(Stochastic/Run limit); run the same command again "
                       "to go on\n";
      }
    return result.any_failed() ? 2 : 0;
  }



  /** `spall study`: the exit status of accuracy_cost_study(). */
  int
  study(const std::string &file, const std::vector<std::string> &overrides)
  {
    const Spall::Study::AccuracyCostResult result =
      Spall::Study::accuracy_cost_study(file, overrides, std::cout, std::cerr);
    if (root() && result.any_failed())
      {
        for (const Spall::Study::StudyRun &run : result.runs)
          if (run.result.status == "failed")
            std::cerr << "spall study: the run in "
                      << run.result.output_directory
                      << " failed: " << run.result.message << "\n";
        std::cerr << "spall study: not every run completed; "
                  << result.output_directory
                  << "/study.csv says which and why\n";
      }
    return result.any_failed() ? 2 : 0;
  }
} // namespace



int
main(int argc, char **argv)
{
  if (argc > 1 && std::string(argv[1]) == "material-point")
    return material_point(std::vector<std::string>(argv + 2, argv + argc));
  const std::map<std::string,
                 int (*)(const std::string &, const std::vector<std::string> &)>
    drivers = {{"compare", &compare},
               {"sweep", &sweep},
               {"ensemble", &ensemble},
               {"study", &study}};
  if (argc > 1)
    if (const auto driver = drivers.find(argv[1]); driver != drivers.end())
      return driver_command(std::vector<std::string>(argv + 2, argv + argc),
                            driver->first,
                            argc,
                            argv,
                            driver->second);
  bool             validate = false, resume = false;
  CommandArguments arguments;
  try
    {
      const auto scene_option = [&](const std::string &arg,
                                    CommandArguments  &result) {
        if (arg == "--print-parameters")
          {
            dealii::ParameterHandler prm;
            Spall::Scene::declare_parameters(prm);
            print_parameters(prm,
                             "a Spall scene",
                             Spall::Scene::file_kind().listing_command,
                             std::cout);
            result.done = true;
          }
        else if (arg == "--print-default-scene")
          {
            std::cout << Spall::Scene::default_scene_text();
            result.done = true;
          }
        else if (arg == "--validate")
          validate = true;
        else if (arg == "--resume")
          resume = true;
        else
          return false;
        return true;
      };
      // Without a file, the embedded default scene runs.
      arguments =
        parse_arguments(std::vector<std::string>(argv + 1, argv + argc),
                        {"", "scene file", true, ""},
                        scene_option);
      if (arguments.done)
        return 0;
    }
  catch (const Spall::InputError &e)
    {
      std::cerr << "spall: error: " << e.what() << "\n";
      return 1;
    }
  const std::string &scene_file = arguments.file;

  // deal.II's libraries (Trilinos, PETSc) expect MPI to be initialised;
  // it takes a good part of a second, so only runs pay for it. Threads
  // stay under TBB's control (and --threads).
  dealii::Utilities::MPI::MPI_InitFinalize mpi(
    argc, argv, dealii::numbers::invalid_unsigned_int);
  const auto thread_limit = limit_threads(arguments.threads);

  std::unique_ptr<Spall::Scene> scene;
  return exit_status(scene, [&]() {
    scene = std::make_unique<Spall::Scene>(scene_file, arguments.overrides);
    if (validate && resume)
      throw Spall::InputError("", "--validate and --resume exclude each other");
    const Spall::RunResult result =
      Spall::run_scene(*scene,
                       validate ? Spall::RunMode::validate
                                : (resume ? Spall::RunMode::resume
                                          : Spall::RunMode::run),
                       std::cout);
    if (validate)
      {
        std::cout << scene->name() << ": valid\n";
        return 0;
      }
    if (result.status == "failed")
      {
        std::cerr << "spall: the run failed: " << result.message << "\n"
                  << "spall: output written so far is in "
                  << result.output_directory << "\n";
        return 2;
      }
    if (scene_file.empty())
      std::cout << "The default scene ran; its output went to "
                << result.output_directory << "/ (open solution.pvd in "
                << "ParaView; energies are in statistics.csv).\n";
    return 0;
  });
}
