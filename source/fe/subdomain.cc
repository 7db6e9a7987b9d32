#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>


#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <spall/base/input_error.h>
#include <spall/checkpoint/archive.h>
#include <spall/fe/subdomain.h>
#include <spall/output/vtu_writer.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

namespace Spall
{
  namespace FE
  {
    using namespace dealii;

    template <int dim>
    struct Subdomain<dim>::Implementation
    {
      using VA         = VectorizedArray<double>;
      using DistVector = LinearAlgebra::distributed::Vector<double>;

      Implementation(const Idealization       idealization,
                     const Material::Library &materials,
                     const MPI_Comm           communicator,
                     const unsigned int       force_blocks,
                     const Parameters        &parameters)
        : parameters(parameters)
        , idealization(idealization)
        , library(materials)
        , communicator(communicator)
        , force_blocks(std::max(1u, force_blocks))
        , triangulation(communicator)
        , fe(FE_Q<dim>(1), dim)
        , dof_handler(triangulation)
        , n_state(materials.n_state_variables())
      {}

      /** The material of a cell (Material::Library::index()). */
      template <class Cell>
      unsigned int
      material_of_cell(const Cell &cell) const
      {
        if (library.size() == 1)
          return 0;
        return library.index(cell->material_id(),
                             library.needs_zone() && in_zone(cell->center()));
      }

      /** The material of point @p p. */
      unsigned int
      material_of(const std::size_t p) const
      {
        return point_material.empty() ? 0 : point_material[p];
      }

      bool
      axisymmetric() const
      {
        return dim == 2 && idealization == Idealization::axisymmetric;
      }

      /** 2 pi r in the axisymmetric case, else 1. */
      double
      volume_factor(const Point<dim> &x) const
      {
        return axisymmetric() ? 2 * M_PI * x[0] : 1.0;
      }

      bool
      reduced() const
      {
        return parameters.reduced();
      }

      void setup(const Triangulation<dim> &mesh, const WeightFunction &weight);
      /**
       * The cells of the batches and lanes, and the points' sizes and
       * weights (setup()): alpha 2 pi r at the Gauss points with full
       * integration, alpha alone with reduced (its cell volume holds
       * 2 pi r).
       */
      void setup_points(const WeightFunction &weight);
      /** The cell data of reduced integration (setup()). */
      void setup_reduced();
      /**
       * Subcycling: the level of each owned node and the level its batch
       * is evaluated on of each active cell (by active cell index, for
       * MatrixFree's vectorization categories); empty without it.
       */
      std::vector<unsigned int> setup_levels(const WeightFunction &weight);
      /** The runs of batches of each level (level_runs), after
       * MatrixFree is built. */
      void setup_level_runs();
      void apply(const DistVector  &src,
                 DistVector        &dst,
                 const double       dt,
                 const bool         probe,
                 const unsigned int level);
      /**
       * Subcycling: the largest eigenvalue of M^-1 K of the nodes on
       * levels @p min_level and up, the others fixed (power iteration,
       * 40 steps, from a checkerboard on the nodes). Units: 1/s^2.
       * Collective.
       */
      double largest_eigenvalue(const unsigned int   min_level,
                                std::vector<double> *mode = nullptr);
      /**
       * Subcycling: demote the cells around the nodes where @p mode (per
       * owned node) is at least a quarter of its largest value to at most
       * level @p level (in level_cap, by active cell index, owned and
       * ghost cells alike).
       */
      void cap_levels(const std::vector<double> &mode,
                      const unsigned int         level);
      /** Subcycling: a cell is on level l if 2^l times this margin times
       * the smallest cell's estimate is at most its own, and l is at most
       * its cap. */
      double                    level_margin = 1.05;
      std::vector<unsigned int> level_cap;
      /** Subcycling: the eigenvalue of the rest of the model, and the
       * levels the far field's finest cells are raised by for it. */
      double       reference_eigenvalue = 0;
      unsigned int level_offset         = 0;
      /**
       * The internal forces of the cell batches @p range with one point
       * per cell (reduced integration): the material at the mean
       * gradient, then the hourglass forces; their energy into
       * @p stored (stiffness form) or @p dissipated (viscous form, over
       * @p dt). Returns false if the material failed (failure is set).
       */
      bool reduced_cells(DistVector                                  &out,
                         const DistVector                            &in,
                         const std::pair<unsigned int, unsigned int> &range,
                         const double                                 dt,
                         const bool                                   probe,
                         double                                      &stored,
                         double &dissipated);
      /**
       * The material update of the points p0 ... p0 + n - 1 (F in @p Fc,
       * P into @p Pc) over @p dt; with @p probe on a copy of their state
       * (in @p scratch), which stays as it was. If the material throws,
       * the failure is recorded with the cell of the point with the
       * smallest det F, and false returned.
       */
      bool   update_points(Material::Tensor2   *Fc,
                           Material::Tensor2   *Pc,
                           const std::size_t    p0,
                           const unsigned int   n,
                           const double         dt,
                           const bool           probe,
                           std::vector<double> &scratch);
      double dt_now    = 0;
      bool   probe_now = false;

      const Parameters parameters;

      const Idealization idealization;
      Material::Library  library;
      /** Whether a point is in the coupling zone (set_zone()), or empty. */
      std::function<bool(const Point<dim> &)> in_zone;
      const MPI_Comm                          communicator;
      /**
       * Blocks of the cell loop, each scattered into its own buffer and the
       * buffers added in a fixed order (EFG/Force blocks): threads share
       * the blocks, so the forces do not depend on their number. deal.II
       * 9.4 runs MatrixFree::cell_loop serially with oneAPI TBB (Debian's),
       * so the blocks are what gives the FE loop its threads.
       */
      const unsigned int force_blocks;
      /** The blocks' buffers (none for one block). */
      std::vector<DistVector>                   block_dst;
      parallel::distributed::Triangulation<dim> triangulation;
      FESystem<dim>                             fe;
      DoFHandler<dim>                           dof_handler;
      MappingQ1<dim>                            mapping;
      AffineConstraints<double>                 constraints;
      MatrixFree<dim, double>                   matrix_free;
      types::global_dof_index                   first_owned   = 0;
      unsigned int                              n_owned_nodes = 0;

      unsigned int n_q     = 0;
      unsigned int n_lanes = VA::size();
      unsigned int n_state;

      /** Per quadrature point of each cell batch and lane, point-major. */
      std::vector<Material::Tensor2> F, P;
      std::vector<double>            state;
      /** The material of each point; empty if there is one. */
      std::vector<std::uint8_t> point_material;
      std::vector<double>       characteristic_length;
      /** Energy weight times 2 pi r (empty if both are 1). */
      std::vector<double> point_weight;
      /** The energy weight alpha of a cell, at its centre (empty: 1). */
      WeightFunction cell_weight;
      /** Active cell index of each (batch, lane), -1 for empty lanes. */
      std::vector<int> cell_of_lane;
      /** (batch n_lanes + lane) of each owned active cell, -1 otherwise. */
      std::vector<int> lane_of_cell;

      /**
       * Reduced integration, per (batch, lane), the 2^dim vertices in
       * lexicographic order (FEEvaluation's dof order): the volume V =
       * int dV (2 pi r dA axisymmetric, without the energy weight), the
       * mean gradient B_I = int grad N_I dV / V, the mean hoop shape
       * H_I = int N_I / r dV / V (axisymmetric), the moments
       * hX_a = sum_J h_aJ X_J of the hourglass base vectors (the hourglass
       * vectors are gamma_aI = h_aI - hX_a . B_I), the hourglass factor
       * (stiffness k or viscosity c), and the viscous form's hourglass
       * displacements q_a = sum_I gamma_aI u_I of the last step.
       */
      static constexpr unsigned int n_vertices = 1u << dim;
      static constexpr unsigned int n_modes    = dim == 2 ? 1 : 4;
      std::vector<double>           cell_volume, mean_gradient, hoop_shape,
        hourglass_moment, hourglass_factor, hourglass_q;
      /**
       * Most cells of a mesh are parallelepipeds (affine), whose mean
       * gradient is B_I = K s_I with the signs s_I = +-1 of
       * vertex I's reference coordinates, and whose hX vanish: for them
       * K (dim x dim per (batch, lane)) replaces B and hX, and
       * general_index is -1; the others hold the index of their B
       * (mean_gradient) and hX (hourglass_moment).
       */
      std::vector<double> affine_map;
      std::vector<int>    general_index;

      /** s_I[d]: +1 if vertex I lies at reference coordinate 1 in d. */
      static constexpr double
      sign(const unsigned int I, const unsigned int d)
      {
        return (I >> d) & 1 ? 1.0 : -1.0;
      }

      /**
       * The base vectors h_a of the hourglass modes at the vertices
       * (reference coordinates +-1): xi eta in 2D; xi eta, eta zeta,
       * zeta xi, xi eta zeta in 3D. They are orthogonal to 1 and to the
       * coordinates on the vertices.
       */
      static constexpr std::array<std::array<double, n_vertices>, n_modes>
      hourglass_base()
      {
        std::array<std::array<double, n_vertices>, n_modes> h{};
        for (unsigned int I = 0; I < n_vertices; ++I)
          {
            const double xi   = (I & 1) ? 1 : -1;
            const double eta  = (I & 2) ? 1 : -1;
            const double zeta = (I & 4) ? 1 : -1;
            h[0][I]           = xi * eta;
            if (dim == 3)
              {
                h[1][I]           = eta * zeta;
                h[2][I]           = zeta * xi;
                h[n_modes - 1][I] = xi * eta * zeta;
              }
          }
        return h;
      }
      /**
       * Reduced integration: the index into the local (owned, then ghost)
       * dof storage of the first dof of each vertex of each (batch, lane);
       * its dim dofs follow it (checked at set-up).
       */
      std::vector<unsigned int> cell_dof_index;
      /** This rank's hourglass energy: stored (stiffness), dissipated. */
      double hourglass_stored = 0, hourglass_dissipated = 0;
      /** Per force block and level: stored, dissipated in the last
       * apply(). */
      std::vector<std::array<double, 2>> block_hourglass;
      /** The stored hourglass energy of each level at its last
       * evaluation. */
      std::vector<double> level_stored;

