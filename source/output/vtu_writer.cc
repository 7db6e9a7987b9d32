#include <spall/checkpoint/archive.h>
#include <spall/output/atomic_file.h>
#include <spall/output/vtu_writer.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <locale>
#include <set>
#include <stdexcept>

namespace Spall
{
  namespace Output
  {
    namespace
    {
      /** @p text with the five XML special characters replaced by entities. */
      std::string
      xml_escape(const std::string &text)
      {
        std::string escaped;
        escaped.reserve(text.size());
        for (const char c : text)
          switch (c)
            {
              case '&':
                escaped += "&amp;";
                break;
              case '<':
                escaped += "&lt;";
                break;
              case '>':
                escaped += "&gt;";
                break;
              case '"':
                escaped += "&quot;";
                break;
              case '\'':
                escaped += "&apos;";
                break;
              default:
                escaped += c;
            }
        return escaped;
      }



      /** Shortest decimal representation of @p x that reads back exactly. */
      std::string
      round_trip_string(const double x)
      {
        char       buffer[32];
        const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
        return std::string(buffer, result.ptr);
      }



      /** "LittleEndian" or "BigEndian", whichever the host is. */
      const char *
      host_byte_order()
      {
        const std::uint16_t one = 1;
        unsigned char       first_byte;
        std::memcpy(&first_byte, &one, 1);
        return first_byte == 1 ? "LittleEndian" : "BigEndian";
      }



      /**
       * The XML declaration and the opening VTKFile element of @p type
       * ("UnstructuredGrid", "PUnstructuredGrid"), as every file here
       * starts.
       */
      void
      open_vtk_file(std::ostream &out, const char *type)
      {
        out << "<?xml version=\"1.0\"?>\n"
            << "<VTKFile type=\"" << type << "\" version=\"1.0\" "
            << "byte_order=\"" << host_byte_order()
            << "\" header_type=\"UInt64\">\n";
      }



      /**
       * Base64 encoder that streams its input: bytes come in pieces of any
       * length and go out in buffered blocks, so a large point cloud is never
       * held twice in memory. finish() pads the last group with '='.
       */
      class Base64Stream
      {
      public:
        explicit Base64Stream(std::ostream &out)
          : out(out)
        {
          buffer.reserve(buffer_size + 4);
        }

        void
        write(const void *data, const std::size_t n_bytes)
        {
          const unsigned char *bytes = static_cast<const unsigned char *>(data);
          const unsigned char *end   = bytes + n_bytes;
          while (n_pending > 0 && n_pending < 3 && bytes != end)
            pending[n_pending++] = *bytes++;
          if (n_pending == 3)
            encode_group(pending, 3);
          for (; end - bytes >= 3; bytes += 3)
            encode_group(bytes, 3);
          while (bytes != end)
            pending[n_pending++] = *bytes++;
          if (buffer.size() >= buffer_size)
            flush_buffer();
        }

        void
        finish()
        {
          if (n_pending > 0)
            encode_group(pending, n_pending);
          flush_buffer();
        }

      private:
        static constexpr std::size_t buffer_size = 1 << 16;

        /** Encode the @p n (1, 2 or 3) bytes at @p bytes as one group. */
        void
        encode_group(const unsigned char *bytes, const unsigned int n)
        {
          static const char alphabet[] =
            "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
          const unsigned int group = (bytes[0] << 16) |
                                     ((n > 1 ? bytes[1] : 0) << 8) |
                                     (n > 2 ? bytes[2] : 0);
          buffer += alphabet[(group >> 18) & 63];
          buffer += alphabet[(group >> 12) & 63];
          buffer += n > 1 ? alphabet[(group >> 6) & 63] : '=';
          buffer += n > 2 ? alphabet[group & 63] : '=';
          n_pending = 0;
        }

        void
        flush_buffer()
        {
          out.write(buffer.data(), buffer.size());
          buffer.clear();
        }

        std::ostream &out;
        std::string   buffer;
        unsigned char pending[3];
        unsigned int  n_pending = 0;
      };



