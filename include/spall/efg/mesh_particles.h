#ifndef spall_efg_mesh_particles_h
#define spall_efg_mesh_particles_h

#include <deal.II/base/point.h>

#include <spall/efg/particle_cloud.h>
#include <spall/mesh/gmsh_mesh.h>

#include <string>

namespace Spall
{
  namespace EFG
  {
    /** How particles_from_mesh() reads and meshes its input. */
    struct MeshParticleOptions
    {
      /**
       * For .geo input only: element size to mesh with. Units: m. If > 0,
       * the ONELAB parameter "Parameters/h" is set to this value before the
       * file is parsed, so that a .geo which declares
       *   DefineConstant[ h = {0.05, Name "Parameters/h"} ];
       * uses it (and may size local refinement as fractions of h), and the
       * gmsh option Mesh.MeshSizeMax is set to it, which caps the element
       * size of any .geo. Sizes the file prescribes below the cap are kept.
       * If <= 0, the file's own sizes are used. Ignored for .msh input.
       */
      double mesh_size = 0;

      /**
       * For .geo input only: ONELAB numbers "Parameters/<name>" set before
       * the file is parsed (Mesh::read_gmsh_mesh(), which refuses names
       * the file does not declare).
       */
      Mesh::GeoParameters geo_parameters;

      /**
       * Gauss points per face direction on each cell face: 1 or 2. Edges
       * (2D) get 1 or 2 Gauss points, quadrilateral faces 1 or 2x2,
       * triangular faces 1 (centroid) or 3 (degree-2 rule).
       *
       * The SCNI invariant sum_q x_q (x) n_q w_q = V I holds to round-off
       * with 1 point on 2D meshes (straight edges), on tetrahedra, and on
       * cells with planar faces that are parallelepipeds or extrusions of
       * a 2D cell along a vector (the errors of the congruent top and
       * bottom faces cancel, the sides are parallelograms), as in
       * structured boxes and particles_in_cylinder(). Elsewhere (non-planar
       * faces, or planar non-parallelogram faces of other cells) it needs
       * 2: the weighted normal of a bilinear face is linear in the face
       * coordinates, so x (x) n w is at most cubic in each, which 2x2 Gauss
       * integrates exactly. cell_measure is exact with 1 point whenever
       * the faces are planar. The unit tests check these statements.
       */
      unsigned int face_quadrature_points = 1;
    };

    /**
     * One particle per element of a mesh: a .msh file (format 2 or 4) read
     * by gmsh, or a .geo file (extension .geo or .geo_unrolled) meshed
     * through the gmsh API in dimension dim. Linear elements: triangles and
     * quadrilaterals in 2D, tetrahedra, hexahedra, prisms and pyramids in
     * 3D. In 2D the mesh must lie in a plane z = const and its x, y are
     * used (the caller may read them as (r, z)); a mesh with 3D elements is
     * refused.
     *
     * Each particle is the centroid of its element (exact for the bilinear
     * or flat faces of the element), its cell_measure is
     * (1/dim) sum_q (x_q - x_0) . n_q w_q over the face rule chosen in
     * @p options (the element volume whenever that rule is exact), its
     * spacing is cell_measure^(1/dim). The face points of a face shared by
     * two elements are computed once and given to both, with opposite
     * normals, so that interior faces cancel to round-off.
     *
     * Material id: the tag of the element's physical group of dimension
     * dim (the smallest one if several; 0 if none). As gmsh does when it
     * saves a mesh, elements outside every physical group are left out
     * when the model has physical groups of dimension dim. Boundary id of
     * a face on the boundary of the body: the tag of the physical group of
     * the (dim-1) element on it (smallest if several), 0 if none. Faces
     * shared by two elements carry interior_face, even if an internal
     * physical surface lies on them.
     *
     * The mesh is read by Mesh::read_gmsh_mesh(), which also checks it,
     * reorients mirrored entities and serialises the use of gmsh; see
     * there for the errors of reading (missing file, unsupported, inverted
     * or degenerate elements named by gmsh tag and centroid, ...) and for a
     * gmsh 4.8.4 bug with pyramids after gmsh::finalize().
     *
     * @throws std::runtime_error naming the file for the errors of
     * Mesh::read_gmsh_mesh(), and for a face shared by more than two
     * elements, or by two overlapping elements.
     */
    template <int dim>
    ParticleCloud<dim>
    particles_from_mesh(const std::string         &filename,
                        const MeshParticleOptions &options = {});

    /**
     * Particles filling a cylinder, one per element of the hexahedral mesh
     * of Mesh::mesh_cylinder(): the base disk is meshed with quadrilaterals
     * (Frontal-Delaunay triangles, Blossom recombination) of size
     * @p spacing, then extruded along the axis in round(length/spacing)
     * layers recombined into hexahedra. Should recombination leave a
     * triangle, its layer elements are prisms; the description says how
     * many. Otherwise as particles_from_mesh().
     *
     * @param base_center Centre of the base disk. Units: m.
     * @param axis Direction of the axis: 0, 1 or 2 (x, y, z).
     * @param radius, length Units: m. The lateral surface is polygonal with
     * vertices on the circle, so the mesh volume falls short of pi R^2 L by
     * about (spacing / R)^2 / 6 relative (0.26 % at spacing R/8).
     * @param spacing Target element size (Units: m); quadrilaterals made
     * by recombining triangles of that size come out smaller, so there
     * are about 1.5 pi R^2 L / spacing^3 particles.
     * @param face_quadrature_points As MeshParticleOptions. The cells are
     * extruded quadrilaterals (or triangles), so 1 suffices for the
     * invariant and for exact volumes.
     *
     * Boundary ids: 0 on the lateral surface, 1 on the base (the disk at
     * @p base_center), 2 on the top. Material id 0. The description
     * reports the number of particles and the relative difference between
     * the summed cell volumes and pi R^2 L.
     *
     * @throws std::runtime_error for axis > 2, radius or length <= 0,
     * spacing outside (0, radius], or face_quadrature_points not 1 or 2.
     */
    ParticleCloud<3> particles_in_cylinder(const dealii::Point<3> &base_center,
                                           unsigned int            axis,
                                           double                  radius,
                                           double                  length,
                                           double                  spacing,
                                           unsigned int face_quadrature_points);
  } // namespace EFG
} // namespace Spall

#endif