      /** Subcycling: the largest level (0: off), which cells stay on the
       * global step, the level of each owned node and of each batch, and
       * the largest level over all ranks. */
      unsigned int                                    max_level = 0;
      std::function<bool(const Point<dim> &, double)> on_global_step;
      std::vector<unsigned char>                      node_level, batch_level;
      /** The evaluation level of each owned cell, by active cell index. */
      std::vector<unsigned int> cell_level;
      unsigned int              top_level = 0;
      /**
       * Per level E = 0 ... top_level: the batches evaluated when the
       * nodes of levels up to E advance, as runs {first, end, level} of
       * one level each (one run {0, n_batches, 0} without subcycling).
       */
      std::vector<std::vector<std::array<unsigned int, 3>>> level_runs;

      /** Mean Cauchy stress over the quadrature points of a lane. */
      Material::Tensor2
      mean_stress(const unsigned int batch_lane) const
      {
        const unsigned int b = batch_lane / n_lanes, l = batch_lane % n_lanes;
        Material::Tensor2  mean;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const std::size_t p  = (std::size_t(b) * n_q + q) * n_lanes + l;
            const auto       &Fp = F[p];
            mean += Material::cauchy_stress(P[p], Fp);
          }
        return mean / double(n_q);
      }

      std::vector<Point<dim>> node_position;
      std::vector<double>     node_mass, spacing;
      std::set<unsigned int>  boundary_id_set;
      double                  volume = 0;

      mutable DistVector src, dst;

      std::mutex  failure_mutex;
      std::string failure;
    };