      /**
       * Write one `<DataArray>` of @p n_tuples tuples of @p n_components
       * values of type @p T. @p get_tuple(i, tuple) fills the tuple i.
       */
      template <typename T, typename GetTuple>
      void
      write_data_array(std::ostream      &out,
                       const char        *vtk_type,
                       const std::string &name,
                       const unsigned int n_components,
                       const std::size_t  n_tuples,
                       const GetTuple    &get_tuple)
      {
        out << "        <DataArray type=\"" << vtk_type << "\" Name=\""
            << xml_escape(name) << "\"";
        if (n_components != 1)
          out << " NumberOfComponents=\"" << n_components << "\"";
        out << " format=\"binary\">\n          ";

        Base64Stream        base64(out);
        const std::uint64_t n_bytes = n_tuples * n_components * sizeof(T);
        base64.write(&n_bytes, sizeof(n_bytes));
        std::vector<T> tuple(n_components);
        for (std::size_t i = 0; i < n_tuples; ++i)
          {
            get_tuple(i, tuple.data());
            base64.write(tuple.data(), n_components * sizeof(T));
          }
        base64.finish();
        out << "\n        </DataArray>\n";
      }



      /** Check @p fields before anything is written. */
      void
      check_fields(const std::vector<PointField> &fields,
                   const std::size_t              n_points)
      {
        std::set<std::string> names;
        for (const PointField &field : fields)
          {
            if (field.name.empty())
              throw std::invalid_argument(
                "write_point_cloud_vtu: a field has an empty name.");
            if (!names.insert(field.name).second)
              throw std::invalid_argument("write_point_cloud_vtu: field <" +
                                          field.name + "> appears twice.");
            if (field.n_components != 1 && field.n_components != 3 &&
                field.n_components != 6 && field.n_components != 9)
              throw std::invalid_argument(
                "write_point_cloud_vtu: field <" + field.name + "> has " +
                std::to_string(field.n_components) +
                " components; only 1, 3, 6 (symmetric tensor) and 9 are "
                "supported.");
            if (n_points > 0 && field.values == nullptr)
              throw std::invalid_argument("write_point_cloud_vtu: field <" +
                                          field.name + "> has no values.");
          }
      }
      /** The fields as data arrays of @p n tuples (point or cell data). */
      void
      write_fields(std::ostream                  &out,
                   const std::vector<PointField> &fields,
                   const std::size_t              n_points)
      {
        for (const PointField &field : fields)
          {
            const unsigned int nc = field.n_components;
            if (nc == 6)
              {
                // deal.II's unrolled order xx, yy, zz, xy, xz, yz into the
                // row-major full tensor.
                static const unsigned int full_to_unrolled[9] = {
                  0, 3, 4, 3, 1, 5, 4, 5, 2};
                write_data_array<double>(
                  out,
                  "Float64",
                  field.name,
                  9,
                  n_points,
                  [&](std::size_t i, double *t) {
                    for (unsigned int c = 0; c < 9; ++c)
                      t[c] = field.values[6 * i + full_to_unrolled[c]];
                  });
              }
            else
              write_data_array<double>(out,
                                       "Float64",
                                       field.name,
                                       nc,
                                       n_points,
                                       [&](std::size_t i, double *t) {
                                         for (unsigned int c = 0; c < nc; ++c)
                                           t[c] = field.values[nc * i + c];
                                       });
          }
      }
    } // namespace



