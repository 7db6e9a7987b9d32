#include <spall/base/input_error.h>
#include <spall/base/point_string.h>
#include <spall/efg/mls.h>
#include <spall/efg/neighbor_search.h>
#include <spall/efg/subdomain.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <sstream>

namespace Spall
{
  namespace EFG
  {
    void
    Parameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("EFG");
      {
        prm.declare_entry("Kernel",
                          "exponential",
                          dealii::Patterns::Selection(kernel_type_names()),
                          "Weight function of the moving least squares "
                          "approximation: the seed paper's exponential "
                          "kernel or the C2 cubic spline.");
        prm.declare_entry("Exponential kernel shape",
                          "0.4",
                          dealii::Patterns::Double(0.05, 1.0),
                          "Shape parameter alpha of the exponential kernel "
                          "w(q) = (exp(-(q/alpha)^2) - exp(-1/alpha^2)) / "
                          "(1 - exp(-1/alpha^2)), q = distance / support "
                          "radius. Smaller values concentrate the weight and "
                          "worsen the conditioning at corners (at 0.3 the 3D "
                          "patch test loses three digits). Dimensionless.");
        prm.declare_entry(
          "Dilation",
          "1.6",
          dealii::Patterns::Double(0),
          "Support radius of each particle as a multiple of its spacing. "
          "The linear basis needs every evaluation point (particle and "
          "cell-face points) covered by at least dim+1 non-collinear "
          "supports; about 1.5 to 2.2 is usual. Larger values smooth more "
          "and cost more neighbours. Dimensionless.");
        prm.declare_entry(
          "Stabilization",
          "none",
          dealii::Patterns::Selection("none|pair penalty"),
          "Control of zero-energy modes of nodal integration on top of "
          "stabilised conforming nodal integration (SCNI): none, or a "
          "conservative penalty on the part of each neighbour pair's "
          "relative displacement that the smoothed gradient does not "
          "explain (zero for linear fields). SCNI alone keeps the "
          "hourglass pattern of a lattice bounded (tests/time/energy.cc); "
          "the penalty makes the step loop 2 to 3.5 times slower "
          "(doc/performance.md), so it is off by default.");
        prm.declare_entry("Stabilization coefficient",
                          "0.002",
                          dealii::Patterns::Double(0, 10),
                          "Penalty factor of the pair-penalty "
                          "stabilisation relative to the p-wave modulus. "
                          "It also penalises the curvature of smooth fields "
                          "(about 2 % of the strain energy per 0.01 for a "
                          "mode of 8 spacings), so keep it small. "
                          "Dimensionless.");
        prm.declare_entry("Face quadrature points",
                          "1",
                          dealii::Patterns::Integer(1, 2),
                          "Gauss points per direction on each particle-cell "
                          "face for the SCNI boundary integrals. 1 passes "
                          "the patch test on planar faces; 2 is needed for "
                          "curved (bilinear) faces.");
        prm.declare_entry(
          "Force blocks",
          "2",
          dealii::Patterns::Integer(1, 1024),
          "Number of blocks into which the particles' force loop, and the "
          "FE far field's cell loop, are split, each summed into its own "
          "buffer and the buffers added in a fixed order: the threads share "
          "the blocks, so the result depends on this number but not on the "
          "number of threads or on the cores the process may use. More "
          "blocks than threads waste memory (one force buffer per block); "
          "fewer leave threads idle. Set it to the number of cores on a "
          "larger machine.");
        prm.declare_entry(
          "Re-basing",
          "false",
          dealii::Patterns::Bool(),
          "Large deformation (doc/theory.md §17): re-base a particle's "
          "shape functions on the current configuration when the "
          "deformation since its last re-basing exceeds the Re-basing "
          "strain (the updated Lagrangian kernel of the seed), carrying "
          "its stress, damage and crack state over. Off, the kernel stays "
          "Lagrangian (shape functions of the reference configuration for "
          "the whole run) and nothing of this costs anything.");
        prm.declare_entry(
          "Re-basing strain",
          "0.2",
          dealii::Patterns::Double(0.01, 1.0),
          "Largest principal Green-Lagrange strain (absolute value) of the "
          "deformation since a particle's last re-basing at which its "
          "shape functions are re-based. The deformation limits of "
          "Fracture (volume ratio, principal strain) stay on the total "
          "deformation, which the material sees. Dimensionless.");
      }
      prm.leave_subsection();
    }



