#ifndef spall_efg_lattice_particles_h
#define spall_efg_lattice_particles_h

#include <spall/efg/particle_cloud.h>

#include <array>

namespace Spall
{
  namespace EFG
  {
    /**
     * Particles on a regular lattice filling the box [lower, upper]: n[d]
     * cells along axis d, one particle at each cell centre. Face quadrature
     * uses @p face_quadrature_points Gauss points per face direction (1 or
     * 2). Boundary ids follow deal.II's colorize convention: 2d on the lower
     * face of axis d, 2d+1 on the upper face.
     *
     * The cell volumes add up to the box volume to round-off.
     */
    template <int dim>
    ParticleCloud<dim>
    particles_in_box(const dealii::Point<dim>            &lower,
                     const dealii::Point<dim>            &upper,
                     const std::array<unsigned int, dim> &n_cells,
                     const unsigned int face_quadrature_points);

    /**
     * Particles at the lattice points of spacing @p spacing, counted from
     * @p base_center, that lie in the closed cylinder of @p radius about
     * the axis @p axis (0, 1, 2) from the base to @p length along it: one
     * cubic cell of edge @p spacing centred on each, as a lattice code
     * (LAMMPS's `lattice sc` with `region cylinder`) places its particles.
     * The surface is a staircase; the cells reach half a spacing beyond
     * the base and the top. Boundary ids: 0 lateral, 1 base, 2 top.
     */
    ParticleCloud<3>
    particles_in_cylinder_lattice(const dealii::Point<3> &base_center,
                                  const unsigned int      axis,
                                  const double            radius,
                                  const double            length,
                                  const double            spacing,
                                  const unsigned int face_quadrature_points);

    /**
     * Number of cells along each axis of the box so that the cell size is as
     * close as possible to @p spacing (at least one cell per axis).
     */
    template <int dim>
    std::array<unsigned int, dim>
    lattice_subdivisions(const dealii::Point<dim> &lower,
                         const dealii::Point<dim> &upper,
                         const double              spacing);
  } // namespace EFG
} // namespace Spall

#endif
