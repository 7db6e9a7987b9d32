#ifndef spall_output_statistics_file_h
#define spall_output_statistics_file_h

/**
 * @file
 * The statistics table of a run, one row every N steps (ASPECT's
 * `statistics` file), as comma-separated values.
 */

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace Spall
{
  namespace Output
  {
    /**
     * A comma-separated table written row by row. The first line is the
     * header, `time [s],step [-],...`; every later line holds one row of
     * values. Each row is flushed to the operating system as soon as it is
     * added, so a run that crashes loses none of the rows written before.
     *
     * Values are written with `%.9e` (ten significant digits, a relative
     * error of at most 5e-10), integer columns as exact integers, NaN as
     * `nan` and infinities as `inf` and `-inf` (which strtod(), numpy and
     * pandas read back). Under MPI only one rank writes the file.
     */
    class StatisticsFile
    {
    public:
      /** One column of the table. */
      struct Column
      {
        /** Name in the header. Must not contain ',' or a line break. */
        std::string name;
        /**
         * Unit, written in brackets after the name: "s", "J", "-" for a
         * dimensionless quantity. An empty unit is written as "-". Must not
         * contain ',' or a line break.
         */
        std::string unit;
        /**
         * Whether the column holds integers (a step number, a count). Its
         * integral values are written exactly, without exponent; a
         * non-integral value in it is still written with `%.9e`.
         */
        bool integer = false;
      };

      /**
       * Create (or truncate) @p filename and write the header line for
       * @p columns.
       *
       * @throws std::logic_error if @p columns is empty, or a name or unit
       * contains ',' or a line break.
       * @throws std::runtime_error if the file cannot be opened or written.
       */
      StatisticsFile(const std::string &filename, std::vector<Column> columns);

      /**
       * Continue @p filename, written by an earlier run with the same
       * @p columns, after its first @p size bytes (a resumed run: what
       * came after its checkpoint is cut off).
       *
       * @throws std::runtime_error if the file is missing, shorter, or
       * has another header.
       */
      StatisticsFile(const std::string   &filename,
                     std::vector<Column>  columns,
                     const std::uintmax_t size);

      /** Bytes written to the file so far (header included). */
      std::uintmax_t
      size() const
      {
        return n_bytes;
      }

      StatisticsFile(const StatisticsFile &)            = delete;
      StatisticsFile &operator=(const StatisticsFile &) = delete;

      /**
       * Append one row and flush it.
       *
       * @throws std::logic_error if the number of @p values differs from the
       * number of columns; nothing is written in that case.
       * @throws std::runtime_error if the row cannot be written.
       */
      void add_row(const std::vector<double> &values);

      /** The columns, as given to the constructor. */
      const std::vector<Column> &get_columns() const;

      /** Name of the file written. */
      const std::string &get_filename() const;

    private:
      /** Name of the file written. */
      const std::string filename;

      /** The columns of the table. */
      const std::vector<Column> columns;

      /** The open file. */
      std::ofstream out;

      std::uintmax_t n_bytes = 0;

      /** The header line of the columns, with its line break. */
      std::string header() const;

      /** Check the columns (the constructors' std::logic_error). */
      void check_columns() const;
    };
  } // namespace Output
} // namespace Spall

#endif