    void
    Parameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("EFG");
      {
        kernel            = kernel_type_from_name(prm.get("Kernel"));
        exponential_shape = prm.get_double("Exponential kernel shape");
        dilation          = prm.get_double("Dilation");
        if (!(dilation > 0))
          throw InputError("EFG/Dilation", "the dilation must be positive");
        stabilization =
          (prm.get("Stabilization") == "none" ? Stabilization::none
                                              : Stabilization::pair_penalty);
        stabilization_coefficient = prm.get_double("Stabilization coefficient");
        face_quadrature_points    = prm.get_integer("Face quadrature points");
        force_blocks              = prm.get_integer("Force blocks");
        rebasing                  = prm.get_bool("Re-basing");
        rebasing_strain           = prm.get_double("Re-basing strain");
        if (rebasing && stabilization == Stabilization::pair_penalty)
          throw InputError("EFG/Re-basing",
                           "re-basing works with Stabilization = none only: "
                           "the pair penalty measures pairs in the "
                           "reference configuration");
      }
      prm.leave_subsection();
    }



    namespace
    {
      /** Interleave the bits of three 21-bit integers. */
      std::uint64_t
      spread_bits(std::uint64_t x)
      {
        x &= 0x1fffff;
        x = (x | x << 32) & 0x1f00000000ffffULL;
        x = (x | x << 16) & 0x1f0000ff0000ffULL;
        x = (x | x << 8) & 0x100f00f00f00f00fULL;
        x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
        x = (x | x << 2) & 0x1249249249249249ULL;
        return x;
      }



      /**
       * Reorder the particles along a Morton curve so that neighbours in
       * space are neighbours in memory: the gather and scatter of the step
       * loop then stay in cache, and thread blocks overlap only at seams.
       */
      template <int dim>
      std::vector<unsigned int>
      sort_along_morton_curve(ParticleCloud<dim> &cloud)
      {
        const unsigned int        n = cloud.n_particles();
        std::vector<unsigned int> order(n);
        for (unsigned int i = 0; i < n; ++i)
          order[i] = i;
        if (n < 2)
          return order;
        dealii::Point<dim> lo = cloud.position[0], hi = cloud.position[0];
        for (const auto &x : cloud.position)
          for (unsigned int d = 0; d < dim; ++d)
            {
              lo[d] = std::min(lo[d], x[d]);
              hi[d] = std::max(hi[d], x[d]);
            }
        double extent = 0;
        for (unsigned int d = 0; d < dim; ++d)
          extent = std::max(extent, hi[d] - lo[d]);
        if (extent == 0)
          return order;
        std::vector<std::pair<std::uint64_t, unsigned int>> key(n);
        for (unsigned int i = 0; i < n; ++i)
          {
            std::uint64_t code = 0;
            for (unsigned int d = 0; d < dim; ++d)
              {
                const auto q = static_cast<std::uint64_t>(
                  (cloud.position[i][d] - lo[d]) / extent * 2097151.0);
                code |= spread_bits(q) << d;
              }
            key[i] = {code, i};
          }
        std::stable_sort(key.begin(), key.end());

        ParticleCloud<dim> sorted;
        sorted.description = cloud.description;
        sorted.position.reserve(n);
        sorted.face_point.reserve(cloud.face_point.size());
        for (const auto &k : key)
          {
            const unsigned int i = k.second;
            sorted.add_particle(cloud.position[i],
                                cloud.cell_measure[i],
                                cloud.spacing[i],
                                cloud.material_id[i]);
            for (unsigned int q = cloud.face_start[i];
                 q < cloud.face_start[i + 1];
                 ++q)
              sorted.add_face_point(cloud.face_point[q],
                                    cloud.face_weighted_normal[q],
                                    cloud.face_boundary_id[q]);
          }
        cloud = std::move(sorted);
        for (unsigned int i = 0; i < n; ++i)
          order[i] = key[i].second;
        return order;
      }



      /** The identity in 3x3. */
      Material::Tensor2
      identity()
      {
        Material::Tensor2 I;
        for (unsigned int d = 0; d < 3; ++d)
          I[d][d] = 1;
        return I;
      }
    } // namespace



    template <int dim>
    Subdomain<dim>::Subdomain(const Parameters        &parameters,
                              const Idealization       idealization,
                              const Material::Library &materials,
                              ParticleCloud<dim>     &&cloud_)
      : parameters(parameters)
      , idealization(idealization)
      , library(materials)
      , cloud(std::move(cloud_))
      , n_state(materials.n_state_variables())
    {}



    template <int dim>
    void
    Subdomain<dim>::set_zone(
      std::function<bool(const dealii::Point<dim> &)> zone)
    {
      in_zone = std::move(zone);
    }



    template <int dim>
    void
    Subdomain<dim>::assign_materials()
    {
      material_index.clear();
      if (library.size() == 1)
        return;
      AssertThrow(!library.needs_zone() || in_zone,
                  dealii::ExcMessage("EFG::Subdomain: the materials have "
                                     "zone regions, and set_zone() was not "
                                     "called"));
      const unsigned int n = cloud.n_particles();
      material_index.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        material_index[i] =
          library.index(cloud.material_id[i],
                        library.needs_zone() && in_zone(cloud.position[i]));
    }



    template <int dim>
    std::vector<unsigned int>
    Subdomain<dim>::material_counts() const
    {
      std::vector<unsigned int> count(library.size(), 0);
      for (unsigned int i = 0; i < n_particles(); ++i)
        ++count[material_of(i)];
      return count;
    }



    template <int dim>
    Subdomain<dim>::~Subdomain() = default;



    template <int dim>
    void
    Subdomain<dim>::enable_fracture()
    {
      fracture_enabled = true;
    }



    template <int dim>
    void
    Subdomain<dim>::set_deformation_limits(const double min_ratio,
                                           const double max_ratio,
                                           const double max_strain)
    {
      AssertThrow(min_ratio >= 0 && max_ratio > min_ratio && max_strain > 0,
                  dealii::ExcMessage("invalid deformation limits"));
      min_volume_ratio     = min_ratio;
      max_volume_ratio     = max_ratio;
      max_principal_strain = max_strain;
    }



    template <int dim>
    void
    Subdomain<dim>::setup()
    {
      if (cloud.n_particles() == 0)
        throw InputError("Geometry",
                         "the particle region is empty: no particle was "
                         "created (check the region's size against the "
                         "particle spacing)");
      input_index = sort_along_morton_curve(cloud);
      assign_materials();
      set_support_radii();
      compute_shape_functions();
      compute_masses();
      compute_stabilization_factors();
      initialize_fields();
      partition_into_blocks();
    }



    template <int dim>
    void
    Subdomain<dim>::set_support_radii()
    {
      // Support radii: dilation times the particle's size, taken as the
      // larger of its spacing (the cube root of the cell volume) and twice
      // the distance from the particle to its farthest cell-face centre.
      // The two agree on a lattice; for elongated cells of unstructured
      // meshes the second keeps every face point covered.
      const unsigned int n = cloud.n_particles();
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int q = cloud.face_start[i]; q < cloud.face_start[i + 1];)
          {
            const auto n0 = cloud.face_weighted_normal[q] /
                            cloud.face_weighted_normal[q].norm();
            unsigned int       e = q + 1;
            dealii::Point<dim> centre =
              cloud.face_weighted_normal[q].norm() * cloud.face_point[q];
            double w = cloud.face_weighted_normal[q].norm();
            while (e < cloud.face_start[i + 1] &&
                   cloud.face_weighted_normal[e] * n0 >
                     0.9 * cloud.face_weighted_normal[e].norm())
              {
                const double we = cloud.face_weighted_normal[e].norm();
                centre += we * cloud.face_point[e];
                w += we;
                ++e;
              }
            // (Round-off must not change the lattice's radii: the margin.)
            const double extent = 2 * cloud.position[i].distance(centre / w);
            if (extent > (1 + 1e-9) * cloud.spacing[i])
              cloud.spacing[i] = extent;
            q = e;
          }
      support_radius.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        support_radius[i] = parameters.dilation * cloud.spacing[i];
    }



    template <int dim>
    void
    Subdomain<dim>::compute_shape_functions()
    {
      auto kept =
        std::make_unique<NeighborSearch<dim>>(cloud.position, support_radius);
      const NeighborSearch<dim>   &search = *kept;
      const MLSShapeFunctions<dim> mls(
        Kernel{parameters.kernel, parameters.exponential_shape});

      // Two passes over the particles, both on all threads: the first
      // counts each row (the union of the supports covering the particle
      // and its cell-face points), so that the CSR arrays are allocated
      // once at their final size; the second evaluates the shape functions
      // and fills the rows in place. No per-particle temporaries survive a
      // particle, so the set-up peaks at the size of the result.
      allocate_rows(search);
      fill_rows(search, mls);
      if (fracture_enabled)
        this->search = std::move(kept);
    }



    template <int dim>
    void
    Subdomain<dim>::allocate_rows(const NeighborSearch<dim> &search)
    {
      const unsigned int n = cloud.n_particles();
      gradient.start.assign(n + 1, 0);
      tbb::parallel_for(tbb::blocked_range<unsigned int>(0, n, 256),
                        [&](const tbb::blocked_range<unsigned int> &range) {
                          RowScratch scratch;
                          for (unsigned int i = range.begin(); i < range.end();
                               ++i)
                            {
                              row_pattern(search, i, scratch);
                              gradient.start[i + 1] = scratch.pattern.size();
                            }
                        });
      for (unsigned int i = 0; i < n; ++i)
        gradient.start[i + 1] += gradient.start[i];
      gradient.node.assign(gradient.start[n], 0);
      gradient.coefficient.assign(gradient.start[n], dealii::Tensor<1, dim>());
      value.assign(gradient.start[n], 0.0);
    }



    template <int dim>
    void
    Subdomain<dim>::fill_rows(const NeighborSearch<dim>    &search,
                              const MLSShapeFunctions<dim> &mls)
    {
      // The first error of any thread is rethrown; the others are dropped.
      std::exception_ptr first_error;
      std::mutex         error_mutex;
      tbb::parallel_for(
        tbb::blocked_range<unsigned int>(0, cloud.n_particles(), 256),
        [&](const tbb::blocked_range<unsigned int> &range) {
          RowScratch scratch;
          for (unsigned int i = range.begin(); i < range.end(); ++i)
            {
              try
                {
                  fill_row(search, mls, i, scratch);
                }
              catch (...)
                {
                  std::lock_guard<std::mutex> lock(error_mutex);
                  if (!first_error)
                    first_error = std::current_exception();
                  return;
                }
            }
        });
      if (first_error)
        std::rethrow_exception(first_error);
    }



    template <int dim>
    void
    Subdomain<dim>::row_pattern(const NeighborSearch<dim> &search,
                                const unsigned int         i,
                                RowScratch                &scratch) const
    {
      std::vector<index_type> &neighbors = scratch.neighbors;
      std::vector<index_type> &pattern   = scratch.pattern;
      search.find_covering_nodes(cloud.position[i], pattern);
      for (unsigned int q = cloud.face_start[i]; q < cloud.face_start[i + 1];
           ++q)
        {
          search.find_covering_nodes(cloud.face_point[q], neighbors);
          pattern.insert(pattern.end(), neighbors.begin(), neighbors.end());
        }
      std::sort(pattern.begin(), pattern.end());
      pattern.erase(std::unique(pattern.begin(), pattern.end()), pattern.end());
    }



    template <int dim>
    void
    Subdomain<dim>::fill_row(const NeighborSearch<dim>    &search,
                             const MLSShapeFunctions<dim> &mls,
                             const unsigned int            i,
                             RowScratch                   &scratch)
    {
      std::vector<index_type>       &neighbors = scratch.neighbors;
      const std::vector<index_type> &pattern   = scratch.pattern;
      std::vector<double>           &values    = scratch.values;
      const std::vector<double>     &radius    = support_radius;

      row_pattern(search, i, scratch);
      const unsigned int s = gradient.start[i];
      std::copy(pattern.begin(), pattern.end(), gradient.node.begin() + s);
      // Slot of node J in row i.
      auto slot = [&](const index_type J) {
        return s + (std::lower_bound(pattern.begin(), pattern.end(), J) -
                    pattern.begin());
      };
      const double inv_measure = 1.0 / cloud.cell_measure[i];
      for (unsigned int q = cloud.face_start[i]; q < cloud.face_start[i + 1];
           ++q)
        {
          const dealii::Point<dim> &xq = cloud.face_point[q];
          search.find_covering_nodes(xq, neighbors);
          try
            {
              mls.compute(
                xq, neighbors, cloud.position, radius, values, nullptr);
            }
          catch (const SingularMomentMatrix &e)
            {
              throw dilation_too_small(i, xq, e);
            }
          const dealii::Tensor<1, dim> nw =
            cloud.face_weighted_normal[q] * inv_measure;
          for (unsigned int k = 0; k < neighbors.size(); ++k)
            gradient.coefficient[slot(neighbors[k])] += values[k] * nw;
        }
      search.find_covering_nodes(cloud.position[i], neighbors);
      try
        {
          mls.compute(cloud.position[i],
                      neighbors,
                      cloud.position,
                      radius,
                      values,
                      nullptr);
        }
      catch (const SingularMomentMatrix &e)
        {
          throw dilation_too_small(i, cloud.position[i], e);
        }
      for (unsigned int k = 0; k < neighbors.size(); ++k)
        value[slot(neighbors[k])] += values[k];
    }



    template <int dim>
    InputError
    Subdomain<dim>::dilation_too_small(const unsigned int          particle,
                                       const dealii::Point<dim>   &x,
                                       const SingularMomentMatrix &e) const
    {
      std::ostringstream message;
      message << "EFG/Dilation = " << parameters.dilation
              << " is too small for the linear MLS basis: at "
              << point_string(x) << " (cell of particle " << particle << " at "
              << point_string(cloud.position[particle]) << ") only "
              << e.n_nonzero_weights()
              << " supports cover the point, and their moment matrix is "
                 "singular (reciprocal condition number "
              << e.reciprocal_condition_number()
              << "). Increase the dilation (1.5 to 2.2 is usual).";
      return InputError("EFG/Dilation", message.str());
    }



    template <int dim>
    void
    Subdomain<dim>::compute_masses()
    {
      // Physical volumes and lumped masses.
      const unsigned int n = cloud.n_particles();
      particle_volume.resize(n);
      lumped_mass.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const double rho   = library[material_of(i)].reference_density();
          particle_volume[i] = cloud.cell_measure[i];
          if (dim == 2 && idealization == Idealization::axisymmetric)
            {
              if (!(cloud.position[i][0] > 0))
                throw InputError("Geometry",
                                 "axisymmetric particle " + std::to_string(i) +
                                   " at " + point_string(cloud.position[i]) +
                                   " is not at r > 0: the axisymmetric "
                                   "region must lie in r >= 0");
              particle_volume[i] *= 2 * M_PI * cloud.position[i][0];
            }
          lumped_mass[i] = rho * particle_volume[i];
        }
    }



    template <int dim>
    void
    Subdomain<dim>::compute_stabilization_factors()
    {
      // Pair-penalty factor alpha M V_I / n_I, M the p-wave modulus; pair
      // (I, J) has stiffness factor / |X_IJ|^2, so that the penalty energy
      // density is alpha M times the mean squared unexplained relative
      // displacement divided by the pair distance (a strain): smooth fields,
      // for which that error grows like |X_IJ|^2, are penalised least.
      const unsigned int n = cloud.n_particles();
      stabilization_factor.assign(n, 0.0);
      if (parameters.stabilization == Stabilization::pair_penalty)
        {
          std::vector<double> modulus_of(library.size());
          for (unsigned int k = 0; k < library.size(); ++k)
            {
              const double rho = library[k].reference_density();
              const double c   = library[k].reference_wave_speed();
              modulus_of[k]    = rho * c * c;
            }
          for (unsigned int i = 0; i < n; ++i)
            {
              const double       modulus = modulus_of[material_of(i)];
              const unsigned int n_pairs =
                gradient.start[i + 1] - gradient.start[i] - 1;
              if (n_pairs > 0)
                stabilization_factor[i] = parameters.stabilization_coefficient *
                                          modulus * particle_volume[i] /
                                          n_pairs;
            }
        }
    }



    template <int dim>
    void
    Subdomain<dim>::initialize_fields()
    {
      const unsigned int n = cloud.n_particles();
      displacement.assign(n, dealii::Tensor<1, dim>());
      velocity.assign(n, dealii::Tensor<1, dim>());
      F.assign(n, identity());
      P.assign(n, Material::Tensor2());
      if (fracture_enabled)
        {
          previous_displacement.assign(n, dealii::Tensor<1, dim>());
          displacement_offset.assign(n, dealii::Tensor<1, dim>());
        }
      if (parameters.rebasing)
        {
          base_inverse.assign(n, identity());
          rebased.assign(n, 0);
        }
      state.assign(std::size_t(n) * n_state, 0.0);
      for (unsigned int i = 0; i < n; ++i)
        library.initialize_state(material_of(i),
                                 state.data() + std::size_t(i) * n_state);
    }



    template <int dim>
    void
    Subdomain<dim>::partition_into_blocks()
    {
      // Thread blocks: contiguous ranges with their own force buffers, as
      // many as EFG/Force blocks says whatever the machine, so that the
      // sums (and a fracture run's chaotic amplification of their
      // round-off) do not depend on the cores the process may use.
      const unsigned int n = cloud.n_particles();
      const unsigned int n_blocks =
        std::max(1u, std::min<unsigned int>(parameters.force_blocks, n / 64));
      block_start.resize(n_blocks + 1);
      for (unsigned int b = 0; b <= n_blocks; ++b)
        block_start[b] =
          static_cast<unsigned int>((std::uint64_t(n) * b) / n_blocks);
      block_touched.assign(n_blocks, {n, 0});
      block_force.resize(n_blocks > 1 ? n_blocks : 0);
      for (unsigned int b = 0; b < n_blocks; ++b)
        {
          auto &t = block_touched[b];
          for (unsigned int i = block_start[b]; i < block_start[b + 1]; ++i)
            {
              t.first  = std::min(t.first, i);
              t.second = std::max(t.second, i + 1);
              for (unsigned int k = gradient.start[i];
                   k < gradient.start[i + 1];
                   ++k)
                {
                  t.first  = std::min(t.first, gradient.node[k]);
                  t.second = std::max(t.second, gradient.node[k] + 1);
                }
            }
          if (n_blocks > 1)
            block_force[b].assign(n, dealii::Tensor<1, dim>());
        }
    }



    template <int dim>
    void
    Subdomain<dim>::release_cell_faces()
    {
      // Fracture rebuilds rows from the face points during the run.
      if (fracture_enabled)
        return;
      // Swapping with empty vectors frees the memory (clear() would not).
      std::vector<unsigned int>().swap(cloud.face_start);
      std::vector<dealii::Point<dim>>().swap(cloud.face_point);
      std::vector<dealii::Tensor<1, dim>>().swap(cloud.face_weighted_normal);
      std::vector<unsigned int>().swap(cloud.face_boundary_id);
    }



    template <int dim>
    double
    Subdomain<dim>::mean_neighbors() const
    {
      return n_particles() ? double(gradient.node.size()) / n_particles() : 0;
    }



    template <int dim>
    double
    Subdomain<dim>::bytes_per_particle() const
    {
      const double n = std::max(1u, n_particles());
      std::size_t  bytes =
        gradient.node.capacity() * sizeof(index_type) +
        gradient.coefficient.capacity() * sizeof(dealii::Tensor<1, dim>) +
        value.capacity() * sizeof(double) +
        gradient.start.capacity() * sizeof(unsigned int) +
        (displacement.capacity() + velocity.capacity()) *
          sizeof(dealii::Tensor<1, dim>) +
        (F.capacity() + P.capacity()) * sizeof(Material::Tensor2) +
        state.capacity() * sizeof(double) +
        (particle_volume.capacity() + lumped_mass.capacity() +
         stabilization_factor.capacity()) *
          sizeof(double) +
        cloud.position.capacity() * sizeof(dealii::Point<dim>) +
        (cloud.cell_measure.capacity() + cloud.spacing.capacity()) *
          sizeof(double) +
        cloud.material_id.capacity() * sizeof(unsigned int) +
        cloud.face_point.capacity() *
          (sizeof(dealii::Point<dim>) + sizeof(dealii::Tensor<1, dim>) +
           sizeof(unsigned int)) +
        cloud.face_start.capacity() * sizeof(unsigned int);
      for (const auto &b : block_force)
        bytes += b.capacity() * sizeof(dealii::Tensor<1, dim>);
      return bytes / n;
    }



    template <int dim>
    void
    Subdomain<dim>::process_block(const unsigned int            begin,
                                  const unsigned int            end,
                                  const double                  dt,
                                  const bool                    probe,
                                  const dealii::Tensor<1, dim> *u,
                                  dealii::Tensor<1, dim>       *f,
                                  double &stabilization_energy,
                                  std::vector<unsigned int> *flags,
                                  std::vector<unsigned int> *due)
    {
      constexpr unsigned int chunk = 64;
      Material::Tensor2      Fc[chunk], Pc[chunk];
      dealii::Tensor<2, dim> Q[chunk];
      double                 band[chunk];
      bool                   frozen[chunk] = {};
      std::vector<double>    scratch_state(probe ? chunk * n_state : 0);
      std::vector<double>    packed_state;
      const bool             axisymmetric =
        (dim == 2 && idealization == Idealization::axisymmetric);
      const bool stabilized =
        (parameters.stabilization == Stabilization::pair_penalty);
      const auto   *node   = gradient.node.data();
      const auto   *G      = gradient.coefficient.data();
      const double *V_I    = weighted_volume.empty() ? particle_volume.data()
                                                     : weighted_volume.data();
      double        energy = 0;

      for (unsigned int c0 = begin; c0 < end; c0 += chunk)
        {
          const unsigned int nc = std::min(chunk, end - c0);

          // Gather: deformation gradients of the chunk, F = I + sum_J u_J
          // (x) G_IJ. With fracture the rows change during the run, and F
          // is accumulated from the increments instead, F^{n+1} = F^n +
          // sum_J (u_J - u_J^n) (x) G_IJ, so that a rebuilt row does not
          // make the strain jump (the same for a fixed row).
          const bool incremental = fracture_enabled;
          for (unsigned int i = 0; i < nc; ++i)
            {
              const unsigned int     I = c0 + i;
              dealii::Tensor<2, dim> H;
              double                 ur = 0;
              for (unsigned int k = gradient.start[I];
                   k < gradient.start[I + 1];
                   ++k)
                {
                  dealii::Tensor<1, dim> uJ = u[node[k]];
                  if (incremental)
                    uJ -= previous_displacement[node[k]];
                  const auto &g = G[k];
                  for (unsigned int a = 0; a < dim; ++a)
                    for (unsigned int b = 0; b < dim; ++b)
                      H[a][b] += uJ[a] * g[b];
                  if (axisymmetric)
                    ur += value[k] * uJ[0];
                }
              Material::Tensor2 &FI = Fc[i];
              if (incremental)
                FI = F[I];
              else
                {
                  FI = Material::Tensor2();
                  for (unsigned int a = 0; a < 3; ++a)
                    FI[a][a] = 1.0;
                }
              for (unsigned int a = 0; a < dim; ++a)
                for (unsigned int b = 0; b < dim; ++b)
                  FI[a][b] += H[a][b];
              if (axisymmetric)
                FI[2][2] =
                  (incremental ? F[I][2][2] : 1.0) + ur / cloud.position[I][0];
            }

          // Fracture: released particles and deformations beyond the
          // limits never reach the material: the point keeps its last
          // accepted state (F_old, no change over the step) and carries no
          // stress. With re-basing, a particle whose deformation since its
          // last re-basing is past the Re-basing strain is due for it (the
          // limits stay on the total deformation, which the material sees).
          unsigned int n_frozen = 0;
          if (fracture_enabled)
            for (unsigned int i = 0; i < nc; ++i)
              {
                const unsigned int I = c0 + i;
                frozen[i]            = is_released(I);
                if (frozen[i])
                  {
                    Fc[i] = F[I];
                    ++n_frozen;
                    continue;
                  }
                if (!within_limits(Fc[i]))
                  {
                    frozen[i] = true;
                    if (flags)
                      flags->push_back(I);
                  }
                else if (due && due_for_rebasing(Fc[i] * base_inverse[I]))
                  due->push_back(I);
                if (frozen[i])
                  {
                    Fc[i] = F[I];
                    ++n_frozen;
                  }
              }

          // Material update of the chunk.
          for (unsigned int i = 0; i < nc; ++i)
            band[i] = crack_band_width * cloud.spacing[c0 + i];
          Material::PointBatch batch;
          batch.n                     = nc;
          batch.F                     = Fc;
          batch.F_old                 = F.data() + c0;
          batch.dt                    = dt;
          batch.characteristic_length = band;
          batch.P                     = Pc;
          if (probe)
            {
              std::copy(state.begin() + std::size_t(c0) * n_state,
                        state.begin() + std::size_t(c0 + nc) * n_state,
                        scratch_state.begin());
              batch.state = scratch_state.data();
            }
          else
            batch.state = state.data() + std::size_t(c0) * n_state;
          try
            {
              library.update(batch,
                             material_index.empty()
                               ? nullptr
                               : material_index.data() + c0,
                             packed_state);
            }
          catch (const std::exception &e)
            {
              // Name the particle: the model only knows its batch index.
              unsigned int worst = 0;
              for (unsigned int i = 1; i < nc; ++i)
                if (dealii::determinant(Fc[i]) < dealii::determinant(Fc[worst]))
                  worst = i;
              throw std::runtime_error(
                "material update failed at particle " +
                std::to_string(c0 + worst) + " (reference position " +
                point_string(cloud.position[c0 + worst]) +
                ", det F = " + std::to_string(dealii::determinant(Fc[worst])) +
                "): " + e.what());
            }

          if (n_frozen > 0)
            for (unsigned int i = 0; i < nc; ++i)
              if (frozen[i])
                Pc[i] = Material::Tensor2();

          // Stabilisation: direct pair forces and the stress-like term Q.
          if (stabilized)
            for (unsigned int i = 0; i < nc; ++i)
              {
                const unsigned int I = c0 + i;
                Q[i]                 = dealii::Tensor<2, dim>();
                const double c_I     = stabilization_factor[I];
                if (c_I == 0)
                  continue;
                dealii::Tensor<2, dim> H;
                for (unsigned int a = 0; a < dim; ++a)
                  for (unsigned int b = 0; b < dim; ++b)
                    H[a][b] = Fc[i][a][b] - (a == b ? 1.0 : 0.0);
                const auto            &XI = cloud.position[I];
                dealii::Tensor<1, dim> own;
                for (unsigned int k = gradient.start[I];
                     k < gradient.start[I + 1];
                     ++k)
                  {
                    const unsigned int J = node[k];
                    // (Fracture: a node cut off by a crack, or released,
                    // has no coefficients left in the row.)
                    if (J == I || (fracture_enabled && value[k] == 0 &&
                                   G[k].norm_square() == 0))
                      continue;
                    const dealii::Tensor<1, dim> X_IJ = cloud.position[J] - XI;
                    const double                 c = c_I / X_IJ.norm_square();
                    dealii::Tensor<1, dim>       e = u[J] - u[I] - H * X_IJ;
                    energy += 0.5 * c * e.norm_square();
                    e *= c;
                    f[J] -= e;
                    own += e;
                    for (unsigned int a = 0; a < dim; ++a)
                      for (unsigned int b = 0; b < dim; ++b)
                        Q[i][a][b] -= e[a] * X_IJ[b];
                  }
                f[I] += own;
              }

          // Scatter: f_J -= (V_I P_I + Q_I) G_IJ.
          for (unsigned int i = 0; i < nc; ++i)
            {
              const unsigned int     I = c0 + i;
              const double           V = V_I[I];
              dealii::Tensor<2, dim> T;
              for (unsigned int a = 0; a < dim; ++a)
                for (unsigned int b = 0; b < dim; ++b)
                  T[a][b] = V * Pc[i][a][b];
              if (stabilized)
                T += Q[i];
              for (unsigned int k = gradient.start[I];
                   k < gradient.start[I + 1];
                   ++k)
                {
                  const auto &g  = G[k];
                  auto       &fJ = f[node[k]];
                  for (unsigned int a = 0; a < dim; ++a)
                    {
                      double s = 0;
                      for (unsigned int b = 0; b < dim; ++b)
                        s += T[a][b] * g[b];
                      fJ[a] -= s;
                    }
                }
              if (axisymmetric)
                {
                  const double hoop = V * Pc[i][2][2] / cloud.position[I][0];
                  for (unsigned int k = gradient.start[I];
                       k < gradient.start[I + 1];
                       ++k)
                    f[node[k]][0] -= hoop * value[k];
                }
            }

          if (!probe)
            {
              std::copy(Fc, Fc + nc, F.begin() + c0);
              std::copy(Pc, Pc + nc, P.begin() + c0);
            }
        }
      stabilization_energy = energy;
    }



    template <int dim>
    double
    Subdomain<dim>::compute_forces(const double dt,
                                   Vector      &force,
                                   const bool   probe)
    {
      force.resize(n_particles());
      return compute_forces(displacement.data(), dt, force.data(), probe);
    }



    template <int dim>
    double
    Subdomain<dim>::compute_forces(const dealii::Tensor<1, dim> *u,
                                   const double                  dt,
                                   dealii::Tensor<1, dim>       *force,
                                   const bool                    probe)
    {
      const unsigned int  n        = n_particles();
      const unsigned int  n_blocks = block_start.size() - 1;
      std::vector<double> energy(n_blocks, 0.0);
      const bool          flagging = fracture_enabled && !probe;
      const bool          rebasing = flagging && parameters.rebasing;
      if (flagging)
        {
          block_flagged.resize(n_blocks);
          for (auto &b : block_flagged)
            b.clear();
        }
      if (rebasing)
        {
          block_rebasing_due.resize(n_blocks);
          for (auto &b : block_rebasing_due)
            b.clear();
        }
      auto collect_flagged = [&]() {
        if (!flagging)
          return;
        flagged.clear();
        for (const auto &b : block_flagged)
          flagged.insert(flagged.end(), b.begin(), b.end());
        if (!rebasing)
          return;
        rebasing_due.clear();
        for (const auto &b : block_rebasing_due)
          rebasing_due.insert(rebasing_due.end(), b.begin(), b.end());
      };
      if (n_blocks == 1)
        {
          std::fill(force, force + n, dealii::Tensor<1, dim>());
          process_block(0,
                        n,
                        dt,
                        probe,
                        u,
                        force,
                        energy[0],
                        flagging ? &block_flagged[0] : nullptr,
                        rebasing ? &block_rebasing_due[0] : nullptr);
          collect_flagged();
          if (flagging)
            std::copy(u, u + n, previous_displacement.begin());
          return energy[0];
        }

      tbb::parallel_for(
        tbb::blocked_range<unsigned int>(0, n_blocks, 1),
        [&](const tbb::blocked_range<unsigned int> &range) {
          for (unsigned int b = range.begin(); b < range.end(); ++b)
            {
              auto &buffer = block_force[b];
              std::fill(buffer.begin() + block_touched[b].first,
                        buffer.begin() + block_touched[b].second,
                        dealii::Tensor<1, dim>());
              process_block(block_start[b],
                            block_start[b + 1],
                            dt,
                            probe,
                            u,
                            buffer.data(),
                            energy[b],
                            flagging ? &block_flagged[b] : nullptr,
                            rebasing ? &block_rebasing_due[b] : nullptr);
            }
        },
        tbb::static_partitioner());
      collect_flagged();
      if (flagging)
        std::copy(u, u + n, previous_displacement.begin());

      // Reduce in block order, so the sum does not depend on scheduling.
      tbb::parallel_for(tbb::blocked_range<unsigned int>(0, n, 4096),
                        [&](const tbb::blocked_range<unsigned int> &range) {
                          for (unsigned int j = range.begin(); j < range.end();
                               ++j)
                            {
                              dealii::Tensor<1, dim> sum;
                              for (unsigned int b = 0; b < n_blocks; ++b)
                                if (j >= block_touched[b].first &&
                                    j < block_touched[b].second)
                                  sum += block_force[b][j];
                              force[j] = sum;
                            }
                        });
      double total = 0;
      for (const double e : energy)
        total += e;
      return total;
    }



    template <int dim>
    void
    Subdomain<dim>::set_energy_weight(const std::vector<double> &weight)
    {
      AssertThrow(weight.size() == n_particles(),
                  dealii::ExcDimensionMismatch(weight.size(), n_particles()));
      weighted_volume.resize(n_particles());
      for (unsigned int i = 0; i < n_particles(); ++i)
        {
          const double rho = library[material_of(i)].reference_density();
          if (!(weight[i] > 0 && weight[i] <= 1))
            throw InputError("Coupling/Overlap width",
                             "particle " + std::to_string(i) + " at " +
                               point_string(cloud.position[i]) +
                               " would get the energy weight " +
                               std::to_string(weight[i]) +
                               " (allowed: (0, 1]); the overlap band "
                               "reaches the particle row next to the FE "
                               "side");
          weighted_volume[i] = weight[i] * particle_volume[i];
          lumped_mass[i]     = rho * weighted_volume[i];
          if (!stabilization_factor.empty())
            stabilization_factor[i] *= weight[i];
        }
    }



    template <int dim>
    void
    Subdomain<dim>::set_state_variable(
      const unsigned int                                       material,
      const unsigned int                                       component,
      const std::function<double(const dealii::Point<dim> &)> &value)
    {
      AssertIndexRange(component, n_state);
      tbb::parallel_for(tbb::blocked_range<unsigned int>(0, n_particles(), 64),
                        [&](const tbb::blocked_range<unsigned int> &range) {
                          for (unsigned int i = range.begin(); i < range.end();
                               ++i)
                            if (material_of(i) == material)
                              state[std::size_t(i) * n_state + component] =
                                value(cloud.position[i]);
                        });
    }



    template <int dim>
    double
    Subdomain<dim>::max_wave_speed(dealii::Point<dim> *where) const
    {
      double       c       = 0;
      unsigned int fastest = 0;
      for (unsigned int i = 0; i < n_particles(); ++i)
        if (!is_released(i))
          {
            const double c_i = library[material_of(i)].wave_speed(
              F[i], state.data() + std::size_t(i) * n_state);
            if (c_i > c)
              {
                c       = c_i;
                fastest = i;
              }
          }
      if (where != nullptr && n_particles() > 0)
        *where = cloud.position[fastest];
      return c;
    }



    template <int dim>
    CSRRows<double>
    Subdomain<dim>::shape_values_at(
      const std::vector<dealii::Point<dim>> &x) const
    {
      const std::vector<double>   &radius = support_radius;
      const NeighborSearch<dim>    search(cloud.position, radius);
      const MLSShapeFunctions<dim> mls(
        Kernel{parameters.kernel, parameters.exponential_shape});
      CSRRows<double>         rows;
      std::vector<index_type> neighbors;
      std::vector<double>     values;
      for (const auto &p : x)
        {
          search.find_covering_nodes(p, neighbors);
          try
            {
              mls.compute(
                p, neighbors, cloud.position, radius, values, nullptr);
            }
          catch (const SingularMomentMatrix &e)
            {
              throw InputError("EFG/Dilation",
                               "EFG/Dilation = " +
                                 std::to_string(parameters.dilation) +
                                 " is too small for the linear MLS basis at "
                                 "the point " +
                                 point_string(p) + " (" +
                                 std::to_string(e.n_nonzero_weights()) +
                                 " supports cover it)");
            }
          rows.node.insert(rows.node.end(), neighbors.begin(), neighbors.end());
          rows.coefficient.insert(rows.coefficient.end(),
                                  values.begin(),
                                  values.end());
          rows.start.push_back(rows.node.size());
        }
      return rows;
    }



    template <int dim>
    typename Subdomain<dim>::Vector
    Subdomain<dim>::physical_displacement() const
    {
      Vector u = values_at_particles(displacement);
      if (!displacement_offset.empty())
        for (unsigned int i = 0; i < n_particles(); ++i)
          u[i] += displacement_offset[i];
      return u;
    }



    template <int dim>
    typename Subdomain<dim>::Vector
    Subdomain<dim>::physical_velocity() const
    {
      return values_at_particles(velocity);
    }



    template <int dim>
    typename Subdomain<dim>::Vector
    Subdomain<dim>::values_at_particles(const Vector &nodal) const
    {
      Vector result(n_particles());
      for (unsigned int i = 0; i < n_particles(); ++i)
        for (unsigned int k = gradient.start[i]; k < gradient.start[i + 1]; ++k)
          result[i] += value[k] * nodal[gradient.node[k]];
      return result;
    }



    template <int dim>
    std::vector<std::array<double, 3>>
    Subdomain<dim>::current_positions() const
    {
      const Vector                       u = physical_displacement();
      std::vector<std::array<double, 3>> x(n_particles(), {{0, 0, 0}});
      for (unsigned int i = 0; i < n_particles(); ++i)
        for (unsigned int d = 0; d < dim; ++d)
          x[i][d] = cloud.position[i][d] + u[i][d];
      return x;
    }



    template <int dim>
    double
    Subdomain<dim>::total_volume() const
    {
      return std::accumulate(particle_volume.begin(),
                             particle_volume.end(),
                             0.0);
    }



    template <int dim>
    double
    Subdomain<dim>::integrate_state(const std::vector<int> &slot) const
    {
      AssertDimension(slot.size(), library.size());
      const std::vector<double> &V =
        weighted_volume.empty() ? particle_volume : weighted_volume;
      double sum = 0;
      for (unsigned int i = 0; i < n_particles(); ++i)
        {
          const int component = slot[material_of(i)];
          if (component >= 0)
            sum += V[i] * state[std::size_t(i) * n_state + component];
        }
      return sum;
    }



#define INSTANTIATE(dim) template class Subdomain<dim>;
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
