#include <spall/output/statistics_file.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <locale>
#include <stdexcept>

namespace Spall
{
  namespace Output
  {
    namespace
    {
      /** Whether @p text would break the CSV layout of a header cell. */
      bool
      breaks_csv(const std::string &text)
      {
        return text.find_first_of(",\n\r") != std::string::npos;
      }



      /** One cell of a row: @p value as described in StatisticsFile. */
      std::string
      format_value(const double value, const bool integer)
      {
        if (std::isnan(value))
          return "nan";
        if (std::isinf(value))
          return value > 0 ? "inf" : "-inf";

        char buffer[400];
        if (integer && value == std::floor(value))
          // %.0f of an integral double is its exact value, at any magnitude.
          std::snprintf(buffer, sizeof(buffer), "%.0f", value);
        else
          std::snprintf(buffer, sizeof(buffer), "%.9e", value);
        return buffer;
      }
    } // namespace



    StatisticsFile::StatisticsFile(const std::string  &filename,
                                   std::vector<Column> columns_)
      : filename(filename)
      , columns(std::move(columns_))
    {
      check_columns();
      out.open(filename, std::ios::out | std::ios::trunc);
      if (!out)
        throw std::runtime_error("Could not open <" + filename +
                                 "> for writing: " + std::strerror(errno));
      out.imbue(std::locale::classic());
      const std::string line = header();
      out << line << std::flush;
      n_bytes = line.size();
      if (!out)
        throw std::runtime_error("Could not write to <" + filename + ">.");
    }



    StatisticsFile::StatisticsFile(const std::string   &filename,
                                   std::vector<Column>  columns_,
                                   const std::uintmax_t size)
      : filename(filename)
      , columns(std::move(columns_))
    {
      check_columns();
      namespace fs = std::filesystem;
      std::error_code code;
      const auto      found = fs::file_size(filename, code);
      if (code || found < size)
        throw std::runtime_error("Cannot continue <" + filename + ">: it is " +
                                 (code ? "missing"
                                       : "shorter than the checkpoint's " +
                                           std::to_string(size) + " bytes"));
      {
        std::ifstream in(filename);
        std::string   first;
        std::getline(in, first);
        if (first + '\n' != header())
          throw std::runtime_error("Cannot continue <" + filename +
                                   ">: its columns are not this run's");
      }
      fs::resize_file(filename, size, code);
      if (code)
        throw std::runtime_error("Cannot continue <" + filename +
                                 ">: " + code.message());
      out.open(filename, std::ios::out | std::ios::app);
      if (!out)
        throw std::runtime_error("Could not open <" + filename +
                                 "> for writing: " + std::strerror(errno));
      out.imbue(std::locale::classic());
      n_bytes = size;
    }



    void
    StatisticsFile::check_columns() const
    {
      if (columns.empty())
        throw std::logic_error("StatisticsFile <" + filename +
                               ">: no columns given.");
      for (const Column &column : columns)
        if (column.name.empty() || breaks_csv(column.name) ||
            breaks_csv(column.unit))
          throw std::logic_error("StatisticsFile <" + filename +
                                 ">: the column name <" + column.name +
                                 "> or unit <" + column.unit +
                                 "> is empty or contains ',' or a line "
                                 "break.");
    }



    std::string
    StatisticsFile::header() const
    {
      std::string line;
      for (std::size_t i = 0; i < columns.size(); ++i)
        line += (i > 0 ? "," : "") + columns[i].name + " [" +
                (columns[i].unit.empty() ? "-" : columns[i].unit) + "]";
      return line + '\n';
    }



    void
    StatisticsFile::add_row(const std::vector<double> &values)
    {
      if (values.size() != columns.size())
        throw std::logic_error("StatisticsFile <" + filename + ">: a row of " +
                               std::to_string(values.size()) + " values for " +
                               std::to_string(columns.size()) + " columns.");

      // Assemble the whole line first, so the stream sees one write.
      std::string line;
      for (std::size_t i = 0; i < values.size(); ++i)
        {
          if (i > 0)
            line += ',';
          line += format_value(values[i], columns[i].integer);
        }
      line += '\n';
      out << line << std::flush;
      n_bytes += line.size();
      if (!out)
        throw std::runtime_error("Could not write to <" + filename +
                                 "> (disk full?)");
    }



    const std::vector<StatisticsFile::Column> &
    StatisticsFile::get_columns() const
    {
      return columns;
    }



    const std::string &
    StatisticsFile::get_filename() const
    {
      return filename;
    }
  } // namespace Output
} // namespace Spall
