#ifndef spall_output_vtu_writer_h
#define spall_output_vtu_writer_h

/**
 * @file
 * VTK XML output of particle clouds (.vtu) and of the ParaView collection
 * (.pvd) that strings the output steps into a time series (deal.II step-18).
 */

#include <array>
#include <string>
#include <vector>

namespace Spall
{
  namespace Checkpoint
  {
    class Archive;
  }

  namespace Output
  {
    /**
     * One point-data array of a point cloud. The values are not copied: they
     * must stay valid until write_point_cloud_vtu() returns.
     */
    struct PointField
    {
      /** Array name shown in ParaView. Must be non-empty and unique. */
      std::string name;

      /**
       * Number of components per point, one of
       * - 1: scalar;
       * - 3: vector (2D callers pad the third component with 0);
       * - 6: symmetric tensor in deal.II's unrolled SymmetricTensor<2,3>
       *   order xx, yy, zz, xy, xz, yz (2D callers pad with 0); it is written
       *   as the full 9-component tensor, so ParaView shows it without any
       *   convention of its own about the order of symmetric components;
       * - 9: full tensor, row-major (xx, xy, xz, yx, ..., zz).
       */
      unsigned int n_components;

      /**
       * n_points * n_components doubles, point-major: the components of point
       * i are values[i*n_components ... (i+1)*n_components - 1]. May be nullptr
       * only if there are no points.
       */
      const double *values;
    };

    /**
     * Write the point cloud @p points, with one VTK_VERTEX cell per point and
     * the point data @p fields, as a VTK XML UnstructuredGrid file that
     * ParaView and VTK read.
     *
     * Every array is written inline, format="binary": the base64 encoding of
     * a UInt64 header holding the number of bytes of data followed by the
     * data themselves, in one base64 stream (VTK's layout for uncompressed
     * binary data; header_type="UInt64", byte order of the host). Points and
     * fields are Float64, connectivity and offsets Int64, cell types UInt8.
     * Inline base64 rather than appended raw data keeps the file well-formed
     * XML, which xmllint and any XML parser can check.
     *
     * The file is written to `filename + ".tmp"` and then renamed to
     * @p filename, so an interrupted write never leaves a truncated file
     * behind (a previous file of that name stays intact until the rename).
     * This protects against a killed process, not against a power loss (no
     * fsync).
     *
     * @throws std::invalid_argument if a field is malformed (number of
     * components, empty or duplicate name, nullptr values with points);
     * nothing is written in that case.
     * @throws std::runtime_error if the file cannot be written.
     */
    void write_point_cloud_vtu(const std::string &filename,
                               const std::vector<std::array<double, 3>> &points,
                               const std::vector<PointField> &fields);



    /**
     * Write line segments (cells of two vertices) and planar polygons
     * (three or more, in order around the polygon) to the VTK XML file
     * @p filename, atomically as write_point_cloud_vtu(), with one value
     * tuple per cell in each of @p cell_fields (cell data). Used for the
     * cracks. @throws std::invalid_argument for a cell of fewer than two
     * vertices or one that refers to a missing point, or a malformed field.
     */
    void write_polygons_vtu(const std::string                        &filename,
                            const std::vector<std::array<double, 3>> &points,
                            const std::vector<std::vector<unsigned int>> &cells,
                            const std::vector<PointField> &cell_fields);

    /** The VTK cell types that write_cells_vtu() writes. */
    enum class CellType : unsigned char
    {
      vertex     = 1,
      line       = 3,
      polygon    = 7,
      quad       = 9,
      hexahedron = 12
    };

    /**
     * Write the cells @p cells (vertex indices into @p points, in VTK's
     * order for their type: a quadrilateral counter-clockwise, a
     * hexahedron its bottom face counter-clockwise seen from inside, then
     * the top face above it) of the VTK types @p types, with the point data
     * @p point_fields (one tuple per point) and the cell data
     * @p cell_fields (one tuple per cell), atomically as
     * write_point_cloud_vtu(). A mesh whose cells share their vertices, so
     * that ParaView sees one connected body with its cell data constant
     * over each cell. @throws std::invalid_argument for a cell that refers
     * to a missing point, a vertex count that does not fit its type (2 for
     * a line, 4 for a quadrilateral, 8 for a hexahedron, at least 3 for a
     * polygon, 1 for a vertex), or a malformed field.
     */
    void write_cells_vtu(const std::string                            &filename,
                         const std::vector<std::array<double, 3>>     &points,
                         const std::vector<std::vector<unsigned int>> &cells,
                         const std::vector<CellType>                  &types,
                         const std::vector<PointField> &point_fields,
                         const std::vector<PointField> &cell_fields);

    /**
     * The .pvtu record @p filename of the pieces @p pieces (file names
     * relative to it), each written by write_cells_vtu() with fields of the
     * names and components of @p point_fields and @p cell_fields (their
     * values are not read), atomically.
     */
    void write_pvtu_record(const std::string              &filename,
                           const std::vector<std::string> &pieces,
                           const std::vector<PointField>  &point_fields,
                           const std::vector<PointField>  &cell_fields);

    /**
     * The record of a time series for ParaView: a .pvd "Collection" file with
     * one `<DataSet timestep="..." group="" part="..." file="..."/>` per
     * output file. Several parts may share one time (the FE mesh as part 0,
     * the particles as part 1), and ParaView shows them together.
     *
     * The record lives in memory; the caller calls write() after each add(),
     * and since write() replaces the file atomically, a run stopped at any
     * point leaves a valid series of the steps written so far. Under MPI only
     * one rank keeps and writes the record.
     */
    class PVDRecord
    {
    public:
      /**
       * Append a data set: @p relative_filename (relative to the directory of
       * the .pvd file, as ParaView resolves it) holds part @p part at
       * simulated time @p time. Units of @p time: s.
       *
       * @throws std::invalid_argument if @p time is not finite.
       */
      void add(const double       time,
               const std::string &relative_filename,
               const unsigned int part = 0);

      /**
       * Write all data sets added so far to @p pvd_filename, in the order they
       * were added, via a temporary file `pvd_filename + ".tmp"` and a rename.
       * Times are written with the shortest decimal form that reads back to
       * the same double.
       *
       * @throws std::runtime_error if the file cannot be written.
       */
      void write(const std::string &pvd_filename) const;

      /** Number of data sets added so far. */
      std::size_t n_data_sets() const;

      /** The data sets into or from @p archive (Checkpoint::Archive). */
      void checkpoint(Checkpoint::Archive &archive);

    private:
      /** One `<DataSet>` entry. */
      struct DataSet
      {
        double       time;
        unsigned int part;
        std::string  filename;
      };

      /** All entries, in the order of add(). */
      std::vector<DataSet> data_sets;
    };
  } // namespace Output
} // namespace Spall

#endif
