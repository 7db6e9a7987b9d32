#ifndef spall_fe_subdomain_h
#define spall_fe_subdomain_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/base/idealization.h>
#include <spall/fe/parameters.h>
#include <spall/material/library.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
}

namespace Spall
{
  namespace Checkpoint
  {
    class Archive;
  }

  namespace FE
  {
    /**
     * The finite-element far field (doc/design.md §4): vector Q1 elements on a
     * parallel::distributed::Triangulation, full 2^dim-point Gauss
     * integration or one point with hourglass control (FE/Integration,
     * doc/theory.md §18), row-sum lumped mass, and the internal force of the
     * total Lagrangian formulation, f_i = -int P : grad N_i dV, evaluated
     * matrix-free (FEEvaluation) with the material state stored per
     * quadrature point and updated through the same Material::Interface as
     * the particles.
     *
     * The subdomain talks to the time loop in terms of its locally owned
     * mesh vertices ("nodes"), each with dim degrees of freedom: node k
     * holds the dofs dim k ... dim k + dim - 1 of the locally owned range,
     * so a std::vector<Tensor<1, dim>> of nodal values is the owned part of
     * the distributed vector, byte for byte. The heavy deal.II classes stay
     * behind a pointer to an implementation, so this header is cheap.
     */
    template <int dim>
    class Subdomain
    {
    public:
      using Vector = std::vector<dealii::Tensor<1, dim>>;

      /**
       * Energy weight alpha of the bridging-domain method, evaluated at the
       * centre of each cell and constant on it: 1 where the FE side alone
       * carries the energy. An empty function means 1 everywhere.
       */
      using WeightFunction = std::function<double(const dealii::Point<dim> &)>;

      /**
       * The far field of @p materials (one model converts to a library of
       * one; which cell has which is decided in setup(), from its material
       * id and set_zone()) on the ranks of @p communicator; its cell loop
       * in @p force_blocks fixed blocks on the threads (EFG/Force blocks:
       * the forces depend on it, not on the threads), integrated as
       * @p parameters say.
       */
      Subdomain(const Idealization       idealization,
                const Material::Library &materials,
                const MPI_Comm           communicator,
                const unsigned int       force_blocks = 1,
                const Parameters        &parameters   = Parameters());
      ~Subdomain();

      /**
       * Call before setup() when the materials have zone or far-field
       * regions: @p in_zone says whether a cell's centre lies in the
       * coupling zone.
       */
      void set_zone(std::function<bool(const dealii::Point<dim> &)> in_zone);

      /**
       * Subcycling (Time/Subcycling, doc/theory.md "Subcycling"): call
       * before setup(). A cell's level k is the largest with 2^k times the
       * smallest cell's stable-step estimate (its size over its wave speed)
       * below its own, at most @p max_level; a cell with energy weight
       * below 1 (the overlap band) or for whose centre and diameter
       * @p on_global_step is true is on level 0. A node takes the level of the
       * finest cell around it and advances every 2^level global steps; the
       * cells are batched by the finest level of their nodes and evaluated that
       * often. If the rest of the model (the particles) has a largest
       * eigenvalue of M^-1 K, @p reference_eigenvalue (1/s^2), 4^j times the
       * far field's, the global step is the particles' and every level not on
       * the global step is raised by j.
       */
      void set_subcycling(const unsigned int          max_level,
                          std::function<bool(const dealii::Point<dim> &,
                                             double)> on_global_step       = {},
                          const double                reference_eigenvalue = 0);

      /**
       * The subcycling level of each owned node (empty without
       * subcycling), after setup().
       */
      const std::vector<unsigned char> &node_levels() const;

      /** The largest level of any node over all ranks (0 without
       * subcycling). */
      unsigned int top_level() const;

      /** The number of cells on each level, over all ranks (each cell
       * counted at the level its batch is evaluated on). Collective. */
      std::vector<std::size_t> cells_per_level() const;

      /** The materials of the cells. */
      const Material::Library &materials() const;

      /** The number of cells of each material, over all ranks. Collective. */
      std::vector<unsigned int> material_counts() const;

      /**
       * Distribute the serial, unrefined @p mesh over the ranks, number the
       * degrees of freedom, build the matrix-free operator, the lumped
       * masses (weighted by @p weight) and the virgin material state.
       * Throws InputError for meshes the far field cannot use.
       */
      void setup(const dealii::Triangulation<dim, dim> &mesh,
                 const WeightFunction                  &weight = {});

      /** Locally owned nodes. */
      unsigned int n_nodes() const;
      /** Nodes over all ranks. */
      std::size_t n_global_nodes() const;
      /** Active cells over all ranks. */
      std::size_t n_global_cells() const;
      /** Locally owned cells. */
      unsigned int n_locally_owned_cells() const;

      /** Reference position of each owned node. Units: m. */
      const std::vector<dealii::Point<dim>> &node_positions() const;

      /** Lumped (weighted) mass of each owned node. Units: kg. */
      const std::vector<double> &mass() const;

      /**
       * Shortest edge of the cells around each owned node (for the start
       * vector of the eigenvalue estimate). Units: m.
       */
      const std::vector<double> &node_spacing() const;

