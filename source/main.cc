// The spall command line: parse the arguments, read the scene, run it.
// Everything else lives in libspall.
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <spall/base/input_error.h>
#include <spall/scene/scene.h>
#include <spall/time/run.h>

#include <tbb/global_control.h>

#include <exception>
#include <iostream>
#include <memory>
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

Exit status: 0 success, 1 invalid input, 2 the run failed (non-finite
values, energy guard, a material point that failed, e.g. inverted), with
its summary.json written, 3 internal error.
)";
} // namespace



int
main(int argc, char **argv)
{
  std::string              scene_file;
  std::vector<std::string> overrides;
  bool                     validate = false;
  int                      threads  = 0;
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
              prm.print_parameters(
                std::cout,
                dealii::ParameterHandler::PRM |
                  dealii::ParameterHandler::KeepDeclarationOrder);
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
            {
              const std::string value = next();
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
                                        "--threads needs a positive integer, "
                                        "not '" +
                                          value + "'");
            }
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
                  << result.output_directory << "/ (open particles.pvd in "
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