    void
    write_point_cloud_vtu(const std::string                        &filename,
                          const std::vector<std::array<double, 3>> &points,
                          const std::vector<PointField>            &fields)
    {
      const std::size_t n_points = points.size();
      check_fields(fields, n_points);

      write_atomically(filename, [&](std::ostream &out) {
        open_vtk_file(out, "UnstructuredGrid");
        out << "  <UnstructuredGrid>\n"
            << "    <Piece NumberOfPoints=\"" << n_points
            << "\" NumberOfCells=\"" << n_points << "\">\n";

        out << "      <Points>\n";
        write_data_array<double>(
          out, "Float64", "Points", 3, n_points, [&](std::size_t i, double *p) {
            for (unsigned int d = 0; d < 3; ++d)
              p[d] = points[i][d];
          });
        out << "      </Points>\n";

        out << "      <Cells>\n";
        write_data_array<std::int64_t>(out,
                                       "Int64",
                                       "connectivity",
                                       1,
                                       n_points,
                                       [](std::size_t i, std::int64_t *c) {
                                         *c = i;
                                       });
        write_data_array<std::int64_t>(out,
                                       "Int64",
                                       "offsets",
                                       1,
                                       n_points,
                                       [](std::size_t i, std::int64_t *c) {
                                         *c = i + 1;
                                       });
        const std::uint8_t vtk_vertex = 1;
        write_data_array<std::uint8_t>(out,
                                       "UInt8",
                                       "types",
                                       1,
                                       n_points,
                                       [&](std::size_t, std::uint8_t *c) {
                                         *c = vtk_vertex;
                                       });
        out << "      </Cells>\n";

        out << "      <PointData>\n";
        write_fields(out, fields, n_points);
        out << "      </PointData>\n";

        out << "    </Piece>\n"
            << "  </UnstructuredGrid>\n"
            << "</VTKFile>\n";
      });
    }



    void
    write_polygons_vtu(const std::string                            &filename,
                       const std::vector<std::array<double, 3>>     &points,
                       const std::vector<std::vector<unsigned int>> &cells,
                       const std::vector<PointField> &cell_fields)
    {
      std::vector<CellType> types;
      for (const auto &cell : cells)
        types.push_back(cell.size() == 2 ? CellType::line : CellType::polygon);
      write_cells_vtu(filename, points, cells, types, {}, cell_fields);
    }



    void
    write_cells_vtu(const std::string                            &filename,
                    const std::vector<std::array<double, 3>>     &points,
                    const std::vector<std::vector<unsigned int>> &cells,
                    const std::vector<CellType>                  &types,
                    const std::vector<PointField>                &point_fields,
                    const std::vector<PointField>                &cell_fields)
    {
      const std::size_t n_cells = cells.size();
      check_fields(point_fields, points.size());
      check_fields(cell_fields, n_cells);
      if (types.size() != n_cells)
        throw std::invalid_argument(
          "write_cells_vtu: the number of cell types differs from the "
          "number of cells.");
      std::vector<std::int64_t> offsets(n_cells);
      std::size_t               n_entries = 0;
      for (std::size_t c = 0; c < n_cells; ++c)
        {
          const std::size_t n    = cells[c].size();
          const bool        fits = types[c] == CellType::vertex       ? n == 1
                                   : types[c] == CellType::line       ? n == 2
                                   : types[c] == CellType::quad       ? n == 4
                                   : types[c] == CellType::hexahedron ? n == 8
                                                                      : n >= 3;
          if (!fits)
            throw std::invalid_argument(
              "write_cells_vtu: a cell has " + std::to_string(n) +
              " vertices, which its type does not have.");
          for (const unsigned int v : cells[c])
            if (v >= points.size())
              throw std::invalid_argument(
                "write_cells_vtu: a cell refers to a missing point.");
          n_entries += n;
          offsets[c] = n_entries;
        }
      write_atomically(filename, [&](std::ostream &out) {
        open_vtk_file(out, "UnstructuredGrid");
        out << "  <UnstructuredGrid>\n"
            << "    <Piece NumberOfPoints=\"" << points.size()
            << "\" NumberOfCells=\"" << n_cells << "\">\n";
        out << "      <Points>\n";
        write_data_array<double>(out,
                                 "Float64",
                                 "Points",
                                 3,
                                 points.size(),
                                 [&](std::size_t i, double *p) {
                                   for (unsigned int d = 0; d < 3; ++d)
                                     p[d] = points[i][d];
                                 });
        out << "      </Points>\n";
        out << "      <Cells>\n";
        std::vector<std::int64_t> connectivity;
        connectivity.reserve(n_entries);
        for (const auto &cell : cells)
          connectivity.insert(connectivity.end(), cell.begin(), cell.end());
        write_data_array<std::int64_t>(out,
                                       "Int64",
                                       "connectivity",
                                       1,
                                       n_entries,
                                       [&](std::size_t i, std::int64_t *c) {
                                         *c = connectivity[i];
                                       });
        write_data_array<std::int64_t>(out,
                                       "Int64",
                                       "offsets",
                                       1,
                                       n_cells,
                                       [&](std::size_t i, std::int64_t *c) {
                                         *c = offsets[i];
                                       });
        write_data_array<std::uint8_t>(out,
                                       "UInt8",
                                       "types",
                                       1,
                                       n_cells,
                                       [&](std::size_t i, std::uint8_t *c) {
                                         *c =
                                           static_cast<std::uint8_t>(types[i]);
                                       });
        out << "      </Cells>\n";
        if (!point_fields.empty())
          {
            out << "      <PointData>\n";
            write_fields(out, point_fields, points.size());
            out << "      </PointData>\n";
          }
        out << "      <CellData>\n";
        write_fields(out, cell_fields, n_cells);
        out << "      </CellData>\n";
        out << "    </Piece>\n"
            << "  </UnstructuredGrid>\n"
            << "</VTKFile>\n";
      });
    }



