#ifndef spall_efg_subdomain_h
#define spall_efg_subdomain_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/base/idealization.h>
#include <spall/efg/kernel.h>
#include <spall/efg/particle_cloud.h>
#include <spall/material/library.h>

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace Spall
{
  class InputError;

  namespace Checkpoint
  {
    class Archive;
  }

  namespace EFG
  {
    template <int dim>
    class NeighborSearch;
    template <int dim>
    class MLSShapeFunctions;
    class SingularMomentMatrix;

    /** The zero-energy-mode control added to nodal integration. */
    enum class Stabilization
    {
      /** Stabilised conforming nodal integration alone. */
      none,
      /**
       * A pair penalty on the part of the relative displacement of two
       * neighbours that the particle's smoothed gradient does not explain
       * (in the spirit of Ganzenmüller's hourglass control), derived from a
       * potential so that it conserves energy and its energy is exact. It
       * vanishes for linear fields, so the patch test is unaffected.
       */
      pair_penalty
    };

    /** Parameters of subsection "EFG". */
    struct Parameters
    {
      KernelType    kernel                    = KernelType::exponential;
      double        exponential_shape         = 0.4;
      double        dilation                  = 1.6;
      Stabilization stabilization             = Stabilization::none;
      double        stabilization_coefficient = 0.002;
      unsigned int  face_quadrature_points    = 1;
      /** Blocks of the force loop (fixed, for machine-independent sums). */
      unsigned int force_blocks = 2;
      /** Re-base the shape functions on large deformation. */
      bool rebasing = false;
      /** Relative principal Green strain that triggers a re-basing. */
      double rebasing_strain = 0.2;

      static void declare_parameters(dealii::ParameterHandler &prm);
      void        parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * Sparse rows of a shape-function operator: row r has entries
     * [start[r], start[r+1]) with node index node[k] and coefficient.
     */
    template <typename Coefficient>
    struct CSRRows
    {
      std::vector<unsigned int> start = {0};
      std::vector<index_type>   node;
      std::vector<Coefficient>  coefficient;

      unsigned int
      n_rows() const
      {
        return start.size() - 1;
      }
    };

    /**
     * The EFG subdomain (doc/design.md §3): particles with a Lagrangian kernel,
     * MLS shape functions and SCNI gradients precomputed in CSR form, lumped
     * masses, and the internal force of the total Lagrangian formulation,
     * F_I = I + sum_J u_J (x) G_IJ, f_J = -sum_I V_I P_I G_IJ, evaluated on
     * all threads.
     *
     * The degrees of freedom are the nodal parameters u_J of the MLS
     * approximation, not the physical displacement at the particle, which
     * is sum_J N_J(X_I) u_J (physical_displacement()).
     */
    template <int dim>
    class Subdomain
    {
    public:
      using Vector = std::vector<dealii::Tensor<1, dim>>;

      /**
       * Width of the band in which a crack localises, in particle spacings:
       * the characteristic length passed to the material (crack band
       * regularisation) is this times the particle's spacing. Nodal
       * integration makes it 2: the strain of particle I is the jump of the
       * MLS displacement across its cell, (u(X_I + h/2) - u(X_I - h/2))/h in
       * 1D, and the MLS field at the face between two particles is close to
       * the mean of their nodal values, so a jump of the nodal displacement
       * between two rows of particles strains both rows by half of it.
       * Measured: a crack in a bar in tension localises in two rows for
       * every spacing (tests/material/softening_bar.cc,
       * doc/material-viscous-damage.md §6).
       */
      static constexpr double crack_band_width = 2.0;

      /**
       * The particles of @p cloud, of the materials of @p materials (one
       * model converts to a library of one; which particle has which is
       * decided in setup(), from its material id and set_zone()).
       */
      Subdomain(const Parameters        &parameters,
                const Idealization       idealization,
                const Material::Library &materials,
                ParticleCloud<dim>     &&cloud);

      ~Subdomain();

      /**
       * Whether node @p J is seen from the point @p x (both in the
       * reference configuration): false when a crack lies between them
       * (the visibility criterion of the cracking particles method).
       */
      using Visibility =
        std::function<bool(const index_type J, const dealii::Point<dim> &x)>;

      /**
       * Call before setup() to allow the local rebuilds of fracture
       * (rebuild_rows(), release()): the neighbour search and the cells'
       * face points are kept for the whole run (about 300 bytes per
       * particle in 3D), and compute_forces() checks every deformation
       * gradient against the limits (set_deformation_limits()) before the
       * material sees it. Without it, none of this costs anything.
       */
      void enable_fracture();

      /**
       * Call before setup() when the materials have zone or far-field
       * regions: @p in_zone says whether a reference position lies in the
       * coupling zone.
       */
      void set_zone(std::function<bool(const dealii::Point<dim> &)> in_zone);

      /** The materials of the particles. */
      const Material::Library &
      materials() const
      {
        return library;
      }

      /** The material of particle @p i (an index into materials()). */
      unsigned int
      material_of(const unsigned int i) const
      {
        return material_index.empty() ? 0 : material_index[i];
      }

      /** The number of particles of each material. */
      std::vector<unsigned int> material_counts() const;

      /**
       * The deformation a particle may reach before it is flagged
       * (over_limit()): volume ratio det F in [@p min_volume_ratio,
       * @p max_volume_ratio] and largest principal Green-Lagrange strain at
       * most @p max_principal_strain. A flagged particle keeps its last
       * stress state for the step but contributes no stress, so that an
       * inverted or wildly stretched point never reaches the material.
       */
      void set_deformation_limits(const double min_volume_ratio,
                                  const double max_volume_ratio,
                                  const double max_principal_strain);

      /**
       * Particles whose deformation left the limits in the last
       * compute_forces() (not probing), in ascending order; cleared by the
       * next call.
       */
      const std::vector<unsigned int> &
      over_limit() const
      {
        return flagged;
      }

      /**
       * Release particles from the continuum: each becomes a free mass point
       * (a fragment) that no other particle's shape functions see and
       * whose own displacement is its nodal value; it carries no stress and
       * keeps its momentum. Returns the particles whose rows must then be
       * rebuilt (rebuild_rows()): every particle whose row contains one of
       * them.
       */
      std::vector<unsigned int>
      release(const std::vector<unsigned int> &particles);

      /** Whether particle @p i has been released. */
      bool
      is_released(const unsigned int i) const
      {
        return !released.empty() && released[i];
      }

      /** Number of released particles. */
      unsigned int n_released() const;

      /**
       * Recompute the shape functions of the rows of @p particles (their
       * SCNI gradients and values) with the nodes that are neither released
       * nor hidden by @p visible, on all threads. Where the visible nodes
       * are too few for the linear basis, Shepard functions of the visible
       * nodes are used, and where none is left the particle's own node, so
       * that the partition of unity (and hence the gradient of a rigid
       * motion, zero) holds at every point.
       *
       * Without re-basing the rows stay on the reference configuration and
       * are rebuilt in place (their patterns do not change, lost nodes get
       * zero coefficients). With re-basing (Parameters::rebasing) every
       * rebuilt row is re-based: its shape functions are built on the
       * current positions of the nodes, at the images of its cell points
       * under the particle's deformation, and the row's pattern is the
       * nodes that cover them now (doc/theory.md §17).
       *
       * The particles' physical displacement stays continuous across a
       * rebuild (an offset absorbs the difference), and F, P and the state
       * are carried over unchanged.
       */
      void rebuild_rows(const std::vector<unsigned int> &particles,
                        const Visibility                &visible);

      /**
       * A (point, node) pair of a row: the index of the point among the
       * row's cell points in the upper 32 bits (0: the particle itself,
       * 1 + k: its k-th cell-face point), the node in the lower 32.
       */
      using PointNodePair = std::uint64_t;

      static PointNodePair
      point_node_pair(const unsigned int point, const index_type node)
      {
        return (PointNodePair(point) << 32) | node;
      }

      /**
       * The test of hidden_pairs() for one row: called with the row's
       * particle, its cell points (numbered as in PointNodePair) and its
       * nodes (@p n_nodes of them, ascending), it appends the pairs it
       * hides to the last argument, ascending.
       */
      using PairTest =
        std::function<void(const unsigned int                     particle,
                           const std::vector<dealii::Point<dim>> &points,
                           const index_type                      *nodes,
                           const unsigned int                     n_nodes,
                           std::vector<PointNodePair>            &hidden)>;

      /**
       * For each of @p candidates, the pairs of its row (each of its cell
       * points with each node of its row) that @p test hides, ascending;
       * empty where it hides none. With @p test testing the new cracks
       * only, a row with an empty list is one no new crack changes: cracks
       * only hide, so its points see the same nodes and it would be rebuilt
       * to the same shape functions. Without re-basing (the rows' nodes are
       * then their reference neighbours).
       */
      std::vector<std::vector<PointNodePair>>
      hidden_pairs(const std::vector<unsigned int> &candidates,
                   const PairTest                  &test) const;

      /**
       * rebuild_rows() without re-basing, with the visibility given by the
       * pairs it hides: @p hidden[i] (ascending) holds every pair of row i
       * that a crack hides, the union of hidden_pairs() over the cracks so
       * far. The same rows as rebuild_rows() with a Visibility that hides
       * exactly these pairs, without a single crack test.
       */
      void rebuild_rows(const std::vector<unsigned int> &particles,
                        const std::vector<std::vector<PointNodePair>> &hidden);

      /** Whether the rows are re-based on large deformation. */
      bool
      rebasing() const
      {
        return parameters.rebasing;
      }

      /**
       * With re-basing: the particles whose deformation since their last
       * re-basing reached the Re-basing strain in the last compute_forces()
       * (not probing), ascending; their rows are due for rebuild_rows().
       */
      const std::vector<unsigned int> &
      due_for_rebasing() const
      {
        return rebasing_due;
      }

      /**
       * The particles whose rows hold one of the nodes J with
       * @p marked[J] != 0, ascending (a scan of every row).
       */
      std::vector<unsigned int>
      rows_holding(const std::vector<unsigned char> &marked) const;

      /** Rows re-based so far (a row counts each time). */
      std::uint64_t
      n_rebased_rows() const
      {
        return rebased_row_count;
      }

      /** Calls of rebuild_rows() that re-based rows so far. */
      unsigned int
      n_rebasings() const
      {
        return rebasing_count;
      }

      /**
       * The particles within @p radius (units: m) of @p x in the reference
       * configuration. Needs enable_fracture().
       */
      std::vector<unsigned int> particles_within(const dealii::Point<dim> &x,
                                                 const double radius) const;

      /** Largest support radius. Units: m. */
      double max_support_radius() const;

      /**
       * Shape function values at the points @p x, as shape_values_at(), but
       * with the nodes that @p visible hides and the released ones left
       * out, with the fallbacks of rebuild_rows(); @p owner[r] is the
       * particle of point r (its own node is the last fallback; a released
       * owner gives the row {owner: 1}). Needs enable_fracture().
       */
      CSRRows<double> shape_values_at(const std::vector<dealii::Point<dim>> &x,
                                      const std::vector<unsigned int> &owner,
                                      const Visibility &visible) const;

      /**
       * The state that a run changes into or from @p archive
       * (Checkpoint::Archive), after setup(): the rows (cracks and
       * re-basing change them), F, P, the material state, the releases,
       * offsets and re-basing records. Implemented in
       * subdomain_checkpoint.cc.
       */
      void checkpoint(Checkpoint::Archive &archive);

      /**
       * Neighbour search, MLS shape functions at the particles and on the
       * cell faces, SCNI gradients, masses. Throws InputError naming
       * "EFG/Dilation" when the supports are too small for the basis.
       */
      void setup();

      unsigned int
      n_particles() const
      {
        return cloud.n_particles();
      }

      /**
       * Free the particles' cell-face quadrature (about 300 bytes per
       * particle in 3D): the gradients are built, and once the boundary
       * conditions have taken what they need, the step loop never reads it.
       */
      void release_cell_faces();

      /** Average number of entries per gradient row (neighbours). */
      double mean_neighbors() const;

      /** Bytes held per particle by the subdomain's arrays. */
      double bytes_per_particle() const;

      const ParticleCloud<dim> &
      particles() const
      {
        return cloud;
      }

      /**
       * Index in the cloud given to the constructor of each particle (the
       * subdomain reorders them along a Morton curve).
       */
      const std::vector<unsigned int> &
      original_index() const
      {
        return input_index;
      }

      /** Physical volume of each particle (2 pi r A axisymmetric). */
      const std::vector<double> &
      volume() const
      {
        return particle_volume;
      }

      /** Lumped mass of each particle. Units: kg. */
      const std::vector<double> &
      mass() const
      {
        return lumped_mass;
      }

      /** Nodal displacement parameters u_J. Units: m. */
      Vector displacement;
      /** Nodal velocity parameters v_J. Units: m/s. */
      Vector velocity;

      /**
       * Internal force (with the sign of an applied force, i.e. minus the
       * resisting force) for the current displacement, after a material
       * update over @p dt. With @p probe the material state, F and P are
       * left unchanged (for the eigenvalue estimate).
       * Returns the stabilisation energy of the current configuration.
       */
      double
      compute_forces(const double dt, Vector &force, const bool probe = false);

      /**
       * The same for the nodal displacements @p u (n_particles() entries,
       * e.g. a slice of a larger vector), writing n_particles() forces to
       * @p force.
       */
      double compute_forces(const dealii::Tensor<1, dim> *u,
                            const double                  dt,
                            dealii::Tensor<1, dim>       *force,
                            const bool                    probe = false);

      /**
       * Scale the energy of each particle by @p weight (bridging-domain
       * weights 1 - alpha(X_I) in (0, 1]): its integration volume in the
       * internal force, its lumped mass and its pair-penalty factor. Throws
       * InputError for a weight outside (0, 1].
       */
      void set_energy_weight(const std::vector<double> &weight);

      /**
       * Largest current material wave speed over the particles that are
       * not released (a free mass point carries no stress and sets no
       * step). Units: m/s. If @p where is given, the reference position
       * of the particle that has it goes there.
       */
      double max_wave_speed(dealii::Point<dim> *where = nullptr) const;

      /**
       * Rows of shape function values at the points @p x: the physical
       * value of a nodal field at x_r is sum_k coefficient[k] u_node[k].
       * Throws InputError if a point is covered by too few nodes.
       */
      CSRRows<double>
      shape_values_at(const std::vector<dealii::Point<dim>> &x) const;

      /** Physical displacement at the particles. */
      Vector physical_displacement() const;
      /** Physical velocity at the particles. */
      Vector physical_velocity() const;

      /** Deformation gradient of each particle at the last force call. */
      const std::vector<Material::Tensor2> &
      deformation_gradient() const
      {
        return F;
      }
      /** First Piola-Kirchhoff stress of each particle. Units: Pa. */
      const std::vector<Material::Tensor2> &
      first_piola_stress() const
      {
        return P;
      }
      /**
       * Material state, materials().n_state_variables() per particle (the
       * particle's model uses the first of them).
       */
      const std::vector<double> &
      material_state() const
      {
        return state;
      }

      /** Current position X_I + u(X_I) of each particle, padded to 3. */
      std::vector<std::array<double, 3>> current_positions() const;

      /** Physical volume of the body (sum of particle volumes). */
      double total_volume() const;

      /**
       * Sum over the particles of state variable @p slot[k] of their
       * material k (none where it is -1) times the particle's integration
       * volume (weighted by the energy weight, as in the internal force):
       * the integral of a density such as the dissipated energy
       * (Material::Library::slots()). Units: those of the variable times
       * m^3.
       */
      double integrate_state(const std::vector<int> &slot) const;

      /**
       * Set state variable @p component of every particle of material
       * @p material to @p value at its reference position (a random field
       * of a material parameter, Material::Interface::vary_per_point()).
       * After setup().
       */
      void set_state_variable(
        const unsigned int                                       material,
        const unsigned int                                       component,
        const std::function<double(const dealii::Point<dim> &)> &value);

    private:
      /**
       * @name The steps of setup(), in the order in which it takes them
       */
      /** @{ */

      /**
       * Enlarge the spacing of a particle whose cell-face centres lie
       * farther than half of it, then support radius = dilation times
       * spacing.
       */
      void set_support_radii();

      /**
       * The SCNI gradients and the shape function values at the particles
       * (rows of @c gradient and @c value), in two passes: allocate_rows(),
       * fill_rows().
       */
      void compute_shape_functions();

      /** Scratch of one thread in the passes over the rows. */
      struct RowScratch
      {
        std::vector<index_type> neighbors;
        std::vector<index_type> pattern;
        std::vector<double>     values;
      };

      /**
       * First pass: the length of each row, so that the CSR arrays are
       * allocated once at their final size (zeroed).
       */
      void allocate_rows(const NeighborSearch<dim> &search);

      /**
       * Second pass: evaluate the shape functions and fill every row in
       * place, on all threads; the first error of any thread is rethrown.
       */
      void fill_rows(const NeighborSearch<dim>    &search,
                     const MLSShapeFunctions<dim> &mls);

      /**
       * The nodes of row @p i into scratch.pattern: the sorted union of the
       * nodes covering particle @p i and its cell-face points.
       */
      void row_pattern(const NeighborSearch<dim> &search,
                       const unsigned int         i,
                       RowScratch                &scratch) const;

      /**
       * Fill row @p i: gradient G_iJ = sum over the cell-face points of
       * N_J n w / V_i, and value N_J(X_i). Throws dilation_too_small() for
       * a singular moment matrix.
       */
      void fill_row(const NeighborSearch<dim>    &search,
                    const MLSShapeFunctions<dim> &mls,
                    const unsigned int            i,
                    RowScratch                   &scratch);

      /**
       * The InputError naming "EFG/Dilation" of a singular moment matrix
       * @p e at @p x, a point of the cell of @p particle.
       */
      InputError dilation_too_small(const unsigned int          particle,
                                    const dealii::Point<dim>   &x,
                                    const SingularMomentMatrix &e) const;

      /** Physical volumes (2 pi r A axisymmetric) and lumped masses. */
      void compute_masses();

      /** The pair-penalty factors (zero without the penalty). */
      void compute_stabilization_factors();

      /** Zero displacement and velocity, F = I, P = 0, virgin state. */
      void initialize_fields();

      /**
       * The thread blocks of compute_forces(): contiguous particle ranges,
       * the nodes each one touches, and their force buffers.
       */
      void partition_into_blocks();

      /** @} */

      /**
       * Node positions, support radii and their neighbour search: the
       * reference configuration (setup()), or the current one of a
       * re-basing (current_configuration()).
       */
      struct Configuration
      {
        const std::vector<dealii::Point<dim>> *position;
        const std::vector<double>             *radius;
        const NeighborSearch<dim>             *search;
        /** Kernel metric per node (MLSShapeFunctions::compute()), or null. */
        const std::vector<dealii::Tensor<2, dim>> *metric = nullptr;
      };

      /** The reference configuration (needs enable_fracture()). */
      Configuration reference_configuration() const;

      /** The nodes where the last force call left them, and their search. */
      struct CurrentConfiguration
      {
        std::vector<dealii::Point<dim>>      position;
        std::vector<double>                  radius;
        std::vector<dealii::Tensor<2, dim>>  metric;
        std::unique_ptr<NeighborSearch<dim>> search;

        Configuration
        view() const
        {
          return {&position, &radius, search.get(), &metric};
        }
      };

      /**
       * Current positions X + offset + sum_J N_J u_J of the nodes for the
       * last force call's displacements, and their supports: the image of
       * the reference support under the node's deformation, the ellipsoid
       * (x - x_J)^T (F_J F_J^T)^{-1} (x - x_J) < r_J^2, with the principal
       * stretches of F_J limited to [1/max_support_stretch,
       * max_support_stretch]. Under a homogeneous deformation the MLS
       * shape functions on it are those of the reference configuration
       * (the linear basis is affine invariant), so a re-basing changes
       * nothing where nothing needs to change; the radius of the neighbour
       * search is the largest semi-axis.
       */
      CurrentConfiguration current_configuration() const;

      /**
       * Limit of the principal stretches of a node's support in a
       * re-basing: beyond it the support stops following the deformation,
       * rather than the neighbour counts exploding (stretch) or the
       * support covering too few nodes (compression).
       */
      static constexpr double max_support_stretch = 3.0;

      /**
       * The image of the reference point @p X of particle @p i's cell in
       * the current configuration @p now, by the particle's deformation:
       * x_i + F_i (X - X_i).
       */
      dealii::Point<dim> current_image(const unsigned int          i,
                                       const dealii::Point<dim>   &X,
                                       const CurrentConfiguration &now) const;

      /**
       * Shape functions at @p x, in the configuration @p config, of the
       * covering nodes that are visible from the reference point @p X (the
       * point x is the image of; visibility is always decided in the
       * reference configuration, where the cracks are) and not released,
       * into @p nodes and @p values, with the fallbacks of rebuild_rows()
       * (@p own: the particle whose point x is).
       */
      void visible_shape_values(const dealii::Point<dim>     &x,
                                const dealii::Point<dim>     &X,
                                const Configuration          &config,
                                const unsigned int            own,
                                const Visibility             &visible,
                                const MLSShapeFunctions<dim> &mls,
                                std::vector<index_type>      &nodes,
                                std::vector<double>          &values) const;

      /**
       * The second half of visible_shape_values(): the shape functions at
       * @p x of the (visible, not released) @p nodes, with its fallbacks
       * (Shepard functions, then the node @p own alone).
       */
      void shape_values_of(const dealii::Point<dim>     &x,
                           const Configuration          &config,
                           const unsigned int            own,
                           const MLSShapeFunctions<dim> &mls,
                           std::vector<index_type>      &nodes,
                           std::vector<double>          &values) const;

      /**
       * Recompute row @p i in place (rebuild_rows() without re-basing),
       * with the nodes that @p visible hides left out or, where @p visible
       * is null, those of the pairs @p hidden (ascending).
       */
      void rebuild_row(const unsigned int                i,
                       const Visibility                 *visible,
                       const std::vector<PointNodePair> &hidden,
                       const MLSShapeFunctions<dim>     &mls,
                       RowScratch                       &scratch);

      /**
       * rebuild_rows() without re-basing, on all threads: the nodes that
       * @p visible hides left out or, where it is null, those of the pairs
       * (*@p hidden)[i] of each row i.
       */
      void rebuild_rows_in_place(
        const std::vector<unsigned int>               &particles,
        const Visibility                              *visible,
        const std::vector<std::vector<PointNodePair>> *hidden);

      /** Re-base the rows of @p particles (rebuild_rows() with re-basing). */
      void rebase_rows(const std::vector<unsigned int> &particles,
                       const Visibility                &visible);

      /** Whether @p F_rel is past the Re-basing strain. */
      bool due_for_rebasing(const Material::Tensor2 &F_rel) const;

      /** sum_J N_J(X_I) nodal_J at each particle I. */
      Vector values_at_particles(const Vector &nodal) const;

      /** Forces of the particles [begin, end) into @p force. */
      void process_block(const unsigned int            begin,
                         const unsigned int            end,
                         const double                  dt,
                         const bool                    probe,
                         const dealii::Tensor<1, dim> *u,
                         dealii::Tensor<1, dim>       *force,
                         double                       &stabilization_energy,
                         std::vector<unsigned int>    *flags,
                         std::vector<unsigned int>    *due);

      /** Whether @p F is within the deformation limits. */
      bool within_limits(const Material::Tensor2 &F) const;

      /** The material of each particle (assign_materials()). */
      void assign_materials();

      const Parameters   parameters;
      const Idealization idealization;
      Material::Library  library;
      ParticleCloud<dim> cloud;
      /** Whether a reference position is in the coupling zone (or empty). */
      std::function<bool(const dealii::Point<dim> &)> in_zone;
      /** The material of each particle; empty if there is one. */
      std::vector<std::uint8_t> material_index;

      std::vector<unsigned int> input_index;
      std::vector<double>       particle_volume;
      /** Weighted integration volumes (empty without energy weights). */
      std::vector<double> weighted_volume;
      std::vector<double> lumped_mass;
      /** Support radius of each particle. Units: m. */
      std::vector<double> support_radius;
      /** Pair-penalty factor of each particle. Units: N m. */
      std::vector<double> stabilization_factor;

      /** SCNI gradients G_IJ (row I) and values N_J(X_I) (same pattern). */
      CSRRows<dealii::Tensor<1, dim>> gradient;
      std::vector<double>             value;

      std::vector<Material::Tensor2> F;
      std::vector<Material::Tensor2> P;
      std::vector<double>            state;
      unsigned int                   n_state;

      /** Kept for fracture (enable_fracture()), else nullptr. */
      std::unique_ptr<NeighborSearch<dim>> search;
      /** Whether fracture is enabled. */
      bool fracture_enabled = false;
      /** Deformation limits (set_deformation_limits()). */
      double min_volume_ratio     = 0;
      double max_volume_ratio     = std::numeric_limits<double>::infinity();
      double max_principal_strain = std::numeric_limits<double>::infinity();
      /** With fracture: the nodal displacements of the last force call. */
      Vector previous_displacement;
      /** Released particles (empty until the first release). */
      std::vector<unsigned char> released;
      /** Per-block particles over the limits in the last force call. */
      std::vector<std::vector<unsigned int>> block_flagged;
      std::vector<unsigned int>              flagged;
      /**
       * With fracture: physical displacement minus sum_J N_J(X_I) u_J at
       * each particle, which keeps it continuous when a row is rebuilt.
       * Units: m.
       */
      Vector displacement_offset;
      /**
       * With re-basing: the inverse of each particle's F at its last
       * re-basing (the identity before), so F_rel = F base_inverse.
       */
      std::vector<Material::Tensor2> base_inverse;
      /** Whether each particle's row has been re-based (with re-basing). */
      std::vector<unsigned char> rebased;
      /** Per-block and all particles due for re-basing (last force call). */
      std::vector<std::vector<unsigned int>> block_rebasing_due;
      std::vector<unsigned int>              rebasing_due;
      std::uint64_t                          rebased_row_count = 0;
      unsigned int                           rebasing_count    = 0;

      /** Per-block force buffers (deterministic for a fixed block count). */
      std::vector<Vector> block_force;
      /** Per-block range of nodes touched by the block's scatter. */
      std::vector<std::pair<unsigned int, unsigned int>> block_touched;
      std::vector<unsigned int>                          block_start;
    };
  } // namespace EFG
} // namespace Spall

#endif
