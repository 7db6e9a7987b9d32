#ifndef spall_tests_test_utilities_h
#define spall_tests_test_utilities_h

// Helpers shared by the scene-level tests: run a parameter file of the
// project with overrides into a fresh directory, and read its CSV output.

#include <spall/run/run.h>
#include <spall/scene/scene.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace SpallTest
{
  /** The source tree (for parameter_files/ and meshes/). */
  inline std::string
  source_dir()
  {
    if (const char *s = std::getenv("SPALL_SOURCE_DIR"))
      return s;
    return SPALL_SOURCE_DIR;
  }

  /** A fresh, empty scratch directory named after @p name. */
  inline std::string
  scratch_dir(const std::string &name)
  {
    const auto dir =
      std::filesystem::temp_directory_path() / ("spall-test-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
  }

  /**
   * Run parameter_files/@p scene with @p overrides, writing into a scratch
   * directory named @p name (particle output off, test mode on). Returns
   * the output directory.
   */
  inline std::string
  run_scene(const std::string       &scene,
            const std::string       &name,
            std::vector<std::string> overrides,
            Spall::RunResult        *result = nullptr)
  {
    const std::string dir = scratch_dir(name);
    overrides.insert(overrides.begin(),
                     {"Output/Output directory=" + dir,
                      "Output/Write particles=false",
                      "Output/Write FE mesh=false",
                      "Output/Test mode=true"});
    const Spall::Scene     scene_(source_dir() + "/parameter_files/" + scene,
                              overrides);
    std::ostringstream     log;
    const Spall::RunResult r =
      Spall::run_scene(scene_, Spall::RunMode::run, log);
    if (result)
      *result = r;
    return dir;
  }

  /** A CSV file with a header line, as columns by header name. */
  inline std::map<std::string, std::vector<double>>
  read_csv(const std::string &filename)
  {
    std::ifstream in(filename);
    if (!in)
      throw std::runtime_error("cannot open " + filename);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    {
      std::istringstream s(line);
      std::string        name;
      while (std::getline(s, name, ','))
        names.push_back(name.substr(0, name.find(" [")));
    }
    std::map<std::string, std::vector<double>> columns;
    while (std::getline(in, line))
      {
        std::istringstream s(line);
        std::string        value;
        for (unsigned int i = 0; i < names.size(); ++i)
          {
            std::getline(s, value, ',');
            // strtod, not stod: denormal values must not throw.
            columns[names[i]].push_back(std::strtod(value.c_str(), nullptr));
          }
      }
    return columns;
  }

  /** f at x from the samples f(t) (t ascending): linear, clamped at the
   * ends. */
  inline double
  interpolate(const std::vector<double> &t,
              const std::vector<double> &f,
              const double               x)
  {
    const auto k = std::lower_bound(t.begin(), t.end(), x) - t.begin();
    if (k == 0)
      return f.front();
    if (k >= static_cast<long>(t.size()))
      return f.back();
    const double w = (x - t[k - 1]) / (t[k] - t[k - 1]);
    return (1 - w) * f[k - 1] + w * f[k];
  }
} // namespace SpallTest

#endif
