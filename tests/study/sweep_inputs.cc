// What `spall sweep` reads besides the runs: the entries of subsection
// Sweep (velocities, reference band, data file) and the CSV file of
// experimental points, with the file, line and what is wrong for bad ones.
// The CSV files here are parser inputs made up for the test, not data.
#include <gtest/gtest.h>

#include <spall/base/input_error.h>
#include <spall/scene/scene.h>
#include <spall/scene/sweep_parameters.h>
#include <spall/study/sweep.h>

#include "../test_utilities.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace
{
  /** Write @p text to @p name in the scratch directory; returns its path. */
  std::string
  write_file(const std::string &directory,
             const std::string &name,
             const std::string &text)
  {
    const std::string path = directory + "/" + name;
    std::ofstream(path) << text;
    return path;
  }



  /** The parameters of the default scene with @p overrides. */
  Spall::SweepParameters
  parse(const std::vector<std::string> &overrides,
        const std::string              &scene_directory = "")
  {
    const Spall::Scene     scene("", overrides);
    Spall::SweepParameters parameters;
    parameters.parse_parameters(scene.prm, scene_directory);
    return parameters;
  }



  /** The message of the InputError that @p f throws ("" if none). */
  template <typename F>
  std::string
  message_of(const F &f, std::string *entry = nullptr)
  {
    try
      {
        f();
      }
    catch (const Spall::InputError &e)
      {
        if (entry)
          *entry = e.entry();
        return e.what();
      }
    return "";
  }
} // namespace



// A normal scene has none of it, and runs ignore it.
TEST(SweepParameters, DefaultIsEmpty)
{
  const auto p = parse({});
  EXPECT_TRUE(p.striking_velocities.empty());
  EXPECT_TRUE(p.experimental_data.empty());
  EXPECT_FALSE(p.reference_band);
}



TEST(SweepParameters, VelocitiesAndBand)
{
  const auto p = parse({"Sweep/Striking velocities=434, 606.5,749",
                        "Sweep/Reference ballistic limit band=350, 375"});
  EXPECT_EQ(p.striking_velocities, (std::vector<double>{434, 606.5, 749}));
  ASSERT_TRUE(p.reference_band);
  EXPECT_EQ(p.reference_band->first, 350);
  EXPECT_EQ(p.reference_band->second, 375);
}



TEST(SweepParameters, BadValuesNameTheEntry)
{
  std::string entry;
  EXPECT_EQ(message_of([] { parse({"Sweep/Striking velocities=300, 0"}); },
                       &entry),
            "a striking velocity must be > 0 m/s, not 0");
  EXPECT_EQ(entry, "Sweep/Striking velocities");
  EXPECT_EQ(message_of(
              [] { parse({"Sweep/Striking velocities=300, 400, 300"}); }),
            "300 m/s is given twice; give each velocity once");
  EXPECT_EQ(
    message_of([] { parse({"Sweep/Reference ballistic limit band=375, 350"}); },
               &entry),
    "the lower limit 375 m/s must be below the upper one 350 m/s");
  EXPECT_EQ(entry, "Sweep/Reference ballistic limit band");
  EXPECT_EQ(message_of(
              [] { parse({"Sweep/Reference ballistic limit band=350"}); }),
            "give two numbers, lower, upper (m/s), or nothing");
  // A negative velocity is refused by the entry's pattern already.
  EXPECT_NE(message_of([] {
              parse({"Sweep/Striking velocities=-3"});
            }).find("is not allowed"),
            std::string::npos);
}



// A relative data file is taken relative to the scene's directory; a
// missing one is refused with where it was looked for.
TEST(SweepParameters, DataFileBesideTheScene)
{
  const std::string dir = SpallTest::scratch_dir("sweep-parameters");
  write_file(dir,
             "points.csv",
             "striking_velocity,residual_velocity,citation\n1,0,x\n");
  const auto p = parse({"Sweep/Experimental data=points.csv"}, dir);
  EXPECT_EQ(p.experimental_data, dir + "/points.csv");
  std::string entry;
  EXPECT_EQ(
    message_of([&] { parse({"Sweep/Experimental data=nothere.csv"}, dir); },
               &entry),
    "cannot open the CSV file '" + dir +
      "/nothere.csv' (a relative path is taken relative to the "
      "scene file)");
  EXPECT_EQ(entry, "Sweep/Experimental data");
}



// Columns in any order, units after the names, other columns ignored, a
// quoted citation with commas and quotes, comments and blank lines.
TEST(ExperimentalPoints, ReadsAWellFormedFile)
{
  const std::string dir  = SpallTest::scratch_dir("sweep-points");
  const std::string file = write_file(
    dir,
    "points.csv",
    "# parser test input, not a measurement\n"
    "citation, shot, residual_velocity [m/s], striking_velocity [m/s]\n"
    "\n"
    "\"Author A, \"\"Title\"\", J. 1 (2000)\", 1, 0, 2.5\n"
    "  plain , 2, 1.5e1, 30\n");
  const auto points = Spall::Study::read_experimental_points(file);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].striking_velocity, 2.5);
  EXPECT_EQ(points[0].residual_velocity, 0);
  EXPECT_EQ(points[0].citation, "Author A, \"Title\", J. 1 (2000)");
  EXPECT_EQ(points[1].striking_velocity, 30);
  EXPECT_EQ(points[1].residual_velocity, 15);
  EXPECT_EQ(points[1].citation, "plain");
}



// Each bad file: "FILE:LINE: what".
TEST(ExperimentalPoints, BadFilesSayFileLineAndWhat)
{
  const std::string dir    = SpallTest::scratch_dir("sweep-bad-points");
  const std::string header = "striking_velocity,residual_velocity,citation\n";
  const auto        error  = [&](const std::string &text) {
    const std::string file = write_file(dir, "bad.csv", text);
    const std::string m =
      message_of([&] { Spall::Study::read_experimental_points(file); });
    EXPECT_EQ(m.rfind(file + ":", 0), 0u) << m;
    return m.substr(std::min(m.size(), file.size() + 1));
  };
  EXPECT_EQ(error("striking_velocity,citation\n1,x\n"),
            "1: the header has no column 'residual_velocity' (it needs "
            "striking_velocity, residual_velocity, citation, in any order)");
  EXPECT_EQ(error(header + "1,0,x\n2,abc,x\n"),
            "3: residual_velocity: 'abc' is not a finite number (m/s)");
  EXPECT_EQ(error(header + "1,0\n"), "2: the line has 2 cells, the header 3");
  EXPECT_EQ(error(header + "0,0,x\n"), "2: striking_velocity: 0 must be > 0");
  EXPECT_EQ(error(header + "2,-1,x\n"),
            "2: residual_velocity: -1 must be >= 0 (0 for a shot that did "
            "not perforate)");
  EXPECT_EQ(error(header + "2,1,\n"),
            "2: the citation is empty: say where the point comes from");
  EXPECT_EQ(error(header + "2,1,\"open\n"),
            "2: a quoted cell is not closed (a citation may hold commas "
            "inside quotes, not line breaks)");
  EXPECT_EQ(error(header), "1: the file has a header but no points");
  EXPECT_EQ(error(""),
            "1: the file is empty (it needs a header line and points)");
  EXPECT_EQ(error(header + "nan,1,x\n"),
            "2: striking_velocity: 'nan' is not a finite number (m/s)");
  EXPECT_EQ(message_of([&] {
              Spall::Study::read_experimental_points(dir + "/nothere.csv");
            }),
            dir + "/nothere.csv: cannot open the CSV file");
}