      /**
       * Internal force (applied-force sign) at the owned nodes for the
       * owned nodal displacements @p u, after a material update over @p dt.
       * With @p probe the material state is left unchanged. With
       * subcycling, only the cells evaluated on levels up to @p level
       * (each over 2^its level times @p dt) and only the forces of the
       * nodes on those levels (the others keep what @p force holds).
       * Collective.
       */
      void compute_forces(const dealii::Tensor<1, dim> *u,
                          const double                  dt,
                          dealii::Tensor<1, dim>       *force,
                          const bool                    probe = false,
                          const unsigned int            level = 255);

      /**
       * Largest current material wave speed (over all ranks). Units: m/s.
       * If @p where is given, the centre of this rank's cell with the
       * largest one goes there.
       */
      double max_wave_speed(dealii::Point<dim> *where = nullptr) const;

      /**
       * Largest Material::Interface::strength_ratio() of @p material at
       * the deformation of the quadrature points of the cells with energy
       * weight 1 (not the overlap band), over all ranks (NaN where
       * @p material has no threshold); and into @p where the centre of the
       * cell where it is (on every rank). Collective.
       */
      double max_strength_ratio(const Material::Interface &material,
                                dealii::Point<dim>        &where) const;

      /**
       * Hourglass energy of reduced integration over all ranks, weighted
       * like the internal energy: the stored elastic energy of the
       * stiffness form at the displacement of the last compute_forces(),
       * or the energy the viscous form has dissipated; 0 with full
       * integration. Units: J (J/m in plane strain). Collective.
       */
      double hourglass_energy() const;

      /** Physical volume of the mesh (2 pi r dA axisymmetric), all ranks. */
      double total_volume() const;

      /**
       * Integral over the locally owned cells of state variable @p slot[k]
       * of the points of material k (none where it is -1;
       * Material::Library::slots()), with the quadrature weights times the
       * energy weight and 2 pi r, as in the internal force, summed over
       * all ranks. Collective.
       */
      double integrate_state(const std::vector<int> &slot) const;

      /**
       * Set state variable @p component of every quadrature point of
       * material @p material to @p value at its reference position (a
       * random field of a material parameter,
       * Material::Interface::vary_per_point()). After setup().
       */
      void set_state_variable(
        const unsigned int                                       material,
        const unsigned int                                       component,
        const std::function<double(const dealii::Point<dim> &)> &value);

      /**
       * The quadrature points' F, P and material state into or from
       * @p archive (Checkpoint::Archive), after setup(); refuses another
       * mesh, partition or quadrature.
       */
      void checkpoint(Checkpoint::Archive &archive);

      /** Boundary ids that occur on the mesh (all ranks). */
      std::set<unsigned int> boundary_ids() const;

      /**
       * Owned nodes on faces with boundary id @p id, each with the unit
       * outward normal of one such face (for symmetry planes).
       */
      std::vector<std::pair<unsigned int, dealii::Tensor<1, dim>>>
      boundary_nodes(const unsigned int id) const;

      /**
       * Consistent nodal force of a unit pressure (1 Pa, pushing inwards) on
       * the faces with the ids @p ids, at the owned nodes where it is not
       * zero. Units: N/Pa.
       */
      std::vector<std::pair<unsigned int, dealii::Tensor<1, dim>>>
      unit_pressure_load(const std::vector<unsigned int> &ids) const;

      /**
       * For each point of @p x inside the locally owned mesh: the owned
       * nodes and values of the Q1 shape functions there, and the cell
       * (index into cell_stress()). Points outside give an empty row and
       * cell -1. Serial runs only (ghost nodes have no owned index).
       */
      struct PointRows
      {
        std::vector<std::vector<std::pair<unsigned int, double>>> row;
        std::vector<int>                                          cell;
      };
      PointRows shape_values_at(const std::vector<dealii::Point<dim>> &x) const;

      /**
       * Mean Cauchy stress of each locally owned cell over its quadrature
       * points (in the order of shape_values_at()'s cell index). Units: Pa.
       */
      std::vector<Material::Tensor2> cell_stress() const;

      /** Mean Cauchy stress of the owned cell with index @p cell. */
      Material::Tensor2 cell_stress(const int cell) const;

      /**
       * Write the owned cells with displacement and velocity (nodal) and
       * stress, pressure and the material state (cell means) as
       * <directory>/<name>-<number>.<rank>.vtu plus a .pvtu record on rank
       * 0. Returns the .pvtu file name (relative to @p directory).
       */
      std::string write_vtu(const std::string            &directory,
                            const std::string            &name,
                            const unsigned int            number,
                            const dealii::Tensor<1, dim> *u,
                            const dealii::Tensor<1, dim> *v) const;

      /** Bytes held per quadrature point by the state arrays. */
      double bytes_per_quadrature_point() const;

      /**
       * Bytes held per cell by the quadrature-point state and, with
       * reduced integration, the cell's gradients and hourglass vectors.
       */
      double bytes_per_cell() const;

    private:
      struct Implementation;
      std::unique_ptr<Implementation> impl;
    };
  } // namespace FE
} // namespace Spall

#endif
