#ifndef spall_mesh_triangulation_h
#define spall_mesh_triangulation_h

#include <spall/mesh/gmsh_mesh.h>

#include <string>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
}

namespace Spall
{
  namespace Mesh
  {
    /**
     * Fill the empty triangulation @p tria with the cells of @p mesh, for the
     * finite element far field: quadrilaterals in 2D, hexahedra in 3D (the
     * coarse mesh; refine it afterwards if wanted). Works for
     * parallel::distributed::Triangulation too, if every process passes the
     * same mesh.
     *
     * Vertices: the nodes the cells use (in 2D their x, y), renumbered in
     * the order of first use. Cells: in the order of @p mesh, so the
     * coarse cell with index c is mesh cell c (gmsh tag mesh.cell_tag[c]),
     * with gmsh's vertex order mapped to deal.II's lexicographic one
     * (quadrilateral 0 1 2 3 -> 0 1 3 2, hexahedron 0 ... 7 -> 0 1 3 2 4 5
     * 7 6) and then oriented consistently (GridTools::
     * consistently_order_cells()). read_gmsh_mesh() has made every cell
     * positively oriented in gmsh's numbering, which the map keeps, so no
     * cell needs inverting.
     *
     * Material id of a cell: mesh.material_id (its physical volume, or
     * surface in 2D; 0 if none). Boundary id of a boundary face: the tag of
     * the physical group of the (dim-1) element on it (mesh.boundary_id,
     * the smallest tag if several); 0 for a boundary face that is in no
     * physical group, as in EFG::particles_from_mesh(). (gmsh has no
     * physical group 0, so id 0 always means "not tagged", e.g. the face
     * x = 0 of meshes/bar.geo.) Physical groups on faces inside the body
     * are ignored.
     *
     * Checked afterwards: every cell's measure is positive and equal, to
     * 1e-10 relative, to mesh.cell_measure() of its gmsh cell, and the
     * summed measure equals the mesh's (1e-12 relative); each boundary id
     * is on as many faces as the mesh gives it.
     *
     * @throws std::runtime_error naming the mesh's source if @p tria is not
     * empty, @p mesh is not of dimension dim, or a cell is not a
     * quadrilateral (2D) or hexahedron (3D); the message names the first
     * such cell by gmsh tag, type and centroid, and says to make the mesh
     * of quadrilaterals or hexahedra (Recombine, Transfinite in the .geo).
     * Also if deal.II cannot orient the cells consistently, or a check
     * above fails.
     */
    template <int dim>
    void create_triangulation(const GmshMesh                  &mesh,
                              dealii::Triangulation<dim, dim> &tria);

    /**
     * create_triangulation(read_gmsh_mesh<dim>(filename, mesh_size), tria):
     * a .msh file, or a .geo meshed with element size @p mesh_size (Units:
     * m; <= 0 for the file's own size). See read_gmsh_mesh() for the
     * meaning of mesh_size and for the errors of reading.
     */
    template <int dim>
    void create_triangulation(const std::string               &filename,
                              double                           mesh_size,
                              dealii::Triangulation<dim, dim> &tria);

    /**
     * create_triangulation(read_gmsh_mesh<dim>(filename, mesh_size,
     * parameters), tria): as above, with the ONELAB numbers @p parameters
     * set on a .geo (see read_gmsh_mesh()).
     */
    template <int dim>
    void create_triangulation(const std::string               &filename,
                              double                           mesh_size,
                              const GeoParameters             &parameters,
                              dealii::Triangulation<dim, dim> &tria);
  } // namespace Mesh
} // namespace Spall

#endif
