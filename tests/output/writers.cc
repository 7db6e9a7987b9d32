// The output writers: VTU and PVD files, the statistics table, the JSON
// summary and the progress line. Every file written is read back with an
// independent parser (Boost.PropertyTree for XML and JSON, a base64 decoder
// written here), so that a test fails if ParaView or a script could not read
// what the writer produced.
#include <spall/output/progress.h>
#include <spall/output/statistics_file.h>
#include <spall/output/summary_json.h>
#include <spall/output/vtu_writer.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace
{
  using namespace Spall::Output;
  namespace fs = std::filesystem;
  using boost::property_tree::ptree;

  /** A fresh directory for one test, removed at the end. */
  class TemporaryDirectory
  {
  public:
    TemporaryDirectory()
    {
      const auto *info =
        ::testing::UnitTest::GetInstance()->current_test_info();
      path = fs::temp_directory_path() /
             ("spall_output_" + std::string(info->name()) + "_" +
              std::to_string(getpid()));
      fs::remove_all(path);
      fs::create_directories(path);
    }

    ~TemporaryDirectory()
    {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }

    /** Names of all files in the directory. */
    std::vector<std::string>
    files() const
    {
      std::vector<std::string> names;
      for (const auto &entry : fs::directory_iterator(path))
        names.push_back(entry.path().filename().string());
      std::sort(names.begin(), names.end());
      return names;
    }

    fs::path path;
  };

  std::string
  read_file(const fs::path &filename)
  {
    std::ifstream      in(filename, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /** Decode base64, ignoring whitespace; throws on a malformed input. */
  std::vector<unsigned char>
  decode_base64(const std::string &text)
  {
    std::string symbols;
    for (const char c : text)
      if (!std::isspace(static_cast<unsigned char>(c)))
        symbols += c;
    if (symbols.size() % 4 != 0)
      throw std::runtime_error("base64 length not a multiple of 4");

    const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::vector<unsigned char> bytes;
    for (std::size_t i = 0; i < symbols.size(); i += 4)
      {
        unsigned int group = 0, n_padding = 0;
        for (unsigned int j = 0; j < 4; ++j)
          {
            const char c = symbols[i + j];
            group <<= 6;
            if (c == '=')
              ++n_padding;
            else
              {
                const std::size_t index = alphabet.find(c);
                if (index == std::string::npos || n_padding > 0)
                  throw std::runtime_error("bad base64 symbol");
                group |= index;
              }
          }
        if (n_padding > 2 || (n_padding > 0 && i + 4 != symbols.size()))
          throw std::runtime_error("bad base64 padding");
        for (unsigned int j = 0; j < 3 - n_padding; ++j)
          bytes.push_back((group >> (16 - 8 * j)) & 0xff);
      }
    return bytes;
  }

  /**
   * The values of an inline binary DataArray with a UInt64 header: checks
   * that the header gives the number of bytes that follow it.
   */
  template <typename T>
  std::vector<T>
  decode_data_array(const ptree &array)
  {
    EXPECT_EQ(array.get<std::string>("<xmlattr>.format"), "binary");
    const std::vector<unsigned char> bytes =
      decode_base64(array.get_value<std::string>());
    if (bytes.size() < sizeof(std::uint64_t))
      {
        ADD_FAILURE() << "DataArray shorter than its header";
        return {};
      }
    std::uint64_t n_bytes;
    std::memcpy(&n_bytes, bytes.data(), sizeof(n_bytes));
    if (n_bytes != bytes.size() - sizeof(n_bytes) || n_bytes % sizeof(T) != 0)
      {
        ADD_FAILURE() << "DataArray header says " << n_bytes
                      << " bytes, the data have "
                      << bytes.size() - sizeof(n_bytes);
        return {};
      }
    std::vector<T> values(n_bytes / sizeof(T));
    std::memcpy(values.data(), bytes.data() + sizeof(n_bytes), n_bytes);
    return values;
  }

  /** The DataArray children of @p parent, by name. */
  std::map<std::string, const ptree *>
  data_arrays(const ptree &parent)
  {
    std::map<std::string, const ptree *> arrays;
    for (const auto &child : parent)
      if (child.first == "DataArray")
        arrays[child.second.get<std::string>("<xmlattr>.Name")] = &child.second;
    return arrays;
  }



  TEST(VtuWriter, PointCloudReadsBack)
  {
    const TemporaryDirectory directory;
    const std::string        filename =
      (directory.path / "particles_0001.vtu").string();

    const unsigned int                 n_points = 5;
    std::vector<std::array<double, 3>> points;
    std::vector<double>                damage, velocity, stress, F;
    for (unsigned int i = 0; i < n_points; ++i)
      {
        points.push_back({{0.1 * i, -2.5 * i, 1e-300 * i}});
        damage.push_back(i / 7.);
        for (unsigned int c = 0; c < 3; ++c)
          velocity.push_back(10. * i + c);
        // xx, yy, zz, xy, xz, yz as deal.II unrolls a SymmetricTensor<2,3>.
        for (unsigned int c = 0; c < 6; ++c)
          stress.push_back(100. * i + c);
        for (unsigned int c = 0; c < 9; ++c)
          F.push_back(1000. * i + c);
      }
    write_point_cloud_vtu(filename,
                          points,
                          {{"damage", 1, damage.data()},
                           {"velocity", 3, velocity.data()},
                           {"stress", 6, stress.data()},
                           {"F", 9, F.data()}});
    EXPECT_EQ(directory.files(),
              std::vector<std::string>{"particles_0001.vtu"});

    ptree tree;
    boost::property_tree::read_xml(filename, tree);
    const ptree &vtk = tree.get_child("VTKFile");
    EXPECT_EQ(vtk.get<std::string>("<xmlattr>.type"), "UnstructuredGrid");
    EXPECT_EQ(vtk.get<std::string>("<xmlattr>.header_type"), "UInt64");
    EXPECT_EQ(vtk.get<std::string>("<xmlattr>.byte_order"), "LittleEndian");
    const ptree &piece = vtk.get_child("UnstructuredGrid.Piece");
    EXPECT_EQ(piece.get<unsigned int>("<xmlattr>.NumberOfPoints"), n_points);
    EXPECT_EQ(piece.get<unsigned int>("<xmlattr>.NumberOfCells"), n_points);

    const ptree &points_array = piece.get_child("Points.DataArray");
    EXPECT_EQ(points_array.get<std::string>("<xmlattr>.type"), "Float64");
    EXPECT_EQ(points_array.get<unsigned int>("<xmlattr>.NumberOfComponents"),
              3u);
    const std::vector<double> read_points =
      decode_data_array<double>(points_array);
    ASSERT_EQ(read_points.size(), 3 * n_points);
    for (unsigned int i = 0; i < n_points; ++i)
      for (unsigned int d = 0; d < 3; ++d)
        EXPECT_EQ(read_points[3 * i + d], points[i][d]);

    const auto cells = data_arrays(piece.get_child("Cells"));
    ASSERT_EQ(cells.size(), 3u);
    EXPECT_EQ(cells.at("connectivity")->get<std::string>("<xmlattr>.type"),
              "Int64");
    EXPECT_EQ(cells.at("types")->get<std::string>("<xmlattr>.type"), "UInt8");
    const auto connectivity =
      decode_data_array<std::int64_t>(*cells.at("connectivity"));
    const auto offsets = decode_data_array<std::int64_t>(*cells.at("offsets"));
    const auto types   = decode_data_array<std::uint8_t>(*cells.at("types"));
    ASSERT_EQ(connectivity.size(), n_points);
    ASSERT_EQ(offsets.size(), n_points);
    ASSERT_EQ(types.size(), n_points);
    for (unsigned int i = 0; i < n_points; ++i)
      {
        EXPECT_EQ(connectivity[i], std::int64_t(i));
        EXPECT_EQ(offsets[i], std::int64_t(i + 1));
        EXPECT_EQ(types[i], 1u); // VTK_VERTEX
      }

    const auto fields = data_arrays(piece.get_child("PointData"));
    ASSERT_EQ(fields.size(), 4u);
    EXPECT_EQ(
      fields.at("damage")->get<unsigned int>("<xmlattr>.NumberOfComponents", 1),
      1u);
    EXPECT_EQ(
      fields.at("velocity")->get<unsigned int>("<xmlattr>.NumberOfComponents"),
      3u);
    EXPECT_EQ(fields.at("stress")->get<unsigned int>(
                "<xmlattr>.NumberOfComponents"),
              9u);
    EXPECT_EQ(fields.at("F")->get<unsigned int>("<xmlattr>.NumberOfComponents"),
              9u);

    const auto read_damage = decode_data_array<double>(*fields.at("damage"));
    const auto read_velocity =
      decode_data_array<double>(*fields.at("velocity"));
    const auto read_stress = decode_data_array<double>(*fields.at("stress"));
    const auto read_F      = decode_data_array<double>(*fields.at("F"));
    ASSERT_EQ(read_damage.size(), n_points);
    ASSERT_EQ(read_velocity.size(), 3 * n_points);
    ASSERT_EQ(read_stress.size(), 9 * n_points);
    ASSERT_EQ(read_F.size(), 9 * n_points);
    EXPECT_EQ(read_damage, damage);
    EXPECT_EQ(read_velocity, velocity);
    EXPECT_EQ(read_F, F);
    // The symmetric tensor as a full row-major tensor: point 3 has
    // xx = 300, yy = 301, zz = 302, xy = 303, xz = 304, yz = 305.
    const std::vector<double> full(read_stress.begin() + 27,
                                   read_stress.begin() + 36);
    EXPECT_EQ(
      full, (std::vector<double>{300, 303, 304, 303, 301, 305, 304, 305, 302}));
  }



  TEST(VtuWriter, EmptyCloudAndBadFields)
  {
    const TemporaryDirectory directory;
    const std::string        filename = (directory.path / "empty.vtu").string();
    write_point_cloud_vtu(filename, {}, {{"damage", 1, nullptr}});
    ptree tree;
    boost::property_tree::read_xml(filename, tree);
    const ptree &piece = tree.get_child("VTKFile.UnstructuredGrid.Piece");
    EXPECT_EQ(piece.get<unsigned int>("<xmlattr>.NumberOfPoints"), 0u);
    EXPECT_TRUE(decode_data_array<double>(
                  *data_arrays(piece.get_child("PointData")).at("damage"))
                  .empty());

    // Malformed fields are refused before anything is written.
    const std::vector<std::array<double, 3>> points(2, {{0., 0., 0.}});
    const std::vector<double>                values(2 * 9, 1.);
    const std::string bad = (directory.path / "bad.vtu").string();
    EXPECT_THROW(write_point_cloud_vtu(bad, points, {{"x", 2, values.data()}}),
                 std::invalid_argument);
    EXPECT_THROW(write_point_cloud_vtu(bad, points, {{"", 1, values.data()}}),
                 std::invalid_argument);
    EXPECT_THROW(write_point_cloud_vtu(bad,
                                       points,
                                       {{"x", 1, values.data()},
                                        {"x", 3, values.data()}}),
                 std::invalid_argument);
    EXPECT_THROW(write_point_cloud_vtu(bad, points, {{"x", 1, nullptr}}),
                 std::invalid_argument);
    EXPECT_EQ(directory.files(), std::vector<std::string>{"empty.vtu"});

    // A directory that does not exist: an error, not a silent loss.
    EXPECT_THROW(write_point_cloud_vtu(
                   (directory.path / "missing" / "a.vtu").string(), points, {}),
                 std::runtime_error);
  }



  TEST(VtuWriter, CellsShareVerticesAndCarryCellData)
  {
    // Two quadrilaterals side by side: six shared vertices, not eight,
    // point data per vertex, cell data per cell, VTK_QUAD types.
    const TemporaryDirectory directory;
    const std::string        filename = (directory.path / "cells.vtu").string();
    const std::vector<std::array<double, 3>>     points = {{{0., 0., 0.}},
                                                           {{1., 0., 0.}},
                                                           {{2., 0., 0.}},
                                                           {{0., 1., 0.}},
                                                           {{1., 1., 0.}},
                                                           {{2., 1., 0.}}};
    const std::vector<std::vector<unsigned int>> cells  = {{0, 1, 4, 3},
                                                           {1, 2, 5, 4}};
    const std::vector<double> u = {0, 1, 2, 3, 4, 5}, stress = {7., 8.};
    write_cells_vtu(filename,
                    points,
                    cells,
                    {CellType::quad, CellType::quad},
                    {{"u", 1, u.data()}},
                    {{"stress_xx", 1, stress.data()}});
    ptree tree;
    boost::property_tree::read_xml(filename, tree);
    const ptree &piece = tree.get_child("VTKFile.UnstructuredGrid.Piece");
    EXPECT_EQ(piece.get<unsigned int>("<xmlattr>.NumberOfPoints"), 6u);
    EXPECT_EQ(piece.get<unsigned int>("<xmlattr>.NumberOfCells"), 2u);
    EXPECT_EQ(decode_data_array<double>(
                *data_arrays(piece.get_child("PointData")).at("u")),
              u);
    EXPECT_EQ(decode_data_array<double>(
                *data_arrays(piece.get_child("CellData")).at("stress_xx")),
              stress);
    const auto cell_arrays = data_arrays(piece.get_child("Cells"));
    EXPECT_EQ(decode_data_array<std::int64_t>(*cell_arrays.at("connectivity")),
              (std::vector<std::int64_t>{0, 1, 4, 3, 1, 2, 5, 4}));
    EXPECT_EQ(decode_data_array<std::uint8_t>(*cell_arrays.at("types")),
              (std::vector<std::uint8_t>{9, 9}));

    // A vertex count that does not fit the type, or a missing point.
    const std::string bad = (directory.path / "bad.vtu").string();
    EXPECT_THROW(
      write_cells_vtu(bad, points, {{0, 1, 4}}, {CellType::quad}, {}, {}),
      std::invalid_argument);
    EXPECT_THROW(
      write_cells_vtu(bad, points, {{0, 1, 4, 9}}, {CellType::quad}, {}, {}),
      std::invalid_argument);

    // The record names the pieces and declares the same arrays.
    const std::string record = (directory.path / "cells.pvtu").string();
    write_pvtu_record(record,
                      {"cells.vtu"},
                      {{"u", 1, nullptr}},
                      {{"stress_xx", 1, nullptr}});
    ptree pvtu;
    boost::property_tree::read_xml(record, pvtu);
    const ptree &grid = pvtu.get_child("VTKFile.PUnstructuredGrid");
    EXPECT_EQ(grid.get<std::string>("PCellData.PDataArray.<xmlattr>.Name"),
              "stress_xx");
    EXPECT_EQ(grid.get<std::string>("PPointData.PDataArray.<xmlattr>.Name"),
              "u");
    EXPECT_EQ(grid.get<std::string>("Piece.<xmlattr>.Source"), "cells.vtu");
    EXPECT_EQ(directory.files(),
              (std::vector<std::string>{"cells.pvtu", "cells.vtu"}));
  }



  TEST(PVDRecord, TwoTimesTwoParts)
  {
    const TemporaryDirectory directory;
    const std::string pvd_filename = (directory.path / "solution.pvd").string();

    const std::vector<double> times = {0., 1. / 3. * 1e-5};
    PVDRecord                 record;
    for (unsigned int k = 0; k < times.size(); ++k)
      {
        record.add(times[k], "mesh_" + std::to_string(k) + ".vtu", 0);
        record.write(pvd_filename);
        record.add(times[k], "particles & co_" + std::to_string(k) + ".vtu", 1);
        record.write(pvd_filename);

        // After each write the record on disk is complete and valid.
        ptree tree;
        boost::property_tree::read_xml(pvd_filename, tree);
        EXPECT_EQ(tree.get<std::string>("VTKFile.<xmlattr>.type"),
                  "Collection");
        EXPECT_EQ(tree.get_child("VTKFile.Collection").size(), 2 * (k + 1));
        EXPECT_EQ(directory.files(), std::vector<std::string>{"solution.pvd"});
      }
    EXPECT_EQ(record.n_data_sets(), 4u);
    EXPECT_THROW(record.add(std::numeric_limits<double>::quiet_NaN(), "x.vtu"),
                 std::invalid_argument);

    ptree tree;
    boost::property_tree::read_xml(pvd_filename, tree);
    unsigned int i = 0;
    for (const auto &data_set : tree.get_child("VTKFile.Collection"))
      {
        ASSERT_EQ(data_set.first, "DataSet");
        const ptree       &attributes = data_set.second.get_child("<xmlattr>");
        const unsigned int k = i / 2, part = i % 2;
        // Times round-trip exactly.
        EXPECT_EQ(std::stod(attributes.get<std::string>("timestep")), times[k]);
        EXPECT_EQ(attributes.get<std::string>("group"), "");
        EXPECT_EQ(attributes.get<unsigned int>("part"), part);
        EXPECT_EQ(attributes.get<std::string>("file"),
                  (part == 0 ? "mesh_" : "particles & co_") +
                    std::to_string(k) + ".vtu");
        ++i;
      }
    EXPECT_EQ(i, 4u);
  }



  TEST(StatisticsFile, HeaderAndRows)
  {
    const TemporaryDirectory directory;
    const fs::path           filename = directory.path / "statistics";

    const std::vector<std::vector<double>> rows = {
      {0., 0., 1.},
      {1.2345678912345e-7, 1234567., -9.87654321e+12},
      {2.5e-300, 9007199254740992., 1. / 3.},
      {std::numeric_limits<double>::quiet_NaN(),
       2.5,
       -std::numeric_limits<double>::infinity()}};
    {
      StatisticsFile statistics(filename.string(),
                                {{"time", "s"},
                                 {"step", "-", true},
                                 {"kinetic energy", "J"}});
      EXPECT_THROW(statistics.add_row({1., 2.}), std::logic_error);
      EXPECT_THROW(statistics.add_row({1., 2., 3., 4.}), std::logic_error);
      for (const auto &row : rows)
        statistics.add_row(row);

      // Everything is on disk while the file is still open.
      std::istringstream in(read_file(filename));
      std::string        line;
      std::getline(in, line);
      EXPECT_EQ(line, "time [s],step [-],kinetic energy [J]");
      for (const auto &row : rows)
        {
          ASSERT_TRUE(std::getline(in, line));
          std::istringstream cells(line);
          std::string        cell;
          for (unsigned int c = 0; c < row.size(); ++c)
            {
              ASSERT_TRUE(std::getline(cells, cell, ','));
              const double value = std::strtod(cell.c_str(), nullptr);
              if (std::isnan(row[c]))
                {
                  EXPECT_EQ(cell, "nan");
                  EXPECT_TRUE(std::isnan(value));
                }
              else if (std::isinf(row[c]))
                {
                  EXPECT_EQ(cell, row[c] > 0 ? "inf" : "-inf");
                  EXPECT_EQ(value, row[c]);
                }
              else
                EXPECT_LE(std::abs(value - row[c]), 1e-9 * std::abs(row[c]))
                  << cell;
            }
          EXPECT_FALSE(std::getline(cells, cell, ','));
        }
      EXPECT_FALSE(std::getline(in, line));
    }

    // Integral values in the integer column are written exactly; others are
    // not rounded.
    std::istringstream       in(read_file(filename));
    std::string              line;
    std::vector<std::string> steps;
    while (std::getline(in, line))
      {
        const std::size_t first = line.find(',');
        steps.push_back(
          line.substr(first + 1, line.find(',', first + 1) - first - 1));
      }
    EXPECT_EQ(
      steps,
      (std::vector<std::string>{
        "step [-]", "0", "1234567", "9007199254740992", "2.500000000e+00"}));

    EXPECT_THROW(StatisticsFile((directory.path / "s2").string(),
                                {{"a,b", "s"}}),
                 std::logic_error);
    EXPECT_THROW(StatisticsFile((directory.path / "s3").string(), {}),
                 std::logic_error);
  }



  TEST(JsonObject, RoundTripNestedEscapedAndOrdered)
  {
    const TemporaryDirectory directory;
    const fs::path           filename = directory.path / "summary.json";

    JsonObject timing;
    timing.set("wall time", 12.5);
    timing.set("n_steps", 1234u);

    JsonObject summary;
    summary.set("name", "impact \"plate\"\\test\nline two\t\x01");
    summary.set("third", 1. / 3.);
    summary.set("one", 1.);
    summary.set("large", 1.7976931348623157e308);
    summary.set("tiny", 4.9406564584124654e-324);
    summary.set("negative", -42);
    summary.set("size", std::size_t(7));
    summary.set("converged", true);
    summary.set("not a number", std::numeric_limits<double>::quiet_NaN());
    summary.set("timing", timing);
    summary.set("energies", std::vector<double>{0.1, -2., 3e-20});
    summary.set("files", std::vector<std::string>{"a.vtu", "b \"c\".vtu"});
    summary.set("empty", JsonObject());
    // Replacing a key keeps its position, and may change its type.
    summary.set("third", "replaced");
    EXPECT_EQ(summary.size(), 13u);
    EXPECT_TRUE(summary.contains("timing"));
    EXPECT_FALSE(summary.contains("missing"));

    summary.write(filename.string());
    EXPECT_EQ(directory.files(), std::vector<std::string>{"summary.json"});

    const std::string text = read_file(filename);
    EXPECT_EQ(text, summary.dump() + "\n");
    EXPECT_NE(text.find("\"not a number\": null"), std::string::npos);
    EXPECT_NE(text.find("\"one\": 1.0,"), std::string::npos);
    EXPECT_NE(text.find("\\u0001"), std::string::npos);
    EXPECT_EQ(text.find("nan"), std::string::npos);

    for (const std::string &dumped : {text, summary.dump(0), summary.dump(4)})
      {
        std::istringstream in(dumped);
        ptree              tree;
        boost::property_tree::read_json(in, tree);

        std::vector<std::string> keys;
        for (const auto &member : tree)
          keys.push_back(member.first);
        EXPECT_EQ(keys,
                  (std::vector<std::string>{"name",
                                            "third",
                                            "one",
                                            "large",
                                            "tiny",
                                            "negative",
                                            "size",
                                            "converged",
                                            "not a number",
                                            "timing",
                                            "energies",
                                            "files",
                                            "empty"}));
        EXPECT_EQ(tree.get<std::string>("name"),
                  "impact \"plate\"\\test\nline two\t\x01");
        EXPECT_EQ(tree.get<std::string>("third"), "replaced");
        EXPECT_EQ(tree.get<double>("one"), 1.);
        EXPECT_EQ(std::stod(tree.get<std::string>("large")),
                  1.7976931348623157e308);
        EXPECT_EQ(std::strtod(tree.get<std::string>("tiny").c_str(), nullptr),
                  4.9406564584124654e-324);
        EXPECT_EQ(tree.get<int>("negative"), -42);
        EXPECT_EQ(tree.get<std::string>("size"), "7");
        EXPECT_EQ(tree.get<std::string>("converged"), "true");
        EXPECT_EQ(tree.get<std::string>("not a number"), "null");
        EXPECT_EQ(tree.get<double>("timing.wall time"), 12.5);
        EXPECT_EQ(tree.get<std::string>("timing.n_steps"), "1234");
        EXPECT_TRUE(tree.get_child("empty").empty());

        std::vector<double> energies;
        for (const auto &element : tree.get_child("energies"))
          energies.push_back(std::stod(element.second.data()));
        EXPECT_EQ(energies, (std::vector<double>{0.1, -2., 3e-20}));
        std::vector<std::string> files;
        for (const auto &element : tree.get_child("files"))
          files.push_back(element.second.data());
        EXPECT_EQ(files, (std::vector<std::string>{"a.vtu", "b \"c\".vtu"}));
      }

    // Exact round trip of a double that needs all 17 digits.
    JsonObject number;
    number.set("x", 0.1 + 0.2);
    std::istringstream in(number.dump());
    ptree              tree;
    boost::property_tree::read_json(in, tree);
    EXPECT_EQ(std::stod(tree.get<std::string>("x")), 0.1 + 0.2);
    EXPECT_EQ(JsonObject().dump(), "{}");
    EXPECT_EQ(number.dump(0), "{\"x\":0.30000000000000004}");
  }



  /** Number of occurrences of @p c in @p text. */
  std::size_t
  count(const std::string &text, const char c)
  {
    return std::count(text.begin(), text.end(), c);
  }

  TEST(Progress, PlainLinesEveryTenPercent)
  {
    std::ostringstream out;
    const double       end_time = 2e-4;
    {
      Progress progress(end_time, out, 0);
      EXPECT_FALSE(progress.is_tty());
      for (unsigned int step = 1; step <= 1000; ++step)
        progress.update(end_time * step / 1000, step, end_time / 1000);
      const std::string before_finish = out.str();
      // One line at the first update, then one at each 10 % of the end time.
      EXPECT_GE(count(before_finish, '\n'), 10u);
      EXPECT_LE(count(before_finish, '\n'), 11u);
      EXPECT_EQ(count(before_finish, '\r'), 0u);
      EXPECT_NE(before_finish.find("t = 1.000e-04 s (50.0 %)  step 500  "
                                   "dt = 2.00e-07 s  elapsed 0:00:00  ETA "
                                   "0:00:00\n"),
                std::string::npos)
        << before_finish;
      progress.finish();
      progress.finish();
    }
    const std::string text = out.str();
    // finish() adds the final state, unless just printed, and the wall time.
    EXPECT_LE(count(text, '\n'), 13u);
    EXPECT_NE(text.find("t = 2.000e-04 s (100.0 %)  step 1000  "),
              std::string::npos);
    EXPECT_NE(text.find("Step loop wall time 0:00:00"), std::string::npos);
  }



  TEST(Progress, TerminalLineRewritten)
  {
    std::ostringstream out;
    const double       end_time = 1.;
    const auto         start    = std::chrono::steady_clock::now();
    {
      Progress progress(end_time, out, 1);
      EXPECT_TRUE(progress.is_tty());
      for (unsigned int step = 1; step <= 1000; ++step)
        progress.update(end_time * step / 1000, step, 1e-3);
      const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
      // Rewritten at the first update and at most every 0.25 s after.
      EXPECT_GE(count(out.str(), '\r'), 1u);
      EXPECT_LE(count(out.str(), '\r'), 1 + std::ceil(seconds / 0.25));
      EXPECT_EQ(count(out.str(), '\n'), 0u);
      progress.finish();
    }
    const std::string text = out.str();
    EXPECT_NE(text.find("ETA"), std::string::npos);
    EXPECT_NE(text.find("\rt = 1.000e+00 s (100.0 %)  step 1000"),
              std::string::npos);
    EXPECT_EQ(count(text, '\n'), 2u);
    EXPECT_NE(text.find("Step loop wall time"), std::string::npos);

    EXPECT_THROW(Progress(0., out, 0), std::invalid_argument);
    // A stream that is not std::cout is no terminal unless forced.
    EXPECT_FALSE(Progress(1., out).is_tty());
  }
} // namespace
