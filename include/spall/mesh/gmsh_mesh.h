#ifndef spall_mesh_gmsh_mesh_h
#define spall_mesh_gmsh_mesh_h

#include <deal.II/base/point.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace Spall
{
  /**
   * Meshes read by gmsh, and what is made of them: the cells of a mesh as
   * plain arrays (GmshMesh), from which the EFG particles
   * (EFG::particles_from_mesh()) and the deal.II triangulation of the finite
   * element far field (Mesh::create_triangulation()) are built. All use of
   * the gmsh API is in source/mesh/gmsh_mesh.cc.
   */
  namespace Mesh
  {
    /**
     * A linear cell type of gmsh, with its vertices in gmsh's numbering.
     */
    struct GmshCellType
    {
      /** gmsh's element type: 2 triangle, 3 quadrilateral, 4 tetrahedron,
       * 5 hexahedron, 6 prism, 7 pyramid. */
      int gmsh_type;
      /** "hexahedron", and its plural "hexahedra". */
      const char  *name;
      const char  *plural;
      int          dim;
      unsigned int n_vertices;
      /**
       * The faces (edges in 2D) as local vertex indices, ordered so that
       * the normal of a face points out of a positively oriented cell: for
       * a face a, b, c[, d] the normal (b - a) x (c - a) (triangle) or
       * (b - a) x (d - a) (quadrilateral); for an edge a, b the normal to
       * the right of b - a, (e_y, -e_x).
       */
      std::vector<std::vector<unsigned int>> faces;
    };

    /**
     * The description of gmsh element type @p gmsh_type, one of the six
     * linear types of GmshCellType.
     *
     * @throws std::runtime_error for any other type.
     */
    const GmshCellType &gmsh_cell_type(int gmsh_type);

    /**
     * Numbers to set on a .geo before it is parsed: name -> value, each
     * set as the ONELAB number "Parameters/<name>", which the file declares
     * with
     *   DefineConstant[ T = {0.178, Name "Parameters/T"} ];
     * (units: those of the file; Spall's meshes are in m).
     */
    using GeoParameters = std::map<std::string, double>;

    /**
     * The cells of dimension dim of a gmsh mesh, and the boundary ids of
     * its (dim-1) elements, as read_gmsh_mesh() returns them.
     *
     * Invariants (read_gmsh_mesh() checks them): cells are linear cells of
     * GmshCellType with dimension dim, their vertices in gmsh's order and
     * positively oriented (the Jacobian determinant positive at the corners
     * and Gauss points, by more than 1e-10 diam^dim relative to the
     * reference cell); in 2D all nodes of the cells lie in one plane
     * z = const, with the cells counter-clockwise seen from +z.
     */
    struct GmshMesh
    {
      /** 2 or 3. */
      unsigned int dim = 0;

      /** The file (or what else) the mesh came from, for messages. */
      std::string source;

      /** The element size a .geo was meshed with (read_gmsh_mesh()'s
       * mesh_size); 0 for the file's own sizes and for a .msh. Units: m. */
      double mesh_size = 0;

      /** The ONELAB numbers a .geo was meshed with besides mesh_size
       * (read_gmsh_mesh()'s parameters); empty for a .msh. */
      GeoParameters parameters;

      /** All nodes of the gmsh model, also those no cell uses. Units: m. */
      std::vector<dealii::Point<3>> nodes;

      /** Per cell: gmsh element type (GmshCellType::gmsh_type). */
      std::vector<int> cell_type;

      /**
       * Vertices of cell c: cell_nodes[cell_node_start[c]] up to
       * cell_nodes[cell_node_start[c + 1]], indices into nodes, in gmsh's
       * order. cell_node_start has n_cells() + 1 entries.
       */
      std::vector<unsigned int> cell_node_start;
      std::vector<unsigned int> cell_nodes;

      /** Per cell: gmsh's element tag, by which messages name the cell. */
      std::vector<std::size_t> cell_tag;

      /**
       * Per cell: the tag of its physical group of dimension dim (physical
       * volume in 3D, surface in 2D); the smallest one if several, 0 if
       * none. When the model has physical groups of dimension dim, cells in
       * none are left out, as gmsh does when it saves a mesh.
       */
      std::vector<unsigned int> material_id;

      /**
       * The (dim-1) elements that lie in physical groups (curves in 2D,
       * surfaces in 3D), each once: face f has the vertices
       * face_nodes[face_node_start[f]] up to face_nodes[face_node_start[f +
       * 1]] (its corner nodes, in gmsh's order; 2, 3 or 4) and the boundary
       * id boundary_id[f], the tag of its physical group (the smallest if
       * several). Such an element may also lie inside the body (an internal
       * physical surface); the readers of GmshMesh use only those on its
       * boundary. Boundary faces that are no such element get id 0.
       */
      std::vector<unsigned int> face_node_start;
      std::vector<unsigned int> face_nodes;
      std::vector<unsigned int> boundary_id;

      /** Names of the physical groups of dimension dim that have one, by
       * material id. */
      std::map<unsigned int, std::string> material_names;

      /** Names of the physical groups of dimension dim-1 that have one, by
       * boundary id. */
      std::map<unsigned int, std::string> boundary_names;

      unsigned int
      n_cells() const
      {
        return cell_type.size();
      }

      unsigned int
      n_faces() const
      {
        return boundary_id.size();
      }

      /** The mean of the vertices of cell @p c. Units: m. */
      dealii::Point<3> vertex_mean(unsigned int c) const;

      /**
       * Volume (area in 2D) of cell @p c with its (bi-, tri-)linear shape,
       * integrated exactly, relative to its first vertex: the round-off is
       * O(1e-16) relative wherever the cell lies. Units: m^dim.
       */
      double cell_measure(unsigned int c) const;

      /**
       * How messages name cell @p c: "element 12 (tetrahedron, centroid
       * (0.25, 0.25, 0.25))", with its gmsh tag and the mean of its
       * vertices (dim coordinates).
       */
      std::string cell_description(unsigned int c) const;
    };

    /**
     * The cells of dimension dim of a mesh: a .msh file (format 2 or 4)
     * read by gmsh, or a .geo file (extension .geo or .geo_unrolled) meshed
     * through the gmsh API in dimension dim (unless the file meshes itself
     * with "Mesh dim;"). Linear elements: triangles and quadrilaterals in
     * 2D, tetrahedra, hexahedra, prisms and pyramids in 3D. In 2D the mesh
     * must lie in a plane z = const; a mesh with elements of a dimension
     * above dim is refused.
     *
     * @param mesh_size For .geo input only: element size to mesh with.
     * Units: m. If > 0, the ONELAB parameter "Parameters/h" is set to this
     * value before the file is parsed, so that a .geo which declares
     *   DefineConstant[ h = {0.05, Name "Parameters/h"} ];
     * uses it (and may size local refinement or cell counts from h), and
     * the gmsh option Mesh.MeshSizeMax is set to it, which caps the element
     * size of any .geo. Sizes the file prescribes below the cap are kept.
     * If <= 0, the file's own sizes are used. Ignored for .msh input.
     *
     * @param parameters For .geo input only: each name -> value is set as
     * the ONELAB number "Parameters/<name>" before the file is parsed. The
     * file must declare every one of them (DefineConstant[ ... Name
     * "Parameters/<name>" ]); "h" may not be among them when @p mesh_size
     * > 0, which sets it.
     *
     * Elements of an entity that are all negatively oriented (a 2D surface
     * meshed clockwise, a mirrored mesh) are reordered to positive
     * orientation; an element whose orientation differs from the rest of
     * its entity is inverted.
     *
     * @throws std::runtime_error naming the file for: a missing or
     * unreadable file; @p parameters given for a .msh, a parameter the .geo
     * does not declare (the message lists those it does), or "h" together
     * with a mesh size; a file gmsh cannot read; no elements of dimension
     * dim; elements of a higher dimension; an unsupported element type
     * (named); an inverted or degenerate element, i.e. a Jacobian
     * determinant of the wrong sign or with |det J| <= 1e-10 diam^dim
     * (diam: largest node distance) at a corner or Gauss point (named by
     * its gmsh tag and centroid); a 2D mesh off a plane z = const.
     *
     * gmsh is initialised on first use (silent: General.Terminal = 0) and
     * its model cleared after each call; gmsh options this function sets
     * are restored. Calls are serialised by a mutex (gmsh is not thread
     * safe), and the function may be called any number of times, also
     * after someone else called gmsh::finalize(). Floating-point traps are
     * off while gmsh runs (its mesher makes NaNs on purpose).
     *
     * A gmsh 4.8.4 bug to know of: once gmsh::finalize() has been called
     * (deal.II's GridIn::read_msh(filename) does so), gmsh aborts the
     * process when it meshes pyramids again that it had meshed before,
     * i.e. a .geo with hexahedron-tetrahedron transitions. Reading a .msh
     * with pyramids is not affected; GridIn::read_msh(std::istream &) does
     * not finalise gmsh.
     */
    template <int dim>
    GmshMesh read_gmsh_mesh(const std::string   &filename,
                            double               mesh_size  = 0,
                            const GeoParameters &parameters = {});

    /**
     * The names of the ONELAB numbers "Parameters/<name>" that the .geo
     * file @p filename declares (DefineConstant with Name
     * "Parameters/<name>"), without the "Parameters/", sorted. The file is
     * parsed, not meshed (unless it says "Mesh dim;" itself), with
     * @p parameters set as read_gmsh_mesh() sets them, so that the checks
     * a file makes of its parameters (Error() in the .geo) run; names
     * among @p parameters that the file does not declare are not returned.
     *
     * @throws std::runtime_error naming the file if it cannot be read, is
     * not a .geo, or gmsh stops on it (the message is gmsh's).
     */
    std::vector<std::string>
    geo_parameter_names(const std::string   &filename,
                        const GeoParameters &parameters = {});

    /**
     * A mesh of a cylinder made through the gmsh API: the base disk is
     * meshed with quadrilaterals (Frontal-Delaunay triangles, Blossom
     * recombination) of size @p spacing, then extruded along the axis in
     * round(length/spacing) layers recombined into hexahedra (prisms over
     * any triangle that recombination leaves).
     *
     * @param base_center Centre of the base disk. Units: m.
     * @param axis Direction of the axis: 0, 1 or 2 (x, y, z).
     * @param radius, length Units: m. The lateral surface is polygonal with
     * vertices on the circle.
     * @param spacing Target element size. Units: m.
     *
     * Physical groups: surface 1 the base (the disk at @p base_center),
     * surface 2 the top; the lateral surface is in none (boundary id 0).
     * Material id 0.
     *
     * @throws std::runtime_error for axis > 2, radius or length <= 0, or
     * spacing outside (0, radius].
     */
    GmshMesh mesh_cylinder(const dealii::Point<3> &base_center,
                           unsigned int            axis,
                           double                  radius,
                           double                  length,
                           double                  spacing);
  } // namespace Mesh
} // namespace Spall

#endif