    template <int dim>
    void
    Subdomain<dim>::Implementation::setup(const Triangulation<dim> &mesh,
                                          const WeightFunction     &weight)
    {
      if (mesh.n_levels() > 1)
        throw InputError("", "the FE mesh must be unrefined (a coarse mesh)");
      for (const auto &cell : mesh.active_cell_iterators())
        if (!(cell->measure() > 0))
          {
            std::ostringstream s;
            s << "FE cell " << cell->active_cell_index() << " at "
              << cell->center() << " has a non-positive measure "
              << cell->measure();
            throw InputError("", s.str());
          }
      boundary_id_set.clear();
      cell_weight = weight;
      for (const auto id : mesh.get_boundary_ids())
        boundary_id_set.insert(id);
      // A second setup (subcycling's wider margin) starts afresh.
      matrix_free.clear();
      dof_handler.clear();
      triangulation.clear();
      triangulation.copy_triangulation(mesh);
      dof_handler.distribute_dofs(fe);

      const IndexSet owned = dof_handler.locally_owned_dofs();
      AssertThrow(owned.is_contiguous(), ExcInternalError());
      first_owned   = owned.n_elements() > 0 ? owned.nth_index_in_set(0) : 0;
      n_owned_nodes = owned.n_elements() / dim;
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      constraints.reinit(relevant);
      constraints.close();

      // The owned dofs come in groups of dim per vertex (deal.II numbers
      // the dofs of a vertex together); the byte-for-byte view of nodal
      // vectors relies on it, so check rather than assume.
      node_position.assign(n_owned_nodes, Point<dim>());
      spacing.assign(n_owned_nodes, std::numeric_limits<double>::max());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          for (const unsigned int v : cell->vertex_indices())
            {
              const types::global_dof_index d0 = cell->vertex_dof_index(v, 0);
              if (!owned.is_element(d0))
                continue;
              for (unsigned int c = 0; c < dim; ++c)
                AssertThrow(cell->vertex_dof_index(v, c) == d0 + c &&
                              (d0 - first_owned) % dim == 0,
                            ExcMessage("FE::Subdomain: the dofs of a vertex "
                                       "are not numbered together"));
              const unsigned int k = (d0 - first_owned) / dim;
              node_position[k]     = cell->vertex(v);
              spacing[k] =
                std::min(spacing[k], cell->minimum_vertex_distance());
            }

      typename MatrixFree<dim, double>::AdditionalData data;
      data.tasks_parallel_scheme =
        MatrixFree<dim, double>::AdditionalData::partition_partition;
      // Subcycling: a batch holds cells of one level only.
      data.cell_vectorization_category          = setup_levels(weight);
      data.cell_vectorization_categories_strict = true;
      data.mapping_update_flags =
        update_gradients | update_JxW_values | update_quadrature_points;
      matrix_free.reinit(
        mapping, dof_handler, constraints, QGauss<1>(reduced() ? 1 : 2), data);
      matrix_free.initialize_dof_vector(src);
      matrix_free.initialize_dof_vector(dst);

      n_q                          = reduced() ? 1 : Utilities::pow(2, dim);
      const unsigned int n_batches = matrix_free.n_cell_batches();
      const std::size_t  n_points  = std::size_t(n_batches) * n_q * n_lanes;
      F.assign(n_points, unit_symmetric_tensor<3>());
      P.assign(n_points, Material::Tensor2());
      state.assign(n_points * n_state, 0.0);
      AssertThrow(!library.needs_zone() || in_zone,
                  ExcMessage("FE::Subdomain: the materials have zone "
                             "regions, and set_zone() was not called"));
      if (library.size() > 1)
        point_material.assign(n_points, 0);
      characteristic_length.assign(n_points, 1.0);
      cell_of_lane.assign(std::size_t(n_batches) * n_lanes, -1);
      lane_of_cell.assign(triangulation.n_active_cells(), -1);
      // Reduced integration holds 2 pi r in the cell volume, so only the
      // energy weight is a point weight.
      const bool weighted =
        static_cast<bool>(weight) || (axisymmetric() && !reduced());
      if (weighted)
        point_weight.assign(n_points, 0.0);

      setup_points(weight);
      setup_level_runs();
      for (std::size_t p = 0; p < n_points; ++p)
        library.initialize_state(material_of(p), state.data() + p * n_state);
      if (reduced())
        setup_reduced();

      // Row-sum lumped mass m_i = int alpha rho N_i dV (Gauss points, so a
      // node where alpha vanishes still gets the mass of the cells around
      // it where alpha does not).
      DistVector mass_vector;
      matrix_free.initialize_dof_vector(mass_vector);
      FEValues<dim>                        fe_values(mapping,
                              fe,
                              QGauss<dim>(2),
                              update_values | update_JxW_values |
                                update_quadrature_points);
      std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
      volume = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell->get_dof_indices(dofs);
            const double alpha = weight ? weight(cell->center()) : 1.0;
            const double rho =
              library[material_of_cell(cell)].reference_density();
            for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
              {
                const Point<dim> &x  = fe_values.quadrature_point(q);
                const double      dV = fe_values.JxW(q) * volume_factor(x);
                volume += dV;
                const double w = rho * dV * alpha;
                for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
                  if (fe.system_to_component_index(i).first == 0)
                    mass_vector(dofs[i]) += w * fe_values.shape_value(i, q);
              }
          }
      mass_vector.compress(VectorOperation::add);
      volume = Utilities::MPI::sum(volume, communicator);
      node_mass.resize(n_owned_nodes);
      for (unsigned int k = 0; k < n_owned_nodes; ++k)
        {
          node_mass[k] = mass_vector.local_element(dim * k);
          if (!(node_mass[k] > 0))
            {
              std::ostringstream s;
              s << "the FE node at " << node_position[k]
                << " has no mass (all cells around it have zero energy "
                   "weight); widen the overlap band";
              throw InputError("", s.str());
            }
        }
    }



    template <int dim>
    std::vector<unsigned int>
    Subdomain<dim>::Implementation::setup_levels(const WeightFunction &weight)
    {
      node_level.clear();
      top_level = 0;
      if (max_level == 0)
        return {};
      // A Q1 cell's stable step with lumped mass goes as
      // 1 / (c sqrt(sum_d 1 / l_d^2)) with l_d its extent in reference
      // direction d (a rectangle's highest mode); l_d is the shortest of
      // its edges in that direction, which errs on the safe side for
      // distorted cells.
      const unsigned int  n_cells = triangulation.n_active_cells();
      std::vector<double> estimate(n_cells, 0.0);
      std::vector<char>   pinned(n_cells, 0);
      double              smallest = std::numeric_limits<double>::max();
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          {
            std::array<double, dim> extent;
            extent.fill(std::numeric_limits<double>::max());
            for (const unsigned int l : cell->line_indices())
              {
                const unsigned int v0 =
                  GeometryInfo<dim>::line_to_cell_vertices(l, 0);
                const unsigned int v1 =
                  GeometryInfo<dim>::line_to_cell_vertices(l, 1);
                const unsigned int d =
                  (v0 ^ v1) == 1 ? 0 : ((v0 ^ v1) == 2 ? 1 : 2);
                extent[d] =
                  std::min(extent[d],
                           cell->vertex(v0).distance(cell->vertex(v1)));
              }
            double sum = 0;
            for (unsigned int d = 0; d < dim; ++d)
              sum += 1 / (extent[d] * extent[d]);
            const unsigned int k = cell->active_cell_index();
            estimate[k] =
              1 / (std::sqrt(sum) *
                   library[material_of_cell(cell)].reference_wave_speed());
            pinned[k] = (weight && weight(cell->center()) < 1.0) ||
                        (on_global_step &&
                         on_global_step(cell->center(), cell->diameter()));
            if (cell->is_locally_owned())
              smallest = std::min(smallest, estimate[k]);
          }
      smallest = Utilities::MPI::min(smallest, communicator);


      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      // The cells next to the overlap band (a vertex in common) stay on the
      // global step too: the ties on the band's outer faces may take their
      // shape functions.
      {
        DistVector band(dof_handler.locally_owned_dofs(),
                        relevant,
                        communicator);
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && weight &&
              weight(cell->center()) < 1.0)
            for (const unsigned int v : cell->vertex_indices())
              band(cell->vertex_dof_index(v, 0)) = 1;
        band.compress(VectorOperation::max);
        band.update_ghost_values();
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() || cell->is_ghost())
            for (const unsigned int v : cell->vertex_indices())
              if (band(cell->vertex_dof_index(v, 0)) > 0)
                pinned[cell->active_cell_index()] = 1;
      }

      // Each owned node takes the finest level of the cells around it
      // (owned and ghost cells hold all of them); the ghosts' levels come
      // from their owners.
      DistVector      levels(dof_handler.locally_owned_dofs(),
                        relevant,
                        communicator);
      const IndexSet &owned = dof_handler.locally_owned_dofs();
      for (const types::global_dof_index i : owned)
        levels(i) = max_level;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          {
            const unsigned int k = cell->active_cell_index();
            // 2^level estimates of the smallest fit into the cell's (with a
            // margin; Subdomain::setup() checks each level's stable step
            // by power iteration and widens it if needed).
            unsigned int level = 0;
            if (!pinned[k])
              {
                const unsigned int top = std::min(max_level, level_cap[k]);
                level                  = std::min(level_offset, top);
                while (level < top &&
                       std::ldexp(level_margin * smallest,
                                  level + 1 - level_offset) <= estimate[k])
                  ++level;
              }
            for (const unsigned int v : cell->vertex_indices())
              {
                const types::global_dof_index d0 = cell->vertex_dof_index(v, 0);
                if (owned.is_element(d0))
                  levels(d0) = std::min<double>(levels(d0), level);
              }
          }
      levels.update_ghost_values();
      node_level.assign(n_owned_nodes, 0);
      unsigned int top = 0;
      for (unsigned int k = 0; k < n_owned_nodes; ++k)
        {
          node_level[k] = static_cast<unsigned char>(
            levels(first_owned + types::global_dof_index(dim) * k));
          top = std::max<unsigned int>(top, node_level[k]);
        }
      top_level = Utilities::MPI::max(top, communicator);

      // A cell is evaluated whenever one of its nodes advances: on the
      // finest level of its nodes.
      std::vector<unsigned int> category(n_cells, 0);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            unsigned int level = max_level;
            for (const unsigned int v : cell->vertex_indices())
              level =
                std::min<unsigned int>(level,
                                       levels(cell->vertex_dof_index(v, 0)));
            category[cell->active_cell_index()] = level;
          }
      cell_level = category;
      return category;
    }



    template <int dim>
    double
    Subdomain<dim>::Implementation::largest_eigenvalue(
      const unsigned int   min_level,
      std::vector<double> *mode)
    {
      const unsigned int n = n_owned_nodes;
      std::vector<char>  free(n);
      for (unsigned int k = 0; k < n; ++k)
        free[k] = node_level[k] >= min_level;
      // A checkerboard on the node spacing, perturbed by the position (as
      // Model::max_eigenvalue_estimate()).
      DistVector z, f0, f1;
      matrix_free.initialize_dof_vector(z);
      matrix_free.initialize_dof_vector(f0);
      matrix_free.initialize_dof_vector(f1);
      double h_min = std::numeric_limits<double>::max();
      for (unsigned int k = 0; k < n; ++k)
        {
          long   parity = 0;
          double phase  = 1.0;
          for (unsigned int d = 0; d < dim; ++d)
            {
              parity += std::lround(node_position[k][d] / spacing[k]);
              phase += (7.1 + 3.3 * d) * node_position[k][d] / spacing[k];
            }
          for (unsigned int d = 0; d < dim; ++d)
            z.local_element(dim * k + d) =
              free[k] ? ((parity + d) % 2 == 0 ? 1.0 : -1.0) *
                          (1.0 + 0.1 * std::sin(phase + d))
                      : 0.0;
          h_min = std::min(h_min, spacing[k]);
        }
      h_min = Utilities::MPI::min(h_min, communicator);
      DistVector u;
      matrix_free.initialize_dof_vector(u);
      apply(u, f0, 0.0, true, numbers::invalid_unsigned_int);
      double lambda = 0;
      for (unsigned int it = 0; it < 40; ++it)
        {
          const double epsilon = 1e-7 * h_min / z.linfty_norm();
          u.equ(epsilon, z);
          apply(u, f1, 0.0, true, numbers::invalid_unsigned_int);
          double zKz = 0, zMz = 0;
          for (unsigned int k = 0; k < n; ++k)
            for (unsigned int d = 0; d < dim; ++d)
              {
                const unsigned int i = dim * k + d;
                const double       Kz =
                  -(f1.local_element(i) - f0.local_element(i)) / epsilon;
                zKz += z.local_element(i) * Kz;
                zMz += node_mass[k] * z.local_element(i) * z.local_element(i);
                z.local_element(i) = free[k] ? Kz / node_mass[k] : 0.0;
              }
          zKz = Utilities::MPI::sum(zKz, communicator);
          zMz = Utilities::MPI::sum(zMz, communicator);
          if (zMz > 0)
            lambda = std::max(lambda, zKz / zMz);
          const double norm = z.linfty_norm();
          if (!(norm > 0))
            break;
          z /= norm;
        }
      if (mode)
        {
          mode->assign(n, 0.0);
          for (unsigned int k = 0; k < n; ++k)
            for (unsigned int d = 0; d < dim; ++d)
              (*mode)[k] =
                std::max((*mode)[k], std::abs(z.local_element(dim * k + d)));
        }
      return lambda;
    }



    template <int dim>
    void
    Subdomain<dim>::Implementation::cap_levels(const std::vector<double> &mode,
                                               const unsigned int         level)
    {
      double largest = 0;
      for (const double m : mode)
        largest = std::max(largest, m);
      largest = Utilities::MPI::max(largest, communicator);
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      DistVector flag(dof_handler.locally_owned_dofs(), relevant, communicator);
      for (unsigned int k = 0; k < n_owned_nodes; ++k)
        if (mode[k] >= 0.25 * largest)
          flag(first_owned + types::global_dof_index(dim) * k) = 1;
      flag.update_ghost_values();
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          for (const unsigned int v : cell->vertex_indices())
            if (flag(cell->vertex_dof_index(v, 0)) > 0)
              {
                unsigned int &cap = level_cap[cell->active_cell_index()];
                cap               = std::min(cap, level);
              }
    }



    template <int dim>
    void
    Subdomain<dim>::Implementation::setup_level_runs()
    {
      const unsigned int n_batches = matrix_free.n_cell_batches();
      batch_level.assign(n_batches, 0);
      if (max_level > 0)
        for (unsigned int b = 0; b < n_batches; ++b)
          {
            batch_level[b] = matrix_free.get_cell_category(b);
            for (unsigned int l = 0;
                 l < matrix_free.n_active_entries_per_cell_batch(b);
                 ++l)
              AssertThrow(cell_level[matrix_free.get_cell_iterator(b, l)
                                       ->active_cell_index()] == batch_level[b],
                          ExcMessage(
                            "FE::Subdomain: a cell batch mixes subcycling "
                            "levels"));
          }
      level_runs.assign(top_level + 1, {});
      for (unsigned int E = 0; E <= top_level; ++E)
        for (unsigned int b = 0; b < n_batches; ++b)
          if (batch_level[b] <= E)
            {
              auto &runs = level_runs[E];
              if (!runs.empty() && runs.back()[1] == b &&
                  runs.back()[2] == batch_level[b])
                ++runs.back()[1];
              else
                runs.push_back({{b, b + 1, batch_level[b]}});
            }
      level_stored.assign(top_level + 1, 0.0);
    }



    template <int dim>
    void
    Subdomain<dim>::Implementation::setup_points(const WeightFunction &weight)
    {
      const unsigned int n_batches = matrix_free.n_cell_batches();
      const bool         weighted  = !point_weight.empty();
      // The Gauss points of full integration (a reduced MatrixFree holds
      // one point, which this evaluator cannot read).
      std::optional<FEEvaluation<dim, 1, 2, dim, double>> phi;
      if (!reduced())
        phi.emplace(matrix_free);
      for (unsigned int b = 0; b < n_batches; ++b)
        {
          if (phi)
            phi->reinit(b);
          const unsigned int n_filled =
            matrix_free.n_active_entries_per_cell_batch(b);
          for (unsigned int l = 0; l < n_filled; ++l)
            {
              const auto cell = matrix_free.get_cell_iterator(b, l);
              cell_of_lane[b * n_lanes + l] = cell->active_cell_index();
              lane_of_cell[cell->active_cell_index()] = b * n_lanes + l;
              const double h =
                std::pow(cell->measure(), 1.0 / dim); // reference size
              const double       alpha = weight ? weight(cell->center()) : 1.0;
              const unsigned int material = material_of_cell(cell);
              for (unsigned int q = 0; q < n_q; ++q)
                {
                  const std::size_t p =
                    (std::size_t(b) * n_q + q) * n_lanes + l;
                  characteristic_length[p] = h;
                  if (!point_material.empty())
                    point_material[p] = material;
                  if (weighted && !phi)
                    point_weight[p] = alpha;
                  else if (weighted)
                    {
                      Point<dim> x;
                      for (unsigned int d = 0; d < dim; ++d)
                        x[d] = phi->quadrature_point(q)[d][l];
                      point_weight[p] = alpha * volume_factor(x);
                    }
                }
            }
        }
    }



    template <int dim>
    void
    Subdomain<dim>::Implementation::setup_reduced()
    {
      const unsigned int     n_batches = matrix_free.n_cell_batches();
      const std::size_t      n_cells   = std::size_t(n_batches) * n_lanes;
      constexpr unsigned int nv        = n_vertices;
      cell_volume.assign(n_cells, 0.0);
      mean_gradient.clear();
      affine_map.assign(n_cells * dim * dim, 0.0);
      general_index.assign(n_cells, -1);
      if (axisymmetric())
        hoop_shape.assign(n_cells * nv, 0.0);
      hourglass_moment.clear();
      cell_dof_index.assign(n_cells * nv, 0);
      const auto                          &partitioner = *src.get_partitioner();
      std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
      hourglass_factor.assign(n_cells, 0.0);
      if (parameters.hourglass == Parameters::Hourglass::viscous)
        hourglass_q.assign(n_cells * n_modes * dim, 0.0);
      hourglass_stored = hourglass_dissipated = 0;

      // The density and p-wave speed of each virgin material.
      std::vector<double> rho_of(library.size()), c_p_of(library.size());
      for (unsigned int k = 0; k < library.size(); ++k)
        {
          rho_of[k] = library[k].reference_density();
          c_p_of[k] = library[k].reference_wave_speed();
        }
      const double kappa = parameters.hourglass_coefficient;

      constexpr auto h = hourglass_base();

      // FE_Q(1) numbers its shape functions as the cell's vertices, which
      // deal.II orders lexicographically, as FEEvaluation's dofs are.
      const FE_Q<dim> scalar(1);
      FEValues<dim>   values(mapping,
                           scalar,
                           QGauss<dim>(2),
                           update_values | update_gradients |
                             update_JxW_values | update_quadrature_points);
      for (unsigned int b = 0; b < n_batches; ++b)
        for (unsigned int l = 0;
             l < matrix_free.n_active_entries_per_cell_batch(b);
             ++l)
          {
            const std::size_t bl   = std::size_t(b) * n_lanes + l;
            const auto        cell = matrix_free.get_cell_iterator(b, l);
            values.reinit(typename Triangulation<dim>::cell_iterator(
              &triangulation, cell->level(), cell->index()));
            // The gather and scatter read the dofs of a vertex together.
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const auto [c, v] = fe.system_to_component_index(i);
                if (c == 0)
                  cell_dof_index[bl * nv + v] =
                    partitioner.global_to_local(dofs[i]);
              }
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const auto [c, v] = fe.system_to_component_index(i);
                AssertThrow(partitioner.global_to_local(dofs[i]) ==
                              cell_dof_index[bl * nv + v] + c,
                            ExcMessage("FE::Subdomain: the local dofs of a "
                                       "vertex are not contiguous"));
              }
            double V           = 0;
            double B[nv * dim] = {}, hX[n_modes * dim] = {};
            for (unsigned int q = 0; q < values.n_quadrature_points; ++q)
              {
                const Point<dim> &x  = values.quadrature_point(q);
                const double      dV = values.JxW(q) * volume_factor(x);
                V += dV;
                for (unsigned int I = 0; I < nv; ++I)
                  {
                    for (unsigned int c = 0; c < dim; ++c)
                      B[I * dim + c] += values.shape_grad(I, q)[c] * dV;
                    if (axisymmetric())
                      hoop_shape[bl * nv + I] +=
                        values.shape_value(I, q) / x[0] * dV;
                  }
              }
            cell_volume[bl] = V;
            double B_norm   = 0;
            for (unsigned int i = 0; i < nv * dim; ++i)
              {
                B[i] /= V;
                B_norm += B[i] * B[i];
              }
            if (axisymmetric())
              for (unsigned int I = 0; I < nv; ++I)
                hoop_shape[bl * nv + I] /= V;
            // gamma_aI = h_aI - hX_a . B_I is zero on every linear field,
            // so the hourglass forces leave the patch test exact on any
            // cell shape.
            for (unsigned int a = 0; a < n_modes; ++a)
              for (unsigned int J = 0; J < nv; ++J)
                for (unsigned int c = 0; c < dim; ++c)
                  hX[a * dim + c] += h[a][J] * cell->vertex(J)[c];
            // Affine if B_I = K s_I for K = sum_I B_I (x) s_I / 2^dim (the
            // s_I are orthogonal: sum_I s_I (x) s_I = 2^dim) and hX = 0, to
            // round-off. Axisymmetric cells are not: the 2 pi r weight tilts
            // B.
            double *K = affine_map.data() + bl * dim * dim;
            for (unsigned int I = 0; I < nv; ++I)
              for (unsigned int c = 0; c < dim; ++c)
                for (unsigned int d = 0; d < dim; ++d)
                  K[c * dim + d] += B[I * dim + c] * sign(I, d) / nv;
            const double size   = std::pow(cell->measure(), 1.0 / dim);
            bool         affine = true;
            for (unsigned int I = 0; I < nv; ++I)
              for (unsigned int c = 0; c < dim; ++c)
                {
                  double KsI = 0;
                  for (unsigned int d = 0; d < dim; ++d)
                    KsI += K[c * dim + d] * sign(I, d);
                  affine = affine && std::abs(KsI - B[I * dim + c]) <
                                       1e-12 * std::sqrt(B_norm);
                }
            for (unsigned int i = 0; i < n_modes * dim; ++i)
              affine = affine && std::abs(hX[i]) < 1e-12 * size;
            if (affine)
              general_index[bl] = -1;
            else
              {
                general_index[bl] = mean_gradient.size() / (nv * dim);
                mean_gradient.insert(mean_gradient.end(), B, B + nv * dim);
                hourglass_moment.insert(hourglass_moment.end(),
                                        hX,
                                        hX + n_modes * dim);
              }
            // Stiffness: kappa times the p-wave part of a cube's fully
            // integrated stiffness in a mode (2/3 (lambda + 2 mu) a delta^2
            // for u_x = delta xi eta on a cube of side a, whose q is
            // 2^dim delta). Viscous: kappa rho c_p V / (4 h).
            const double rho = rho_of[material_of(bl)];
            const double c_p = c_p_of[material_of(bl)];
            hourglass_factor[bl] =
              parameters.hourglass == Parameters::Hourglass::stiffness
                ? kappa * rho * c_p * c_p * V * B_norm / (3.0 * dim * nv)
                : kappa * rho * c_p * V /
                    (4.0 * std::pow(cell->measure(), 1.0 / dim));
          }
      mean_gradient.shrink_to_fit();
      hourglass_moment.shrink_to_fit();
    }



    template <int dim>
    bool
    Subdomain<dim>::Implementation::update_points(Material::Tensor2   *Fc,
                                                  Material::Tensor2   *Pc,
                                                  const std::size_t    p0,
                                                  const unsigned int   n,
                                                  const double         dt,
                                                  const bool           probe,
                                                  std::vector<double> &scratch)
    {
      Material::PointBatch batch;
      batch.n                     = n;
      batch.F                     = Fc;
      batch.F_old                 = F.data() + p0;
      batch.dt                    = dt;
      batch.characteristic_length = characteristic_length.data() + p0;
      batch.P                     = Pc;
      if (probe)
        {
          std::copy(state.begin() + p0 * n_state,
                    state.begin() + (p0 + n) * n_state,
                    scratch.begin());
          batch.state = scratch.data();
        }
      else
        batch.state = state.data() + p0 * n_state;
      try
        {
          thread_local std::vector<double> packed;
          library.update(batch,
                         point_material.empty() ? nullptr
                                                : point_material.data() + p0,
                         packed);
          return true;
        }
      catch (const std::exception &e)
        {
          // Point p is lane p % L of batch p / (n_q L); empty lanes have
          // no cell.
          const unsigned int L        = n_lanes;
          const auto         has_cell = [&](const std::size_t p) {
            return cell_of_lane[(p / (n_q * L)) * L + p % L] >= 0;
          };
          unsigned int worst = 0;
          for (unsigned int i = 1; i < n; ++i)
            if (has_cell(p0 + i) &&
                (!has_cell(p0 + worst) ||
                 determinant(Fc[i]) < determinant(Fc[worst])))
              worst = i;
          const std::size_t  p = p0 + worst;
          std::ostringstream s;
          s << "material update failed in FE cell at "
            << matrix_free.get_cell_iterator(p / (n_q * L), p % L)->center()
            << " (det F = " << determinant(Fc[worst]) << "): " << e.what();
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (failure.empty())
            failure = s.str();
          return false;
        }
    }



    template <int dim>
    bool
    Subdomain<dim>::Implementation::reduced_cells(
      DistVector                                  &out,
      const DistVector                            &in,
      const std::pair<unsigned int, unsigned int> &range,
      const double                                 dt,
      const bool                                   probe,
      double                                      &stored,
      double                                      &dissipated)
    {
      constexpr unsigned int nv       = n_vertices;
      constexpr unsigned int n_dofs   = dim * nv;
      constexpr auto         h        = hourglass_base();
      const unsigned int     L        = n_lanes;
      const bool             weighted = !point_weight.empty();
      const bool             axisym   = axisymmetric();
      const bool             viscous =
        parameters.hourglass == Parameters::Hourglass::viscous;
      // Cell batches per material call: one point per cell would otherwise
      // be one call per cell.
      constexpr unsigned int chunk     = 16;
      constexpr unsigned int max_lanes = 16;
      AssertThrow(L <= max_lanes, ExcInternalError());
      const double *const                              u_in  = in.begin();
      double *const                                    f_out = out.begin();
      std::array<Material::Tensor2, chunk * max_lanes> Fc, Pc;
      std::vector<double>                              u(chunk * n_dofs * L);
      std::vector<double> scratch(probe ? chunk * L * n_state : 0);
      bool                ok = true;
      // Local sums (a reference would be stored at every addition).
      double stored_here = 0, dissipated_here = 0;
      for (unsigned int b0 = range.first; b0 < range.second; b0 += chunk)
        {
          const unsigned int nb = std::min(chunk, range.second - b0);
          const std::size_t  p0 = std::size_t(b0) * L;
          // Gather: the nodal displacements and F at the one point.
          for (unsigned int j = 0; j < nb; ++j)
            {
              const unsigned int n_filled =
                matrix_free.n_active_entries_per_cell_batch(b0 + j);
              for (unsigned int l = 0; l < L; ++l)
                {
                  Material::Tensor2 &Fq = Fc[j * L + l];
                  Fq                    = unit_symmetric_tensor<3>();
                  if (l >= n_filled)
                    continue;
                  const std::size_t bl = p0 + j * L + l;
                  // [c nv + I], the order of FEEvaluation's dof values.
                  double *ul = u.data() + (j * L + l) * n_dofs;
                  for (unsigned int I = 0; I < nv; ++I)
                    {
                      const double *uI = u_in + cell_dof_index[bl * nv + I];
                      for (unsigned int a = 0; a < dim; ++a)
                        ul[a * nv + I] = uI[a];
                    }
                  const int g = general_index[bl];
                  if (g < 0)
                    {
                      // Affine: grad u = (sum_I u_I (x) s_I) K^T.
                      const double *K = affine_map.data() + bl * dim * dim;
                      for (unsigned int a = 0; a < dim; ++a)
                        {
                          double G[dim] = {};
                          for (unsigned int I = 0; I < nv; ++I)
                            for (unsigned int d = 0; d < dim; ++d)
                              G[d] += sign(I, d) * ul[a * nv + I];
                          for (unsigned int c = 0; c < dim; ++c)
                            for (unsigned int d = 0; d < dim; ++d)
                              Fq[a][c] += G[d] * K[c * dim + d];
                        }
                    }
                  else
                    {
                      const double *B = mean_gradient.data() + g * n_dofs;
                      for (unsigned int a = 0; a < dim; ++a)
                        for (unsigned int I = 0; I < nv; ++I)
                          for (unsigned int c = 0; c < dim; ++c)
                            Fq[a][c] += ul[a * nv + I] * B[I * dim + c];
                    }
                  if (axisym)
                    for (unsigned int I = 0; I < nv; ++I)
                      Fq[2][2] += ul[I] * hoop_shape[bl * nv + I];
                }
            }
          const unsigned int n_points = nb * L;
          if (!update_points(
                Fc.data(), Pc.data(), p0, n_points, dt, probe, scratch))
            {
              ok = false;
              continue;
            }
          // Scatter: the forces of the stress and of the hourglass modes.
          for (unsigned int j = 0; j < nb; ++j)
            {
              const unsigned int n_filled =
                matrix_free.n_active_entries_per_cell_batch(b0 + j);
              for (unsigned int l = 0; l < n_filled; ++l)
                {
                  double            f[n_dofs];
                  const std::size_t bl = p0 + j * L + l;
                  {
                    const double *ul = u.data() + (j * L + l) * n_dofs;
                    const double  w  = weighted ? point_weight[bl] : 1.0;
                    const double  wV = w * cell_volume[bl];
                    const int     g  = general_index[bl];
                    const double *B =
                      g < 0 ? nullptr : mean_gradient.data() + g * n_dofs;
                    const auto &Pq = Pc[j * L + l];
                    const auto &Fq = Fc[j * L + l];
                    // The hourglass displacements q_a = sum_I gamma_aI u_I
                    // = sum_I h_aI u_I - (F - I) hX_a, and their forces
                    // -Q_a gamma_aI with Q_a = k q_a (stiffness) or
                    // c dq_a/dt (viscous, the rate over the last step, as
                    // the loop's other viscous forces). The B part of
                    // gamma joins the stress: f_I = -(w V P - R) B_I -
                    // sum_a Q_a h_aI with R = sum_a Q_a (x) hX_a. An
                    // affine cell has hX = 0, so gamma = h and R = 0.
                    const double  k = w * hourglass_factor[bl];
                    const double *hX =
                      g < 0 ? nullptr
                            : hourglass_moment.data() + g * n_modes * dim;
                    double Q[n_modes][dim];
                    double R[dim][dim] = {};
                    for (unsigned int m = 0; m < n_modes; ++m)
                      for (unsigned int a = 0; a < dim; ++a)
                        {
                          double q = 0;
                          for (unsigned int I = 0; I < nv; ++I)
                            q += h[m][I] * ul[a * nv + I];
                          if (hX)
                            for (unsigned int c = 0; c < dim; ++c)
                              q -= (Fq[a][c] - (a == c)) * hX[m * dim + c];
                          if (viscous)
                            {
                              double &q_old =
                                hourglass_q[(bl * n_modes + m) * dim + a];
                              Q[m][a] = 0;
                              if (dt > 0)
                                {
                                  const double rate = (q - q_old) / dt;
                                  Q[m][a]           = k * rate;
                                  if (!probe)
                                    dissipated_here += Q[m][a] * rate * dt;
                                }
                              if (!probe)
                                q_old = q;
                            }
                          else
                            {
                              Q[m][a] = k * q;
                              stored_here += 0.5 * Q[m][a] * q;
                            }
                          if (hX)
                            for (unsigned int c = 0; c < dim; ++c)
                              R[a][c] += Q[m][a] * hX[m * dim + c];
                        }
                    const double *K = affine_map.data() + bl * dim * dim;
                    for (unsigned int a = 0; a < dim; ++a)
                      {
                        double S[dim];
                        for (unsigned int c = 0; c < dim; ++c)
                          S[c] = wV * Pq[a][c] - R[a][c];
                        // Affine: S B_I = (S K) s_I.
                        double T[dim] = {};
                        if (!B)
                          for (unsigned int d = 0; d < dim; ++d)
                            for (unsigned int c = 0; c < dim; ++c)
                              T[d] += S[c] * K[c * dim + d];
                        for (unsigned int I = 0; I < nv; ++I)
                          {
                            double fI = 0;
                            if (B)
                              for (unsigned int c = 0; c < dim; ++c)
                                fI -= S[c] * B[I * dim + c];
                            else
                              for (unsigned int d = 0; d < dim; ++d)
                                fI -= T[d] * sign(I, d);
                            for (unsigned int m = 0; m < n_modes; ++m)
                              fI -= Q[m][a] * h[m][I];
                            f[a * nv + I] = fI;
                          }
                      }
                    if (axisym)
                      for (unsigned int I = 0; I < nv; ++I)
                        f[I] -= wV * Pq[2][2] * hoop_shape[bl * nv + I];
                  }
                  for (unsigned int I = 0; I < nv; ++I)
                    {
                      double *fI = f_out + cell_dof_index[bl * nv + I];
                      for (unsigned int a = 0; a < dim; ++a)
                        fI[a] += f[a * nv + I];
                    }
                }
            }
          if (!probe)
            {
              std::copy(Fc.begin(), Fc.begin() + n_points, F.begin() + p0);
              std::copy(Pc.begin(), Pc.begin() + n_points, P.begin() + p0);
            }
        }
      stored += stored_here;
      dissipated += dissipated_here;
      return ok;
    }



    template <int dim>
    void
    Subdomain<dim>::Implementation::apply(const DistVector  &src,
                                          DistVector        &dst,
                                          const double       dt,
                                          const bool         probe,
                                          const unsigned int level)
    {
      dt_now    = dt;
      probe_now = probe;
      failure.clear();
      const bool         axisym   = axisymmetric();
      const bool         weighted = !point_weight.empty();
      const unsigned int L        = n_lanes;
      const auto         flags =
        axisym ? (EvaluationFlags::gradients | EvaluationFlags::values)
                       : EvaluationFlags::gradients;

      auto cells = [&](const MatrixFree<dim, double>               &mf,
                       DistVector                                  &out,
                       const DistVector                            &in,
                       const std::pair<unsigned int, unsigned int> &range,
                       const double                                 dt) {
        FEEvaluation<dim, 1, 2, dim, double> phi(mf);
        constexpr unsigned int               max_points = 8 * 16;
        Material::Tensor2                    Fc[max_points], Pc[max_points];
        std::vector<double> scratch(probe ? max_points * n_state : 0);
        for (unsigned int b = range.first; b < range.second; ++b)
          {
            phi.reinit(b);
            phi.gather_evaluate(in, flags);
            const unsigned int n_filled = mf.n_active_entries_per_cell_batch(b);
            const std::size_t  p0       = std::size_t(b) * n_q * L;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                const auto         grad = phi.get_gradient(q);
                Tensor<1, dim, VA> value;
                if (axisym)
                  value = phi.get_value(q);
                for (unsigned int l = 0; l < L; ++l)
                  {
                    Material::Tensor2 &Fq = Fc[q * L + l];
                    Fq                    = unit_symmetric_tensor<3>();
                    if (l >= n_filled)
                      continue;
                    for (unsigned int a = 0; a < dim; ++a)
                      for (unsigned int c = 0; c < dim; ++c)
                        Fq[a][c] += grad[a][c][l];
                    if (axisym)
                      Fq[2][2] =
                        1.0 + value[0][l] / phi.quadrature_point(q)[0][l];
                  }
              }
            if (!update_points(Fc, Pc, p0, n_q * L, dt, probe, scratch))
              continue;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                Tensor<1, dim, Tensor<1, dim, VA>> flux;
                Tensor<1, dim, VA>                 hoop;
                for (unsigned int l = 0; l < n_filled; ++l)
                  {
                    const std::size_t p  = p0 + q * L + l;
                    const double      w  = weighted ? point_weight[p] : 1.0;
                    const auto       &Pq = Pc[q * L + l];
                    for (unsigned int a = 0; a < dim; ++a)
                      for (unsigned int c = 0; c < dim; ++c)
                        flux[a][c][l] = -w * Pq[a][c];
                    if (axisym)
                      hoop[0][l] =
                        -w * Pq[2][2] / phi.quadrature_point(q)[0][l];
                  }
                phi.submit_gradient(flux, q);
                if (axisym)
                  phi.submit_value(hoop, q);
              }
            phi.integrate_scatter(flags, out);
            if (!probe)
              {
                std::copy(Fc, Fc + n_q * L, F.begin() + p0);
                std::copy(Pc, Pc + n_q * L, P.begin() + p0);
              }
          }
      };
      auto cell_operation =
        [&](const MatrixFree<dim, double>               &mf,
            DistVector                                  &out,
            const DistVector                            &in,
            const std::pair<unsigned int, unsigned int> &range) {
          cells(mf, out, in, range, dt);
        };
      // The batches of the levels that advance now (all without
      // subcycling), in runs of one level each.
      const unsigned int E         = std::min(level, top_level);
      const auto        &runs      = level_runs[E];
      unsigned int       n_batches = 0;
      for (const auto &run : runs)
        n_batches += run[1] - run[0];
      const unsigned int n_levels = top_level + 1;
      const unsigned int n_blocks =
        std::max(reduced() || max_level > 0 ? 1u : 0u,
                 std::min(force_blocks, n_batches));
      if (reduced())
        block_hourglass.assign(std::size_t(n_blocks) * n_levels, {{0.0, 0.0}});
      if (n_blocks <= 1 && !reduced() && max_level == 0)
        matrix_free.template cell_loop<DistVector, DistVector>(cell_operation,
                                                               dst,
                                                               src,
                                                               true);
      else
        {
          // The cell loop in fixed contiguous blocks on the threads, each
          // into its own buffer (owned and ghost entries), added in block
          // order, then the ghosts' contributions sent to their owners.
          src.update_ghost_values();
          block_dst.resize(n_blocks);
          for (auto &b : block_dst)
            if (b.size() != dst.size())
              matrix_free.initialize_dof_vector(b);
          tbb::parallel_for(
            tbb::blocked_range<unsigned int>(0, n_blocks, 1),
            [&](const tbb::blocked_range<unsigned int> &range) {
              for (unsigned int k = range.begin(); k < range.end(); ++k)
                {
                  DistVector        &out = block_dst[k];
                  const unsigned int n_local =
                    out.locally_owned_size() +
                    out.get_partitioner()->n_ghost_indices();
                  std::fill(out.begin(), out.begin() + n_local, 0.0);
                  // Block k: positions [first, last) of the runs' batches
                  // one after the other; a level's cells over 2^level dt.
                  const unsigned int first =
                    (std::uint64_t(n_batches) * k) / n_blocks;
                  const unsigned int last =
                    (std::uint64_t(n_batches) * (k + 1)) / n_blocks;
                  unsigned int offset = 0;
                  for (const auto &run : runs)
                    {
                      const unsigned int length = run[1] - run[0];
                      const unsigned int lo     = std::max(first, offset);
                      const unsigned int hi = std::min(last, offset + length);
                      if (lo < hi)
                        {
                          const std::pair<unsigned int, unsigned int> range(
                            run[0] + lo - offset, run[0] + hi - offset);
                          const double dt_run = std::ldexp(dt, run[2]);
                          if (reduced())
                            {
                              auto &e =
                                block_hourglass[std::size_t(k) * n_levels +
                                                run[2]];
                              reduced_cells(
                                out, src, range, dt_run, probe, e[0], e[1]);
                            }
                          else
                            cells(matrix_free, out, src, range, dt_run);
                        }
                      offset += length;
                    }
                }
            });
          const unsigned int n_local =
            dst.locally_owned_size() + dst.get_partitioner()->n_ghost_indices();
          double *d = dst.begin();
          std::copy(block_dst[0].begin(), block_dst[0].begin() + n_local, d);
          for (unsigned int k = 1; k < n_blocks; ++k)
            {
              const double *b = block_dst[k].begin();
              for (unsigned int i = 0; i < n_local; ++i)
                d[i] += b[i];
            }
          dst.compress(VectorOperation::add);
          src.zero_out_ghost_values();
        }
      if (reduced() && !probe)
        {
          // In block order, so the energies do not depend on the threads;
          // the levels that did not advance keep their stored energy.
          for (unsigned int l = 0; l <= E; ++l)
            level_stored[l] = 0;
          for (unsigned int k = 0; k < n_blocks; ++k)
            for (unsigned int l = 0; l <= E; ++l)
              {
                const auto &e = block_hourglass[std::size_t(k) * n_levels + l];
                level_stored[l] += e[0];
                hourglass_dissipated += e[1];
              }
          hourglass_stored = 0;
          for (const double e : level_stored)
            hourglass_stored += e;
        }
      const std::string message =
        Utilities::MPI::max(failure.empty() ? 0 : 1, communicator) > 0
          ? (failure.empty() ? std::string("material update failed on another "
                                           "rank")
                             : failure)
          : std::string();
      if (!message.empty())
        throw std::runtime_error(message);
    }



    template <int dim>
    Subdomain<dim>::Subdomain(const Idealization       idealization,
                              const Material::Library &materials,
                              const MPI_Comm           communicator,
                              const unsigned int       force_blocks,
                              const Parameters        &parameters)
      : impl(std::make_unique<Implementation>(idealization,
                                              materials,
                                              communicator,
                                              force_blocks,
                                              parameters))
    {}



    template <int dim>
    Subdomain<dim>::~Subdomain() = default;



    template <int dim>
    void
    Subdomain<dim>::set_zone(std::function<bool(const Point<dim> &)> in_zone)
    {
      impl->in_zone = std::move(in_zone);
    }



    template <int dim>
    const Material::Library &
    Subdomain<dim>::materials() const
    {
      return impl->library;
    }



    template <int dim>
    std::vector<unsigned int>
    Subdomain<dim>::material_counts() const
    {
      const Implementation     &d = *impl;
      std::vector<unsigned int> count(d.library.size(), 0);
      // One point of each cell: its first.
      const unsigned int L = d.n_lanes;
      for (std::size_t bl = 0; bl < d.cell_of_lane.size(); ++bl)
        if (d.cell_of_lane[bl] >= 0)
          ++count[d.material_of((bl / L) * d.n_q * L + bl % L)];
      for (unsigned int &c : count)
        c = Utilities::MPI::sum(c, d.communicator);
      return count;
    }



    template <int dim>
    void
    Subdomain<dim>::setup(const Triangulation<dim, dim> &mesh,
                          const WeightFunction          &weight)
    {
      Implementation &d = *impl;
      d.level_margin    = 1.05;
      d.level_offset    = 0;
      d.level_cap.assign(mesh.n_active_cells(), d.max_level);
      d.setup(mesh, weight);
      // Subcycling: the nodes of level l advance by 2^l times a step that
      // is at most the stable step of all nodes; so their own stable step
      // (the finer nodes held) must be at least 2^l times that (with the
      // 0.8 of power iterations approaching from below). The cells'
      // estimates miss it at some shapes; the mode that breaks it is
      // local, so the cells under it go down a level and the levels are
      // made again (up to 12 times; then from a wider margin).
      if (d.max_level == 0)
        return;
      // A far field coarser than the particles: the global step is theirs,
      // and the far field's finest cells can take 2^j of it.
      const double lambda_fe = d.largest_eigenvalue(0);
      const double lambda_0  = std::max(lambda_fe, d.reference_eigenvalue);
      unsigned int j         = 0;
      while (j < d.max_level &&
             std::ldexp(lambda_fe, 2 * (j + 1)) <= 0.95 * lambda_0)
        ++j;
      if (j > 0)
        {
          d.level_offset = j;
          d.setup(mesh, weight);
        }
      for (unsigned int attempt = 0; d.top_level > 0; ++attempt)
        {
          std::vector<double> mode;
          unsigned int        failing = 0;
          for (unsigned int l = 1; l <= d.top_level && failing == 0; ++l)
            if (d.largest_eigenvalue(l, &mode) * std::ldexp(1.0, 2 * l) >
                0.8 * lambda_0)
              failing = l;
          if (failing == 0)
            break;
          if (attempt < 12)
            d.cap_levels(mode, failing - 1);
          else if (attempt < 24)
            d.level_margin *= 1.2;
          else
            d.max_level = 0;
          d.setup(mesh, weight);
        }
    }



    template <int dim>
    unsigned int
    Subdomain<dim>::n_nodes() const
    {
      return impl->n_owned_nodes;
    }



    template <int dim>
    std::size_t
    Subdomain<dim>::n_global_nodes() const
    {
      return impl->dof_handler.n_dofs() / dim;
    }



    template <int dim>
    std::size_t
    Subdomain<dim>::n_global_cells() const
    {
      return impl->triangulation.n_global_active_cells();
    }



    template <int dim>
    unsigned int
    Subdomain<dim>::n_locally_owned_cells() const
    {
      return impl->triangulation.n_locally_owned_active_cells();
    }



    template <int dim>
    const std::vector<Point<dim>> &
    Subdomain<dim>::node_positions() const
    {
      return impl->node_position;
    }



    template <int dim>
    const std::vector<double> &
    Subdomain<dim>::mass() const
    {
      return impl->node_mass;
    }



    template <int dim>
    const std::vector<double> &
    Subdomain<dim>::node_spacing() const
    {
      return impl->spacing;
    }



    template <int dim>
    void
    Subdomain<dim>::compute_forces(const Tensor<1, dim> *u,
                                   const double          dt,
                                   Tensor<1, dim>       *force,
                                   const bool            probe,
                                   const unsigned int    level)
    {
      const std::size_t n_bytes =
        sizeof(double) * std::size_t(dim) * impl->n_owned_nodes;
      static_assert(sizeof(Tensor<1, dim>) == dim * sizeof(double),
                    "nodal vectors are viewed as dof vectors");
      if (n_bytes > 0)
        std::memcpy(impl->src.begin(), u, n_bytes);
      impl->apply(impl->src, impl->dst, dt, probe, level);
      if (level >= impl->top_level)
        {
          if (n_bytes > 0)
            std::memcpy(force, impl->dst.begin(), n_bytes);
        }
      else
        // The nodes that advance now; the others' forces are partial sums.
        for (unsigned int k = 0; k < impl->n_owned_nodes; ++k)
          if (impl->node_level[k] <= level)
            for (unsigned int d = 0; d < dim; ++d)
              force[k][d] = impl->dst.local_element(dim * k + d);
    }



    template <int dim>
    void
    Subdomain<dim>::set_subcycling(
      const unsigned int                              max_level,
      std::function<bool(const Point<dim> &, double)> on_global_step,
      const double                                    reference_eigenvalue)
    {
      impl->max_level            = max_level;
      impl->on_global_step       = std::move(on_global_step);
      impl->reference_eigenvalue = reference_eigenvalue;
    }



    template <int dim>
    const std::vector<unsigned char> &
    Subdomain<dim>::node_levels() const
    {
      return impl->node_level;
    }



    template <int dim>
    unsigned int
    Subdomain<dim>::top_level() const
    {
      return impl->top_level;
    }



    template <int dim>
    std::vector<std::size_t>
    Subdomain<dim>::cells_per_level() const
    {
      const Implementation &d = *impl;
      std::vector<double>   count(d.top_level + 1, 0);
      for (unsigned int b = 0; b < d.batch_level.size(); ++b)
        count[d.batch_level[b]] +=
          d.matrix_free.n_active_entries_per_cell_batch(b);
      std::vector<double> total(count.size());
      Utilities::MPI::sum(ArrayView<const double>(count.data(), count.size()),
                          d.communicator,
                          ArrayView<double>(total.data(), total.size()));
      return std::vector<std::size_t>(total.begin(), total.end());
    }



    template <int dim>
    double
    Subdomain<dim>::max_strength_ratio(const Material::Interface &material,
                                       Point<dim>                &where) const
    {
      double             largest = -std::numeric_limits<double>::infinity();
      std::size_t        at      = 0;
      const unsigned int L       = impl->n_lanes;
      const std::size_t  n_lanes = impl->F.size() / impl->n_q;
      for (std::size_t bl = 0; bl < n_lanes; ++bl)
        {
          if (impl->cell_of_lane[bl] < 0)
            continue;
          const std::size_t b = bl / L, l = bl % L;
          // The far field proper: not the overlap band (alpha < 1), whose
          // load the particles share.
          if (impl->cell_weight &&
              impl->cell_weight(
                impl->matrix_free.get_cell_iterator(b, l)->center()) < 1.0)
            continue;
          for (unsigned int q = 0; q < impl->n_q; ++q)
            {
              const std::size_t p = (b * impl->n_q + q) * L + l;
              const double      r = material.strength_ratio(impl->F[p]);
              if (!std::isnan(r) && r > largest)
                {
                  largest = r;
                  at      = p;
                }
            }
        }
      Point<dim> here;
      if (largest > -std::numeric_limits<double>::infinity())
        here =
          impl->matrix_free.get_cell_iterator(at / (impl->n_q * L), at % L)
            ->center();
      const auto global =
        Utilities::MPI::min_max_avg(largest, impl->communicator);
      where =
        Utilities::MPI::broadcast(impl->communicator, here, global.max_index);
      return global.max > -std::numeric_limits<double>::infinity()
               ? global.max
               : std::numeric_limits<double>::quiet_NaN();
    }



    template <int dim>
    double
    Subdomain<dim>::max_wave_speed(Point<dim> *where) const
    {
      double             c       = 0;
      std::size_t        fastest = 0;
      const unsigned int L       = impl->n_lanes;
      for (std::size_t p = 0; p < impl->F.size(); ++p)
        if (impl->cell_of_lane[(p / (impl->n_q * L)) * L + p % L] >= 0)
          {
            const double c_p = impl->library[impl->material_of(p)].wave_speed(
              impl->F[p], impl->state.data() + p * impl->n_state);
            if (c_p > c)
              {
                c       = c_p;
                fastest = p;
              }
          }
      if (where != nullptr && c > 0)
        *where = impl->matrix_free
                   .get_cell_iterator(fastest / (impl->n_q * L), fastest % L)
                   ->center();
      return Utilities::MPI::max(c, impl->communicator);
    }



    template <int dim>
    double
    Subdomain<dim>::total_volume() const
    {
      return impl->volume;
    }



    template <int dim>
    double
    Subdomain<dim>::integrate_state(const std::vector<int> &slot) const
    {
      const Implementation &d = *impl;
      AssertDimension(slot.size(), d.library.size());
      // The state variable of point p, 0 where its material has none.
      const auto value = [&](const std::size_t p) {
        const int component = slot[d.material_of(p)];
        return component >= 0 ? d.state[p * d.n_state + component] : 0.0;
      };
      const bool         weighted = !d.point_weight.empty();
      const unsigned int L        = d.n_lanes;
      double             sum      = 0;
      if (d.reduced())
        {
          // One point per cell; its weight is the cell volume.
          for (std::size_t bl = 0; bl < d.cell_volume.size(); ++bl)
            if (d.cell_of_lane[bl] >= 0)
              sum += d.cell_volume[bl] * (weighted ? d.point_weight[bl] : 1.0) *
                     value(bl);
          return Utilities::MPI::sum(sum, d.communicator);
        }
      FEEvaluation<dim, 1, 2, dim, double> phi(d.matrix_free);
      for (unsigned int b = 0; b < d.matrix_free.n_cell_batches(); ++b)
        {
          phi.reinit(b);
          const unsigned int n_filled =
            d.matrix_free.n_active_entries_per_cell_batch(b);
          const std::size_t p0 = std::size_t(b) * d.n_q * L;
          for (unsigned int q = 0; q < d.n_q; ++q)
            {
              const auto JxW = phi.JxW(q);
              for (unsigned int l = 0; l < n_filled; ++l)
                {
                  const std::size_t p = p0 + q * L + l;
                  sum +=
                    JxW[l] * (weighted ? d.point_weight[p] : 1.0) * value(p);
                }
            }
        }
      return Utilities::MPI::sum(sum, d.communicator);
    }



    template <int dim>
    std::set<unsigned int>
    Subdomain<dim>::boundary_ids() const
    {
      return impl->boundary_id_set;
    }



    template <int dim>
    std::vector<std::pair<unsigned int, Tensor<1, dim>>>
    Subdomain<dim>::boundary_nodes(const unsigned int id) const
    {
      std::vector<std::pair<unsigned int, Tensor<1, dim>>> result;
      std::vector<bool> seen(impl->n_owned_nodes, false);
      const IndexSet    owned = impl->dof_handler.locally_owned_dofs();
      FEFaceValues<dim> face_values(impl->mapping,
                                    impl->fe,
                                    QGauss<dim - 1>(1),
                                    update_normal_vectors);
      for (const auto &cell : impl->dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == id)
              {
                face_values.reinit(cell, f);
                const Tensor<1, dim> normal = face_values.normal_vector(0);
                for (unsigned int v = 0; v < cell->face(f)->n_vertices(); ++v)
                  {
                    const auto d0 = cell->face(f)->vertex_dof_index(v, 0);
                    if (!owned.is_element(d0))
                      continue;
                    const unsigned int k = (d0 - impl->first_owned) / dim;
                    if (!seen[k])
                      {
                        seen[k] = true;
                        result.emplace_back(k, normal);
                      }
                  }
              }
      return result;
    }



    template <int dim>
    std::vector<std::pair<unsigned int, Tensor<1, dim>>>
    Subdomain<dim>::unit_pressure_load(
      const std::vector<unsigned int> &ids) const
    {
      typename Implementation::DistVector load;
      impl->matrix_free.initialize_dof_vector(load);
      FEFaceValues<dim>                    face_values(impl->mapping,
                                    impl->fe,
                                    QGauss<dim - 1>(2),
                                    update_values | update_normal_vectors |
                                      update_JxW_values |
                                      update_quadrature_points);
      std::vector<types::global_dof_index> dofs(impl->fe.n_dofs_per_cell());
      for (const auto &cell : impl->dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                std::find(ids.begin(),
                          ids.end(),
                          cell->face(f)->boundary_id()) != ids.end())
              {
                face_values.reinit(cell, f);
                cell->get_dof_indices(dofs);
                // A face of the overlap band carries alpha of the pressure,
                // the particles of the band the rest.
                const double alpha =
                  impl->cell_weight ? impl->cell_weight(cell->center()) : 1.0;
                for (unsigned int q = 0; q < face_values.n_quadrature_points;
                     ++q)
                  {
                    const double w =
                      alpha * face_values.JxW(q) *
                      impl->volume_factor(face_values.quadrature_point(q));
                    for (unsigned int i = 0; i < impl->fe.n_dofs_per_cell();
                         ++i)
                      {
                        const unsigned int c =
                          impl->fe.system_to_component_index(i).first;
                        load(dofs[i]) -= w * face_values.shape_value(i, q) *
                                         face_values.normal_vector(q)[c];
                      }
                  }
              }
      load.compress(VectorOperation::add);
      std::vector<std::pair<unsigned int, Tensor<1, dim>>> result;
      for (unsigned int k = 0; k < impl->n_owned_nodes; ++k)
        {
          Tensor<1, dim> f;
          for (unsigned int c = 0; c < dim; ++c)
            f[c] = load.local_element(dim * k + c);
          if (f.norm_square() > 0)
            result.emplace_back(k, f);
        }
      return result;
    }



    template <int dim>
    typename Subdomain<dim>::PointRows
    Subdomain<dim>::shape_values_at(const std::vector<Point<dim>> &x) const
    {
      PointRows      rows;
      const IndexSet owned = impl->dof_handler.locally_owned_dofs();
      // The cache's bounding-box tree makes each search local (a plain
      // search scans the mesh: minutes for thousands of tie points).
      const GridTools::Cache<dim> cache(impl->triangulation, impl->mapping);
      typename Triangulation<dim>::active_cell_iterator hint;
      for (const auto &p : x)
        {
          rows.row.emplace_back();
          rows.cell.push_back(-1);
          try
            {
              const auto found =
                GridTools::find_active_cell_around_point(cache, p, hint);
              if (found.first == impl->triangulation.end())
                continue;
              hint = found.first;
              const typename DoFHandler<dim>::active_cell_iterator cell(
                &impl->triangulation,
                found.first->level(),
                found.first->index(),
                &impl->dof_handler);
              if (!cell->is_locally_owned())
                continue;
              const Point<dim> xi =
                GeometryInfo<dim>::project_to_unit_cell(found.second);
              for (const unsigned int v : cell->vertex_indices())
                {
                  const auto d0 = cell->vertex_dof_index(v, 0);
                  if (!owned.is_element(d0))
                    continue;
                  rows.row.back().emplace_back(
                    (d0 - impl->first_owned) / dim,
                    impl->fe.base_element(0).shape_value(v, xi));
                }
              rows.cell.back() = cell->active_cell_index();
            }
          catch (const std::exception &)
            {
              // Outside the mesh: an empty row.
            }
        }
      return rows;
    }



    template <int dim>
    std::vector<Material::Tensor2>
    Subdomain<dim>::cell_stress() const
    {
      std::vector<Material::Tensor2> stress(
        impl->triangulation.n_active_cells());
      for (unsigned int c = 0; c < stress.size(); ++c)
        if (impl->lane_of_cell[c] >= 0)
          stress[c] = impl->mean_stress(impl->lane_of_cell[c]);
      return stress;
    }



    template <int dim>
    Material::Tensor2
    Subdomain<dim>::cell_stress(const int cell) const
    {
      AssertThrow(cell >= 0 && impl->lane_of_cell[cell] >= 0,
                  ExcMessage("cell_stress: not a locally owned cell"));
      return impl->mean_stress(impl->lane_of_cell[cell]);
    }



    template <int dim>
    std::string
    Subdomain<dim>::write_vtu(const std::string    &directory,
                              const std::string    &name,
                              const unsigned int    number,
                              const Tensor<1, dim> *u,
                              const Tensor<1, dim> *v) const
    {
      using DistVector = typename Implementation::DistVector;
      const std::size_t n_bytes =
        sizeof(double) * std::size_t(dim) * impl->n_owned_nodes;
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(impl->dof_handler, relevant);
      DistVector displacement(impl->dof_handler.locally_owned_dofs(),
                              relevant,
                              impl->communicator);
      DistVector velocity(displacement);
      if (n_bytes > 0)
        {
          std::memcpy(displacement.begin(), u, n_bytes);
          std::memcpy(velocity.begin(), v, n_bytes);
        }
      displacement.update_ghost_values();
      velocity.update_ghost_values();

      // The owned cells as one connected VTU piece: each vertex once, with
      // the nodal displacement and velocity as point data, the cell means
      // of the stress and of the material state as cell data (constant
      // over a cell, as ParaView shows cell data).
      std::vector<std::array<double, 3>>     points;
      std::vector<std::vector<unsigned int>> cells;
      std::vector<unsigned int>              cell_index;
      std::vector<double>                    point_u, point_v;
      std::map<unsigned int, unsigned int>   point_of_vertex;
      // deal.II's lexicographic vertex order into VTK's.
      static const unsigned int to_vtk[8] = {0, 1, 3, 2, 4, 5, 7, 6};
      for (const auto &cell : impl->dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            std::vector<unsigned int> vertices;
            for (unsigned int k = 0; k < GeometryInfo<dim>::vertices_per_cell;
                 ++k)
              {
                const unsigned int v = to_vtk[k];
                const auto [entry, inserted] =
                  point_of_vertex.emplace(cell->vertex_index(v), points.size());
                if (inserted)
                  {
                    std::array<double, 3> x = {{0, 0, 0}};
                    for (unsigned int d = 0; d < dim; ++d)
                      {
                        x[d]           = cell->vertex(v)[d];
                        const auto dof = cell->vertex_dof_index(v, d);
                        point_u.push_back(displacement(dof));
                        point_v.push_back(velocity(dof));
                      }
                    for (unsigned int d = dim; d < 3; ++d)
                      {
                        point_u.push_back(0);
                        point_v.push_back(0);
                      }
                    points.push_back(x);
                  }
                vertices.push_back(entry->second);
              }
            cells.push_back(vertices);
            cell_index.push_back(cell->active_cell_index());
          }

      const auto         stress   = cell_stress();
      const char        *names[6] = {"stress_xx",
                                     "stress_yy",
                                     "stress_zz",
                                     "stress_xy",
                                     "stress_yz",
                                     "stress_xz"};
      const unsigned int ij[6][2] = {
        {0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
      const auto         state_names = impl->library.state_variable_names();
      const unsigned int n_state     = state_names.size();
      // Where each material keeps each of the names (-1: it has none, and
      // the output shows 0).
      std::vector<std::vector<int>> slot(n_state);
      for (unsigned int s = 0; s < n_state; ++s)
        slot[s] = impl->library.slots(state_names[s]);
      // Per active cell, then gathered for the owned ones in their order.
      std::vector<std::vector<double>> state_of_cell(
        n_state, std::vector<double>(stress.size()));
      const unsigned int L = impl->n_lanes, n_q = impl->n_q;
      for (unsigned int b = 0; b < impl->matrix_free.n_cell_batches(); ++b)
        for (unsigned int l = 0; l < L; ++l)
          {
            const int cell = impl->cell_of_lane[b * L + l];
            if (cell < 0)
              continue;
            for (unsigned int s = 0; s < n_state; ++s)
              {
                double mean = 0;
                for (unsigned int q = 0; q < n_q; ++q)
                  {
                    const std::size_t p = (std::size_t(b) * n_q + q) * L + l;
                    const int         component = slot[s][impl->material_of(p)];
                    if (component >= 0)
                      mean += impl->state[p * impl->n_state + component];
                  }
                state_of_cell[s][cell] = mean / n_q;
              }
          }
      const std::size_t                n_cells = cells.size();
      std::vector<std::vector<double>> cell_data(7 + n_state,
                                                 std::vector<double>(n_cells));
      for (std::size_t c = 0; c < n_cells; ++c)
        {
          const Material::Tensor2 &sigma = stress[cell_index[c]];
          for (unsigned int s = 0; s < 6; ++s)
            cell_data[s][c] = sigma[ij[s][0]][ij[s][1]];
          cell_data[6][c] = -trace(sigma) / 3;
          for (unsigned int s = 0; s < n_state; ++s)
            cell_data[7 + s][c] = state_of_cell[s][cell_index[c]];
        }
      const std::vector<Output::PointField> point_fields = {
        {"displacement", 3, point_u.data()}, {"velocity", 3, point_v.data()}};
      std::vector<Output::PointField> cell_fields;
      for (unsigned int s = 0; s < 6; ++s)
        cell_fields.push_back({names[s], 1, cell_data[s].data()});
      cell_fields.push_back({"pressure", 1, cell_data[6].data()});
      for (unsigned int s = 0; s < n_state; ++s)
        cell_fields.push_back({state_names[s], 1, cell_data[7 + s].data()});
      // The material of each cell (an index into the library), with
      // several.
      std::vector<double> material_of_cell;
      if (impl->library.size() > 1)
        {
          std::vector<double> of_active(stress.size(), 0.0);
          for (std::size_t bl = 0; bl < impl->cell_of_lane.size(); ++bl)
            if (impl->cell_of_lane[bl] >= 0)
              of_active[impl->cell_of_lane[bl]] =
                impl->material_of((bl / L) * n_q * L + bl % L);
          material_of_cell.resize(n_cells);
          for (std::size_t c = 0; c < n_cells; ++c)
            material_of_cell[c] = of_active[cell_index[c]];
          cell_fields.push_back({"material", 1, material_of_cell.data()});
        }

      const unsigned int rank =
        Utilities::MPI::this_mpi_process(impl->communicator);
      const unsigned int n_ranks =
        Utilities::MPI::n_mpi_processes(impl->communicator);
      auto piece = [&](const unsigned int r) {
        return name + "-" + Utilities::int_to_string(number, 5) + "." +
               Utilities::int_to_string(r, 3) + ".vtu";
      };
      Output::write_cells_vtu(
        directory + "/" + piece(rank),
        points,
        cells,
        std::vector<Output::CellType>(n_cells,
                                      dim == 2 ? Output::CellType::quad
                                               : Output::CellType::hexahedron),
        point_fields,
        cell_fields);
      const std::string record =
        name + "-" + Utilities::int_to_string(number, 5) + ".pvtu";
      if (rank == 0)
        {
          std::vector<std::string> pieces;
          for (unsigned int r = 0; r < n_ranks; ++r)
            pieces.push_back(piece(r));
          Output::write_pvtu_record(directory + "/" + record,
                                    pieces,
                                    point_fields,
                                    cell_fields);
        }
      return record;
    }



    template <int dim>
    double
    Subdomain<dim>::bytes_per_quadrature_point() const
    {
      return sizeof(Material::Tensor2) * 2 +
             sizeof(double) *
               (impl->n_state + 1 + (impl->point_weight.empty() ? 0 : 1));
    }



    template <int dim>
    double
    Subdomain<dim>::bytes_per_cell() const
    {
      const Implementation &d = *impl;
      const std::size_t cells = std::max<std::size_t>(1, d.cell_of_lane.size());
      const std::size_t cell_data =
        d.cell_volume.size() + d.mean_gradient.size() + d.hoop_shape.size() +
        d.hourglass_moment.size() + d.hourglass_factor.size() +
        d.hourglass_q.size() + d.affine_map.size() +
        (d.cell_dof_index.size() + d.general_index.size()) / 2;
      return bytes_per_quadrature_point() * d.n_q +
             sizeof(double) * double(cell_data) / double(cells);
    }



    template <int dim>
    double
    Subdomain<dim>::hourglass_energy() const
    {
      return Utilities::MPI::sum(impl->hourglass_stored +
                                   impl->hourglass_dissipated,
                                 impl->communicator);
    }



    template <int dim>
    void
    Subdomain<dim>::set_state_variable(
      const unsigned int                               material,
      const unsigned int                               component,
      const std::function<double(const Point<dim> &)> &value)
    {
      Implementation &d = *impl;
      AssertIndexRange(component, d.n_state);
      const unsigned int L = d.n_lanes;
      if (d.reduced())
        {
          // The one point of a cell is at its centre.
          for (std::size_t bl = 0; bl < d.cell_of_lane.size(); ++bl)
            if (d.cell_of_lane[bl] >= 0 && d.material_of(bl) == material)
              d.state[bl * d.n_state + component] = value(
                d.matrix_free.get_cell_iterator(bl / L, bl % L)->center());
          return;
        }
      FEEvaluation<dim, 1, 2, dim, double> phi(d.matrix_free);
      for (unsigned int b = 0; b < d.matrix_free.n_cell_batches(); ++b)
        {
          phi.reinit(b);
          const unsigned int n_filled =
            d.matrix_free.n_active_entries_per_cell_batch(b);
          for (unsigned int q = 0; q < d.n_q; ++q)
            for (unsigned int l = 0; l < n_filled; ++l)
              {
                const std::size_t p = (std::size_t(b) * d.n_q + q) * L + l;
                if (d.material_of(p) != material)
                  continue;
                Point<dim> x;
                for (unsigned int c = 0; c < dim; ++c)
                  x[c] = phi.quadrature_point(q)[c][l];
                d.state[p * d.n_state + component] = value(x);
              }
        }
    }



    template <int dim>
    void
    Subdomain<dim>::checkpoint(Checkpoint::Archive &archive)
    {
      archive.section("finite elements");
      Implementation &d = *impl;
      // The layout of the quadrature data: the same mesh, partition and
      // cell batches as the run that wrote them.
      archive.expect(d.cell_of_lane,
                     "its FE cell batches differ: another mesh, MPI "
                     "partition or --threads (MatrixFree batches the cells "
                     "by the thread count); resume with the same --threads");
      archive.expect(d.n_q, "another FE quadrature");
      archive.expect(d.n_state, "another number of material state variables");
      archive(d.F, d.P, d.state);
      if (d.reduced())
        {
          archive.expect(static_cast<int>(d.parameters.hourglass),
                         "another FE/Hourglass control");
          archive(d.hourglass_q, d.hourglass_stored, d.hourglass_dissipated);
          archive(d.level_stored);
        }
      if (archive.loading() &&
          (d.F.size() != d.P.size() ||
           d.state.size() != d.F.size() * std::size_t(d.n_state)))
        throw Checkpoint::Error("the FE quadrature data are inconsistent");
    }



#define INSTANTIATE(dim) template class Subdomain<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace FE
} // namespace Spall
