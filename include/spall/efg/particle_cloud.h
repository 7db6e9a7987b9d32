#ifndef spall_efg_particle_cloud_h
#define spall_efg_particle_cloud_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>

#include <limits>
#include <string>
#include <vector>

namespace Spall
{
  namespace EFG
  {
    /** Boundary id of a particle-cell face that lies inside the body. */
    constexpr unsigned int interior_face =
      std::numeric_limits<unsigned int>::max();

    /**
     * The reference configuration of a set of particles as a generator
     * (lattice, mesh elements) produces it: each particle is the centroid of
     * a cell, and the cell's boundary is given by quadrature points with
     * area-weighted outward normals. Stabilised conforming nodal integration
     * (SCNI) smooths the shape function gradients over these cells, and the
     * boundary faces carry boundary conditions.
     *
     * Invariants: the cells tile the body without overlap; a face shared by
     * two cells appears in both with the same points and opposite normals
     * (so the discrete divergence theorem holds exactly and SCNI passes the
     * patch test); for each cell, sum_q x_q (x) n_q w_q = V_cell I for the
     * in-plane coordinates.
     *
     * In 2D the coordinates are (x, y) in plane strain and (r, z) in the
     * axisymmetric case; cell_area is then the area in that plane.
     */
    template <int dim>
    struct ParticleCloud
    {
      /** Reference positions: the cell centroids. Units: m. */
      std::vector<dealii::Point<dim>> position;
      /**
       * Measure of each cell in the model's own coordinates: volume in 3D,
       * area in 2D (plane strain: per unit thickness; axisymmetric: in the
       * meridian plane). Units: m^3 or m^2.
       */
      std::vector<double> cell_measure;
      /** Characteristic particle spacing (cell size). Units: m. */
      std::vector<double> spacing;
      /** Material id of each particle (from the mesh; 0 for lattices). */
      std::vector<unsigned int> material_id;

      /** CSR offsets into the face arrays: particle I owns entries
       * [face_start[I], face_start[I+1]). Size n_particles()+1. */
      std::vector<unsigned int> face_start = {0};
      /** Quadrature points on the cell boundaries. Units: m. */
      std::vector<dealii::Point<dim>> face_point;
      /** Outward unit normal times quadrature weight (area or length of
       * the face share). Units: m^2 (3D) or m (2D). */
      std::vector<dealii::Tensor<1, dim>> face_weighted_normal;
      /** Boundary id of each face point, or interior_face. */
      std::vector<unsigned int> face_boundary_id;

      /** Human-readable description of where the particles came from. */
      std::string description;

      unsigned int
      n_particles() const
      {
        return position.size();
      }

      /** Append one particle; its faces are added with add_face_point(). */
      void
      add_particle(const dealii::Point<dim> &x,
                   const double              measure,
                   const double              h,
                   const unsigned int        material = 0)
      {
        position.push_back(x);
        cell_measure.push_back(measure);
        spacing.push_back(h);
        material_id.push_back(material);
        face_start.push_back(face_start.back());
      }

      /** Add a face quadrature point to the particle added last. */
      void
      add_face_point(const dealii::Point<dim>     &x,
                     const dealii::Tensor<1, dim> &weighted_normal,
                     const unsigned int            boundary_id)
      {
        face_point.push_back(x);
        face_weighted_normal.push_back(weighted_normal);
        face_boundary_id.push_back(boundary_id);
        ++face_start.back();
      }
    };

    /** A boundary face of a particle cell: its quadrature points grouped. */
    template <int dim>
    struct BoundaryFace
    {
      /** The particle whose cell the face bounds. */
      unsigned int particle;
      /** Boundary id of the face. */
      unsigned int boundary_id;
      /** Its face points [first_point, end_point) in the cloud's arrays. */
      unsigned int first_point, end_point;
      /** Area-weighted centre of the face. Units: m. */
      dealii::Point<dim> centre;
      /** Outward unit normal (the mean over the face). */
      dealii::Tensor<1, dim> normal;
    };

    /**
     * The boundary faces of all cells: consecutive face points of a cell
     * with the same boundary id and (nearly, within about 25 degrees)
     * parallel normals form one face, as the generators write them.
     */
    template <int dim>
    std::vector<BoundaryFace<dim>>
    boundary_faces(const ParticleCloud<dim> &cloud)
    {
      std::vector<BoundaryFace<dim>> faces;
      for (unsigned int i = 0; i < cloud.n_particles(); ++i)
        for (unsigned int q = cloud.face_start[i]; q < cloud.face_start[i + 1];)
          {
            const unsigned int id = cloud.face_boundary_id[q];
            const auto         n0 = cloud.face_weighted_normal[q] /
                            cloud.face_weighted_normal[q].norm();
            unsigned int e = q + 1;
            while (e < cloud.face_start[i + 1] &&
                   cloud.face_boundary_id[e] == id &&
                   cloud.face_weighted_normal[e] * n0 >
                     0.9 * cloud.face_weighted_normal[e].norm())
              ++e;
            if (id != interior_face)
              {
                BoundaryFace<dim> face{i, id, q, e, {}, {}};
                double            w = 0;
                for (unsigned int k = q; k < e; ++k)
                  {
                    const double wk = cloud.face_weighted_normal[k].norm();
                    face.centre += wk * cloud.face_point[k];
                    face.normal += cloud.face_weighted_normal[k];
                    w += wk;
                  }
                face.centre /= w;
                face.normal /= face.normal.norm();
                faces.push_back(face);
              }
            q = e;
          }
      return faces;
    }

    /**
     * Whether the reference point @p x lies in one of the cells of
     * @p cloud (on its boundary counts as in), by the planes through each
     * cell's face points: x is in a cell if it lies behind all of them, to
     * 1 % of the cell's spacing. Exact for the convex cells of lattices and
     * linear meshes with planar faces; curved faces count by their
     * quadrature points. Needs the face arrays (before
     * Subdomain::release_cell_faces()). A linear scan over the cells: meant
     * for a few points, such as the probes.
     */
    template <int dim>
    bool
    in_some_cell(const ParticleCloud<dim> &cloud, const dealii::Point<dim> &x)
    {
      for (unsigned int i = 0; i < cloud.n_particles(); ++i)
        {
          const double tolerance = 1e-2 * cloud.spacing[i];
          bool         inside = cloud.face_start[i + 1] > cloud.face_start[i];
          for (unsigned int q = cloud.face_start[i];
               inside && q < cloud.face_start[i + 1];
               ++q)
            {
              const auto  &n = cloud.face_weighted_normal[q];
              const double w = n.norm();
              inside = w == 0 || (x - cloud.face_point[q]) * n <= tolerance * w;
            }
          if (inside)
            return true;
        }
      return false;
    }
  } // namespace EFG
} // namespace Spall

#endif
