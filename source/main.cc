// The spall command line: parse the arguments, read the scene, run it.
// Everything else lives in libspall.
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>
#include <spall/run/run.h>
#include <spall/scene/scene.h>
#include <spall/study/compare.h>
#include <spall/study/material_point.h>

#include <tbb/global_control.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <exception>
#include <iostream>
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

Exit status: 0 success, 1 invalid input, 2 the run failed (non-finite
values, energy guard, a material point that failed, e.g. inverted), with
its summary.json written (material-point: a step did not converge, the rows
before it are written; compare: one of the three runs failed or was not
valid, the others ran), 3 internal error.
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



  /**
   * `spall material-point [--set ...] FILE.prm`: the arguments after
   * "material-point" in @p args.
   */
  int
  material_point(const std::vector<std::string> &args)
  {
    const Spall::ParameterFileKind &kind = Spall::Study::point_test_file_kind();
    std::string                     file;
    std::vector<std::string>        overrides;
    std::unique_ptr<Spall::ParameterFile> parameters;
    try
      {
        for (std::size_t i = 0; i < args.size(); ++i)
          {
            const std::string &arg = args[i];
            if (arg == "--help" || arg == "-h")
              {
                std::cout << usage;
                return 0;
              }
            if (arg == "--print-parameters")
              {
                dealii::ParameterHandler prm;
                kind.declare_parameters(prm);
                print_parameters(prm,
                                 "a material-point file",
                                 kind.listing_command,
                                 std::cout);
                return 0;
              }
            if (arg == "--set")
              {
                if (i + 1 >= args.size())
                  throw Spall::InputError("", "option --set needs a value");
                overrides.push_back(args[++i]);
              }
            else if (arg.rfind("--set=", 0) == 0)
              overrides.push_back(arg.substr(6));
            else if (!arg.empty() && arg[0] == '-')
              throw Spall::InputError("",
                                      "unknown option '" + arg +
                                        "' of material-point (see spall "
                                        "--help)");
            else if (file.empty())
              file = arg;
            else
              throw Spall::InputError("",
                                      "more than one material-point file "
                                      "given ('" +
                                        file + "' and '" + arg + "')");
          }
        if (file.empty())
          throw Spall::InputError("",
                                  "material-point needs a parameter file: "
                                  "spall material-point FILE.prm");

        parameters =
          std::make_unique<Spall::ParameterFile>(kind, file, overrides);
        const Spall::Study::PointTestResult result =
          Spall::Study::run_point_test(*parameters, std::cout, std::cerr);
        if (!result.completed)
          {
            std::cerr << "spall material-point: the test failed "
                      << result.message << "\n";
            return 2;
          }
        return 0;
      }
    catch (const Spall::InputError &e)
      {
        std::cerr << "spall: "
                  << (parameters ? parameters->describe(e)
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
   * `spall compare [--set ...] [--threads N] SCENE.prm`: the arguments
   * after "compare" are @p args; @p argc and @p argv are for MPI.
   */
  int
  compare(const std::vector<std::string> &args, int &argc, char **&argv)
  {
    std::string              file;
    std::vector<std::string> overrides;
    int                      threads = 0;
    try
      {
        for (std::size_t i = 0; i < args.size(); ++i)
          {
            const std::string &arg  = args[i];
            auto               next = [&]() -> std::string {
              if (i + 1 >= args.size())
                throw Spall::InputError("", "option " + arg + " needs a value");
              return args[++i];
            };
            if (arg == "--help" || arg == "-h")
              {
                std::cout << usage;
                return 0;
              }
            if (arg == "--set")
              overrides.push_back(next());
            else if (arg.rfind("--set=", 0) == 0)
              overrides.push_back(arg.substr(6));
            else if (arg == "--threads")
              threads = parse_threads(next());
            else if (!arg.empty() && arg[0] == '-')
              throw Spall::InputError("",
                                      "unknown option '" + arg +
                                        "' of compare (see spall --help)");
            else if (file.empty())
              file = arg;
            else
              throw Spall::InputError("",
                                      "more than one scene file given ('" +
                                        file + "' and '" + arg + "')");
          }
        if (file.empty())
          throw Spall::InputError("",
                                  "compare needs a scene file: spall compare "
                                  "SCENE.prm");
      }
    catch (const Spall::InputError &e)
      {
        std::cerr << "spall: error: " << e.what() << "\n";
        return 1;
      }

    dealii::Utilities::MPI::MPI_InitFinalize mpi(
      argc, argv, dealii::numbers::invalid_unsigned_int);
    std::unique_ptr<tbb::global_control> thread_limit;
    if (threads > 0)
      thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, threads);
    try
      {
        const Spall::CompareResult result =
          Spall::compare_scene(file, overrides, std::cout, std::cerr);
        if (result.any_failed())
          {
            for (const Spall::ComparedRun &run : result.runs)
              if (run.result.status == "failed")
                std::cerr << "spall compare: the " << run.discretization
                          << " run failed: " << run.result.message << "\n";
            std::cerr << "spall compare: not every run completed; the table "
                         "in "
                      << result.output_directory
                      << "/compare.md says which and why\n";
            return 2;
          }
        return 0;
      }
    catch (const Spall::InputError &e)
      {
        // compare_scene() locates its messages itself.
        std::cerr << "spall: error: " << e.what() << "\n";
        return 1;
      }
    catch (const std::exception &e)
      {
        std::cerr << "spall: internal error: " << e.what() << "\n";
        return 3;
      }
  }
} // namespace



int
main(int argc, char **argv)
{
  std::string              scene_file;
  std::vector<std::string> overrides;
  bool                     validate = false;
  int                      threads  = 0;
  if (argc > 1 && std::string(argv[1]) == "material-point")
    return material_point(std::vector<std::string>(argv + 2, argv + argc));
  if (argc > 1 && std::string(argv[1]) == "compare")
    return compare(std::vector<std::string>(argv + 2, argv + argc), argc, argv);
  try
    {
      for (int i = 1; i < argc; ++i)
        {
          const std::string arg  = argv[i];
          auto              next = [&]() -> std::string {
            if (i + 1 >= argc)
              throw Spall::InputError("", "option " + arg + " needs a value");
            return argv[++i];
          };
          if (arg == "--help" || arg == "-h")
            {
              std::cout << usage;
              return 0;
            }
          else if (arg == "--print-parameters")
            {
              dealii::ParameterHandler prm;
              Spall::Scene::declare_parameters(prm);
              print_parameters(prm,
                               "a Spall scene",
                               Spall::Scene::file_kind().listing_command,
                               std::cout);
              return 0;
            }
          else if (arg == "--print-default-scene")
            {
              std::cout << Spall::Scene::default_scene_text();
              return 0;
            }
          else if (arg == "--validate")
            validate = true;
          else if (arg == "--set")
            overrides.push_back(next());
          else if (arg.rfind("--set=", 0) == 0)
            overrides.push_back(arg.substr(6));
          else if (arg == "--threads")
            threads = parse_threads(next());
          else if (!arg.empty() && arg[0] == '-')
            throw Spall::InputError("",
                                    "unknown option '" + arg +
                                      "' (see spall --help)");
          else if (scene_file.empty())
            scene_file = arg;
          else
            throw Spall::InputError("",
                                    "more than one scene file given ('" +
                                      scene_file + "' and '" + arg + "')");
        }
    }
  catch (const Spall::InputError &e)
    {
      std::cerr << "spall: error: " << e.what() << "\n";
      return 1;
    }

  // deal.II's libraries (Trilinos, PETSc) expect MPI to be initialised;
  // it takes a good part of a second, so only runs pay for it. Threads
  // stay under TBB's control (and --threads).
  dealii::Utilities::MPI::MPI_InitFinalize mpi(
    argc, argv, dealii::numbers::invalid_unsigned_int);
  std::unique_ptr<tbb::global_control> thread_limit;
  if (threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(
      tbb::global_control::max_allowed_parallelism, threads);

  std::unique_ptr<Spall::Scene> scene;
  try
    {
      scene = std::make_unique<Spall::Scene>(scene_file, overrides);
      const Spall::RunResult result =
        Spall::run_scene(*scene, validate, std::cout);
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
    }
  catch (const Spall::InputError &e)
    {
      std::cerr << "spall: "
                << (scene ? scene->describe(e)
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