    void
    write_pvtu_record(const std::string              &filename,
                      const std::vector<std::string> &pieces,
                      const std::vector<PointField>  &point_fields,
                      const std::vector<PointField>  &cell_fields)
    {
      check_fields(point_fields, 0);
      check_fields(cell_fields, 0);
      const auto declare = [](std::ostream                  &out,
                              const std::vector<PointField> &fields) {
        for (const PointField &field : fields)
          {
            // write_fields() writes a symmetric tensor as the full one.
            const unsigned int nc =
              field.n_components == 6 ? 9 : field.n_components;
            out << "      <PDataArray type=\"Float64\" Name=\""
                << xml_escape(field.name) << "\"";
            if (nc != 1)
              out << " NumberOfComponents=\"" << nc << "\"";
            out << "/>\n";
          }
      };
      write_atomically(filename, [&](std::ostream &out) {
        open_vtk_file(out, "PUnstructuredGrid");
        out << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
            << "    <PPoints>\n"
            << "      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n"
            << "    </PPoints>\n"
            << "    <PPointData>\n";
        declare(out, point_fields);
        out << "    </PPointData>\n"
            << "    <PCellData>\n";
        declare(out, cell_fields);
        out << "    </PCellData>\n";
        for (const std::string &piece : pieces)
          out << "    <Piece Source=\"" << xml_escape(piece) << "\"/>\n";
        out << "  </PUnstructuredGrid>\n"
            << "</VTKFile>\n";
      });
    }



    void
    PVDRecord::add(const double       time,
                   const std::string &relative_filename,
                   const unsigned int part)
    {
      if (!std::isfinite(time))
        throw std::invalid_argument("PVDRecord::add: the time of <" +
                                    relative_filename + "> is not finite.");
      data_sets.push_back(DataSet{time, part, relative_filename});
    }



    void
    PVDRecord::write(const std::string &pvd_filename) const
    {
      write_atomically(pvd_filename, [&](std::ostream &out) {
        out << "<?xml version=\"1.0\"?>\n"
            << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\""
            << host_byte_order() << "\">\n"
            << "  <Collection>\n";
        for (const DataSet &data_set : data_sets)
          out << "    <DataSet timestep=\"" << round_trip_string(data_set.time)
              << "\" group=\"\" part=\"" << data_set.part << "\" file=\""
              << xml_escape(data_set.filename) << "\"/>\n";
        out << "  </Collection>\n"
            << "</VTKFile>\n";
      });
    }



    std::size_t
    PVDRecord::n_data_sets() const
    {
      return data_sets.size();
    }



    void
    PVDRecord::checkpoint(Checkpoint::Archive &archive)
    {
      archive.section("pvd record");
      std::uint64_t n = data_sets.size();
      archive(n);
      if (archive.loading())
        data_sets.resize(n);
      for (DataSet &d : data_sets)
        archive(d.time, d.part, d.filename);
    }
  } // namespace Output
} // namespace Spall
