#include <deal.II/base/function.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/vector.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <spall/base/input_error.h>
#include <spall/base/point_string.h>
#include <spall/checkpoint/archive.h>
#include <spall/coupling/ties.h>
#include <spall/efg/lattice_particles.h>
#include <spall/mesh/triangulation.h>
#include <spall/model/boundary_sources.h>
#include <spall/model/model.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

namespace Spall
{
  namespace
  {
    /**
     * Refuse a mesh (Region = mesh) with fewer than 2 cells across the
     * smallest extent of the body's bounding box @p box, the cells being
     * of about the median of @p cell_sizes (units: m): so coarse a mesh
     * leaves the particles' supports uncovered or the elements unable to
     * bend, and the errors that follow would blame something else.
     */
    template <int dim>
    void
    check_cells_across(const dealii::BoundingBox<dim> &box,
                       std::vector<double>             cell_sizes,
                       const EFG::GeometryParameters  &geometry)
    {
      if (cell_sizes.empty())
        return;
      unsigned int axis = 0;
      for (unsigned int d = 1; d < dim; ++d)
        if (box.side_length(d) < box.side_length(axis))
          axis = d;
      const double extent = box.side_length(axis);
      auto         middle = cell_sizes.begin() + cell_sizes.size() / 2;
      std::nth_element(cell_sizes.begin(), middle, cell_sizes.end());
      const double h = *middle;
      if (extent >= 2 * h)
        return;
      std::ostringstream message;
      message << std::setprecision(3) << "the mesh of '" << geometry.mesh_file
              << "'";
      if (geometry.mesh_size > 0)
        message << " (Mesh size " << geometry.mesh_size << " m)";
      message << " has cells of about " << h
              << " m (the median), more than half of the body's smallest "
                 "extent, "
              << extent << " m along " << char('x' + axis) << " (bounding box "
              << point_string(box.get_boundary_points().first) << " to "
              << point_string(box.get_boundary_points().second)
              << "): fewer than 2 cells across it, which no particle "
                 "support or element resolves; use a mesh size of at most "
              << extent / 2 << " m (4 or more cells across are usual)";
      throw InputError(geometry.mesh_size > 0 ? "Geometry/Mesh/Mesh size"
                                              : "Geometry/Mesh/File name",
                       message.str());
    }



    /** The bounding box of the cells of @p cloud (of their face points). */
    template <int dim>
    dealii::BoundingBox<dim>
    cell_bounding_box(const EFG::ParticleCloud<dim> &cloud)
    {
      const auto &points =
        cloud.face_point.empty() ? cloud.position : cloud.face_point;
      return dealii::BoundingBox<dim>(points);
    }
    /**
     * The largest eigenvalue of M^-1 K by power iteration (@p iterations
     * steps) of the nodes at @p x with spacings @p h and masses @p m; K z
     * from @p force (the internal force for a displacement increment,
     * probing). The start is a checkerboard on the node spacing in every
     * component (close to the highest mode of a lattice): nodes for which
     * @p on_vertex holds sit on the lattice points (FE vertices), the
     * others at the cell centres (particles); nodes for which @p held
     * holds stay at 0. Collective over @p communicator.
     */
    template <int dim>
    double
    power_iteration(
      const std::vector<dealii::Point<dim>>   &x,
      const std::vector<double>               &h,
      const std::vector<double>               &m,
      const std::function<bool(unsigned int)> &on_vertex,
      const std::function<bool(unsigned int)> &held,
      const std::function<void(const std::vector<dealii::Tensor<1, dim>> &,
                               std::vector<dealii::Tensor<1, dim>> &)> &force,
      const unsigned int iterations,
      const MPI_Comm     communicator)
    {
      using dealii::Utilities::MPI::max;
      using dealii::Utilities::MPI::min;
      using dealii::Utilities::MPI::sum;
      using Vector         = std::vector<dealii::Tensor<1, dim>>;
      const unsigned int n = x.size();
      Vector             z(n);
      double             h_min = std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < n; ++i)
        {
          long parity = 0;
          for (unsigned int d = 0; d < dim; ++d)
            {
              const double s = x[i][d] / h[i];
              parity +=
                on_vertex(i) ? std::lround(s) : std::lround(std::floor(s));
            }
          // The perturbation depends on the position only, so that the
          // estimate does not depend on the numbering (nor on the ranks).
          double phase = 1.0;
          for (unsigned int d = 0; d < dim; ++d)
            phase += (7.1 + 3.3 * d) * x[i][d] / h[i];
          for (unsigned int d = 0; d < dim; ++d)
            z[i][d] = ((parity + d) % 2 == 0 ? 1.0 : -1.0) *
                      (1.0 + 0.1 * std::sin(phase + d));
          if (held(i))
            z[i] = dealii::Tensor<1, dim>();
          h_min = std::min(h_min, h[i]);
        }
      h_min = min(h_min, communicator);

      Vector dz(n), f0, f1;
      force(dz, f0);
      double lambda = 0;
      for (unsigned int it = 0; it < iterations; ++it)
        {
          double zmax = 0;
          for (const auto &zi : z)
            zmax = std::max(zmax, zi.norm());
          zmax                 = max(zmax, communicator);
          const double epsilon = 1e-7 * h_min / zmax;
          for (unsigned int i = 0; i < n; ++i)
            dz[i] = epsilon * z[i];
          force(dz, f1);
          double zKz = 0, zMz = 0, norm = 0;
          for (unsigned int i = 0; i < n; ++i)
            {
              const dealii::Tensor<1, dim> Kz = -(f1[i] - f0[i]) / epsilon;
              zKz += z[i] * Kz;
              zMz += m[i] * z[i].norm_square();
              z[i] = held(i) ? dealii::Tensor<1, dim>() : Kz / m[i];
              norm = std::max(norm, z[i].norm());
            }
          zKz  = sum(zKz, communicator);
          zMz  = sum(zMz, communicator);
          norm = max(norm, communicator);
          if (zMz > 0)
            lambda = std::max(lambda, zKz / zMz);
          if (!(norm > 0))
            break;
          for (auto &zi : z)
            zi /= norm;
        }
      return lambda;
    }
  } // namespace



  Discretization
  parse_discretization(const std::string &name)
  {
    if (name == "efg")
      return Discretization::efg;
    if (name == "fe")
      return Discretization::fe;
    if (name == "coupled")
      return Discretization::coupled;
    throw InputError("Discretization",
                     "unknown discretisation '" + name +
                       "'; allowed: efg, fe, coupled");
  }



  std::string
  to_string(const Discretization discretization)
  {
    switch (discretization)
      {
        case Discretization::efg:
          return "efg";
        case Discretization::fe:
          return "fe";
        default:
          return "coupled";
      }
  }



  void
  ModelParameters::parse_parameters(dealii::ParameterHandler &prm,
                                    const unsigned int        dim,
                                    const std::string &discretization_name,
                                    const std::string &directory,
                                    const Effects     &effects)
  {
    idealization    = (dim == 3 ? Idealization::three_dimensional
                       : prm.get("Two-dimensional model") == "axisymmetric"
                         ? Idealization::axisymmetric
                         : Idealization::plane_strain);
    scene_directory = directory;
    geometry.parse_parameters(prm, dim, scene_directory);
    efg.parse_parameters(prm);
    discretization = parse_discretization(discretization_name);
    if (discretization != Discretization::efg)
      fe.parse_parameters(prm);
    // Zone and far-field materials need the zone in every discretisation.
    if (discretization == Discretization::coupled ||
        Material::regions_need_zone(prm))
      coupling.parse_parameters(prm, dim);
    boundary_conditions.parse_parameters(prm, dim);
    cracking = effects.cracking;
    if (cracking)
      {
        if (discretization == Discretization::fe)
          throw InputError("Effects/Cracking",
                           "cracks are simulated in the particles (the "
                           "cracking particles method); with Discretization "
                           "= fe there are none: use efg or coupled, or set "
                           "Effects/Cracking = false");
        fracture.parse_parameters(prm);
      }
    contact = effects.contact;
    if (contact)
      projectile.parse_parameters(prm,
                                  dim,
                                  idealization == Idealization::axisymmetric,
                                  effects.friction);
  }



  template <int dim>
  Model<dim>::Model(const ModelParameters   &parameters,
                    const Material::Library &materials,
                    const MPI_Comm           communicator)
    : parameters(parameters)
    , material(materials)
    , communicator(communicator)
  {}



  template <int dim>
  Model<dim>::~Model() = default;



  template <int dim>
  unsigned int
  Model<dim>::n_ranks() const
  {
    return dealii::Utilities::MPI::n_mpi_processes(communicator);
  }



  template <int dim>
  void
  Model<dim>::setup()
  {
    check_ranks();
    dealii::Triangulation<dim> mesh;
    if (parameters.discretization != Discretization::efg)
      create_fe_mesh(mesh);
    create_subdomains(mesh);
    assemble_nodes();
    if (parameters.contact)
      create_contact();
    create_constraints();

    const unsigned int n = n_fe_nodes + n_particles();
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int d = 0; d < dim; ++d)
        velocity[i][d] = conditions->initial_velocity(positions[i], d);
    if (top_level() > 0)
      check_subcycling();
    if (contact)
      velocity[contact->node()] = contact->projectile().initial_velocity();

    // The bounding box, before the particles' faces are released.
    std::vector<dealii::Point<dim>> corners(positions.begin(),
                                            positions.begin() + n_fe_nodes);
    if (particle_domain)
      {
        const auto box = cell_bounding_box(particle_domain->particles());
        corners.push_back(box.get_boundary_points().first);
        corners.push_back(box.get_boundary_points().second);
      }
    dealii::Point<dim> lower, upper;
    for (unsigned int d = 0; d < dim; ++d)
      {
        lower[d] = std::numeric_limits<double>::max();
        upper[d] = -std::numeric_limits<double>::max();
        for (const auto &x : corners)
          {
            lower[d] = std::min(lower[d], x[d]);
            upper[d] = std::max(upper[d], x[d]);
          }
        lower[d] = -dealii::Utilities::MPI::max(-lower[d], communicator);
        upper[d] = dealii::Utilities::MPI::max(upper[d], communicator);
      }
    reference_box = dealii::BoundingBox<dim>(std::make_pair(lower, upper));
  }



  template <int dim>
  void
  Model<dim>::release_setup_data()
  {
    if (particle_domain)
      particle_domain->release_cell_faces();
  }



  template <int dim>
  Warnings
  Model<dim>::plausibility_warnings() const
  {
    Warnings warnings =
      conversion ? conversion->plausibility_warnings() : Warnings();
    if (particle_domain && particle_domain->rebasing())
      warnings.emplace_back(
        "EFG/Re-basing",
        "re-basing is experimental: it is exact for homogeneous "
        "deformation, but under strongly inhomogeneous deformation (a "
        "sheared block at gamma = 0.45, a block compressed beyond 45 %) "
        "the re-based rows break the integration constraint of nodal "
        "integration and the run goes unstable (doc/theory.md §17)");
    return warnings;
  }



  template <int dim>
  bool
  Model<dim>::in_body(const dealii::Point<dim> &x) const
  {
    if (fe_domain && !fe_domain->shape_values_at({x}).row[0].empty())
      return true;
    return particle_domain &&
           EFG::in_some_cell(particle_domain->particles(), x);
  }



  template <int dim>
  void
  Model<dim>::check_ranks() const
  {
    const auto mode = parameters.discretization;
    if (mode != Discretization::fe && n_ranks() > 1)
      throw InputError("Discretization",
                       "Discretization = " + to_string(mode) +
                         " runs on one MPI rank only for now (the "
                         "particles are not distributed), but " +
                         std::to_string(n_ranks()) +
                         " ranks were started; run it without mpirun, or "
                         "use Discretization = fe to run on several ranks");
  }



  template <int dim>
  void
  Model<dim>::create_fe_mesh(dealii::Triangulation<dim> &mesh) const
  {
    const auto &geometry = parameters.geometry;
    using Region         = EFG::GeometryParameters::Region;
    if (geometry.region == Region::box)
      {
        dealii::Point<dim> lower, upper;
        for (unsigned int d = 0; d < dim; ++d)
          {
            lower[d] = geometry.lower_corner[d];
            upper[d] = geometry.upper_corner[d];
          }
        // A coupled model's far field is Coupling/Particles per cell edge
        // times coarser than the particles its zone cells become.
        const double cell_size =
          parameters.discretization == Discretization::coupled
            ? geometry.spacing * parameters.coupling.particles_per_edge
            : geometry.spacing;
        const auto n = EFG::lattice_subdivisions<dim>(lower, upper, cell_size);
        dealii::GridGenerator::subdivided_hyper_rectangle(
          mesh,
          std::vector<unsigned int>(n.begin(), n.end()),
          lower,
          upper,
          true);
      }
    else if (geometry.region == Region::mesh)
      {
        try
          {
            Mesh::create_triangulation<dim>(geometry.mesh_file,
                                            geometry.mesh_size,
                                            geometry.mesh_parameters,
                                            mesh);
          }
        catch (const InputError &)
          {
            throw;
          }
        catch (const std::exception &e)
          {
            throw InputError("Geometry/Mesh/File name", e.what());
          }
        std::vector<double> sizes;
        for (const auto &cell : mesh.active_cell_iterators())
          sizes.push_back(std::pow(cell->measure(), 1. / dim));
        std::vector<dealii::Point<dim>> vertices;
        for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
          if (mesh.get_used_vertices()[v])
            vertices.push_back(mesh.get_vertices()[v]);
        check_cells_across(dealii::BoundingBox<dim>(vertices),
                           std::move(sizes),
                           geometry);
      }
    else
      throw InputError("Geometry/Region",
                       "Discretization = " +
                         to_string(parameters.discretization) +
                         " needs Region = box or mesh (the FE far "
                         "field is meshed with hexahedra); mesh the "
                         "cylinder with gmsh and use Region = mesh");
  }



  template <int dim>
  void
  Model<dim>::create_subdomains(const dealii::Triangulation<dim> &mesh)
  {
    const auto &efg  = parameters.efg;
    const auto  mode = parameters.discretization;
    // Zone and far-field materials: a point is in the zone if its reference
    // position (a cell's centre) is; the particles of a coupled model are
    // the zone's cells.
    std::function<bool(const dealii::Point<dim> &)> in_zone;
    if (material.needs_zone())
      {
        const Coupling::Zone<dim> zone(parameters.coupling);
        in_zone = [zone](const dealii::Point<dim> &x) {
          return zone.contains(x);
        };
      }
    if (mode == Discretization::efg)
      {
        EFG::ParticleCloud<dim> cloud =
          EFG::make_particle_cloud<dim>(parameters.geometry,
                                        parameters.idealization,
                                        efg.face_quadrature_points);
        if (parameters.geometry.region == EFG::GeometryParameters::Region::mesh)
          {
            std::vector<double> sizes;
            for (const double measure : cloud.cell_measure)
              sizes.push_back(std::pow(measure, 1. / dim));
            check_cells_across(cell_bounding_box(cloud),
                               std::move(sizes),
                               parameters.geometry);
          }
        particle_domain = std::make_unique<EFG::Subdomain<dim>>(
          efg, parameters.idealization, material, std::move(cloud));
      }
    else if (mode == Discretization::coupled)
      {
        conversion = std::make_unique<Coupling::Conversion<dim>>(
          Coupling::convert_zone(mesh,
                                 parameters.coupling,
                                 2 * efg.dilation,
                                 efg.face_quadrature_points));
        if (conversion->fe_mesh->n_active_cells() == 0)
          throw InputError("Coupling/Zone shape",
                           "the EFG zone covers the whole body; use "
                           "Discretization = efg");
        particle_domain =
          std::make_unique<EFG::Subdomain<dim>>(efg,
                                                parameters.idealization,
                                                material,
                                                std::move(
                                                  conversion->particles));
      }
    if (particle_domain && in_zone)
      particle_domain->set_zone(
        mode == Discretization::coupled
          ? [](const dealii::Point<dim> &) { return true; }
          : in_zone);
    if (particle_domain)
      {
        // Re-basing rebuilds rows during the run as fracture does.
        if (parameters.cracking || parameters.efg.rebasing)
          particle_domain->enable_fracture();
        particle_domain->setup();
      }
    if (parameters.cracking)
      {
        // The particles' materials with a damage variable can crack.
        const std::vector<int>          damage = material.slots("damage");
        const std::vector<unsigned int> count =
          particle_domain->material_counts();
        bool can_crack = false;
        for (unsigned int k = 0; k < damage.size(); ++k)
          can_crack = can_crack || (damage[k] >= 0 && count[k] > 0);
        if (!can_crack)
          throw InputError("Effects/Cracking",
                           "a particle cracks when its damage reaches "
                           "Fracture/Critical damage, and " +
                             std::string(material.size() > 1
                                           ? "no material of the particles"
                                           : "this material") +
                             " has a damage variable: use a model with "
                             "damage (viscous damage, HJC) and "
                             "Effects/Damage = true");
        fracture = std::make_unique<Fracture::CrackingParticles<dim>>(
          parameters.fracture, *particle_domain, damage);
      }
    if (mode == Discretization::efg)
      return;

    fe_domain =
      std::make_unique<FE::Subdomain<dim>>(parameters.idealization,
                                           material,
                                           communicator,
                                           parameters.efg.force_blocks,
                                           parameters.fe);
    if (in_zone)
      fe_domain->set_zone(in_zone);
    if (parameters.subcycling_levels > 0)
      {
        // The FE cells a projectile can reach stay on the global step:
        // those within a diameter of its flight line (plus their own
        // diameter, for their vertices). compute_forces() stops the run if
        // it touches a vertex elsewhere.
        std::function<bool(const dealii::Point<dim> &, double)> reach;
        if (parameters.contact)
          {
            const Contact::Projectile<dim> projectile(parameters.projectile);
            const dealii::Point<dim>       tip = projectile.initial_tip();
            const dealii::Tensor<1, dim>   e =
              projectile.initial_velocity() /
              projectile.initial_velocity().norm();
            const double d = projectile.shape().diameter();
            reach = [tip, e, d](const dealii::Point<dim> &x, const double h) {
              const dealii::Tensor<1, dim> r = x - tip;
              return (r - (r * e) * e).norm() <= d + h;
            };
          }
        fe_domain->set_subcycling(parameters.subcycling_levels,
                                  reach,
                                  particle_domain ? particle_eigenvalue()
                                                  : 0.0);
      }
    if (conversion)
      {
        const Coupling::Conversion<dim> *c = conversion.get();
        fe_domain->setup(*conversion->fe_mesh,
                         [c](const dealii::Point<dim> &x) {
                           return c->fe_weight(x);
                         });
        // The subdomain sorted its particles (Morton order).
        std::vector<double> weight(particle_domain->n_particles());
        const auto         &order = particle_domain->original_index();
        for (unsigned int i = 0; i < weight.size(); ++i)
          weight[i] = 1.0 - conversion->particle_fe_weight[order[i]];
        particle_domain->set_energy_weight(weight);
      }
    else
      fe_domain->setup(mesh);
    n_fe_nodes = fe_domain->n_nodes();
  }



  template <int dim>
  void
  Model<dim>::assemble_nodes()
  {
    const unsigned int n = n_nodes();
    positions.clear();
    lumped_mass.clear();
    spacing.clear();
    if (fe_domain)
      {
        positions   = fe_domain->node_positions();
        lumped_mass = fe_domain->mass();
        spacing     = fe_domain->node_spacing();
      }
    if (particle_domain)
      {
        const auto &cloud = particle_domain->particles();
        positions.insert(positions.end(),
                         cloud.position.begin(),
                         cloud.position.end());
        lumped_mass.insert(lumped_mass.end(),
                           particle_domain->mass().begin(),
                           particle_domain->mass().end());
        spacing.insert(spacing.end(),
                       cloud.spacing.begin(),
                       cloud.spacing.end());
      }
    displacement.assign(n, dealii::Tensor<1, dim>());
    velocity.assign(n, dealii::Tensor<1, dim>());
  }



  template <int dim>
  void
  Model<dim>::create_contact()
  {
    const Contact::Projectile<dim> projectile(parameters.projectile);
    const index_type               node = n_nodes();
    positions.push_back(projectile.initial_tip());
    lumped_mass.push_back(projectile.mass());
    spacing.push_back(projectile.shape().diameter());
    displacement.emplace_back();
    velocity.emplace_back();

    // The target: the particles at their physical positions x = X +
    // sum_J N_J u_J and, so that the projectile meets the surface and not
    // the particle centres half a spacing inside it, the centres of the
    // particle cells' boundary faces (not of the coupling interface, which
    // lies inside the body); and the FE boundary vertices. A particle's
    // mass is shared by its points, so that the penalty springs on it add
    // up to one point's.
    Contact::TargetPoints<dim> points;
    double                     largest_spacing = 0;
    if (particle_domain)
      {
        const auto &cloud = particle_domain->particles();
        std::vector<EFG::BoundaryFace<dim>> faces;
        for (const auto &face : EFG::boundary_faces(cloud))
          if (face.boundary_id != Coupling::interface_boundary_id)
            faces.push_back(face);
        std::vector<dealii::Point<dim>> x = cloud.position;
        std::vector<unsigned int>       owner(cloud.n_particles());
        std::vector<unsigned int>       n_points(cloud.n_particles(), 1);
        for (unsigned int i = 0; i < cloud.n_particles(); ++i)
          owner[i] = i;
        for (const auto &face : faces)
          {
            x.push_back(face.centre);
            owner.push_back(face.particle);
            ++n_points[face.particle];
          }
        const EFG::CSRRows<double> rows = particle_domain->shape_values_at(x);
        for (unsigned int p = 0; p < x.size(); ++p)
          {
            const unsigned int      i = owner[p];
            std::vector<index_type> nodes;
            std::vector<double>     coefficients;
            for (unsigned int k = rows.start[p]; k < rows.start[p + 1]; ++k)
              {
                nodes.push_back(n_fe_nodes + rows.node[k]);
                coefficients.push_back(rows.coefficient[k]);
              }
            points.add(x[p],
                       lumped_mass[n_fe_nodes + i] / n_points[i],
                       n_fe_nodes + i,
                       nodes,
                       coefficients);
          }
        // Which points belong to which particle, for fracture.
        contact_point_start.assign(cloud.n_particles() + 1, 0);
        for (unsigned int p = 0; p < x.size(); ++p)
          ++contact_point_start[owner[p] + 1];
        for (unsigned int i = 0; i < cloud.n_particles(); ++i)
          contact_point_start[i + 1] += contact_point_start[i];
        contact_point.resize(x.size());
        std::vector<unsigned int> fill(contact_point_start.begin(),
                                       contact_point_start.end() - 1);
        for (unsigned int p = 0; p < x.size(); ++p)
          contact_point[fill[owner[p]]++] = p;
        for (unsigned int i = 0; i < cloud.n_particles(); ++i)
          largest_spacing = std::max(largest_spacing, cloud.spacing[i]);
      }
    if (fe_domain)
      {
        std::set<index_type> vertices;
        for (const unsigned int id : fe_domain->boundary_ids())
          if (id != Coupling::interface_boundary_id)
            for (const auto &entry : fe_domain->boundary_nodes(id))
              vertices.insert(entry.first);
        for (const index_type i : vertices)
          {
            points.add(positions[i], lumped_mass[i], i, {i}, {1.0});
            largest_spacing = std::max(largest_spacing, spacing[i]);
          }
      }
    // The projectile must start outside the body: a point inside it at t
    // = 0 takes a penalty impulse k d in the first step that throws it out
    // at an unphysical speed (with obliquity or yaw the nose tip is not
    // the foremost point, so a tip just outside the face is not enough).
    {
      const dealii::Point<dim> tip   = projectile.initial_tip();
      double                   depth = 0;
      dealii::Point<dim>       deepest;
      for (unsigned int p = 0; p < points.size(); ++p)
        {
          dealii::Tensor<1, dim> n;
          const double           d =
            projectile.signed_distance(points.position[p], tip, n);
          if (-d > depth)
            {
              depth   = -d;
              deepest = points.position[p];
            }
        }
      if (depth > 1e-9 * projectile.shape().diameter())
        {
          std::ostringstream message;
          message << "the projectile overlaps the body at the start: the "
                     "target point at "
                  << point_string(deepest) << " lies " << std::setprecision(4)
                  << depth
                  << " m inside it (the surface points are the particles, "
                     "their cells' boundary face centres and the FE "
                     "boundary vertices). Move the nose back along the "
                     "flight direction by more than that; with obliquity "
                     "or yaw the nose tip is not the projectile's foremost "
                     "point";
          throw InputError("Projectile/Nose position", message.str());
        }
    }
    // A particle's physical displacement differs from its own parameter
    // by less than the variation of u over its support.
    const double margin = 2 * parameters.efg.dilation * largest_spacing;
    contact             = std::make_unique<Contact::PenaltyContact<dim>>(
      projectile, parameters.projectile, std::move(points), node, margin);
  }



  template <int dim>
  void
  Model<dim>::create_constraints()
  {
    sources.clear();
    std::vector<const Constraints::BoundarySource<dim> *> source_pointers;
    if (fe_domain)
      sources.push_back(std::make_unique<MeshBoundary<dim>>(*fe_domain));
    if (particle_domain)
      sources.push_back(
        std::make_unique<ParticleBoundary<dim>>(*particle_domain,
                                                parameters.idealization,
                                                n_fe_nodes,
                                                conversion.get()));
    for (const auto &s : sources)
      source_pointers.push_back(s.get());
    conditions = std::make_unique<Constraints::BoundaryConditions<dim>>(
      parameters.boundary_conditions, source_pointers);
    velocity_constraints = Constraints::VelocityConstraints<dim>();
    conditions->add_constraints(velocity_constraints);

    n_coupling_constraints = 0;
    if (conversion)
      n_coupling_constraints = Coupling::add_ties(*conversion,
                                                  *fe_domain,
                                                  *particle_domain,
                                                  n_fe_nodes,
                                                  velocity_constraints);
    if (contact && parameters.projectile.prescribed_path)
      {
        // v_projectile = v_0 throughout, one constraint per component.
        const auto             v0 = contact->projectile().initial_velocity();
        dealii::Vector<double> values(dim);
        for (unsigned int d = 0; d < dim; ++d)
          values[d] = v0[d];
        projectile_path =
          std::make_unique<dealii::Functions::ConstantFunction<dim>>(values);
        for (unsigned int d = 0; d < dim; ++d)
          velocity_constraints.add(d,
                                   {contact->node()},
                                   {1.0},
                                   positions[contact->node()],
                                   projectile_path.get());
      }
    if (contact && !parameters.projectile.prescribed_path)
      {
        // A symmetry plane through the projectile's axis (the planes of a
        // quarter model) holds it too: the target's other parts, whose
        // lateral forces would cancel the modelled part's, are not there.
        const auto            &body      = contact->projectile();
        const auto             tip       = body.initial_tip();
        const double           tolerance = 1e-6 * body.shape().diameter();
        std::set<unsigned int> axes;
        for (const auto *source : source_pointers)
          for (const auto &point : source->constraint_points(
                 parameters.boundary_conditions.symmetry))
            for (unsigned int d = 0; d < dim; ++d)
              if (std::abs(point.normal[d]) > 0.999 &&
                  std::abs(body.axis()[d]) < 1e-12 &&
                  std::abs(tip[d] - point.location[d]) <= tolerance)
                axes.insert(d);
        for (const unsigned int d : axes)
          velocity_constraints.add(
            d, {contact->node()}, {1.0}, positions[contact->node()], nullptr);
      }
    try
      {
        velocity_constraints.initialize(lumped_mass);
      }
    catch (const std::runtime_error &e)
      {
        throw InputError("Boundary conditions", e.what());
      }

    // Which constraints hold which particle, for fracture and re-basing.
    if (rebuilds_rows())
      {
        const unsigned int                     n = n_particles();
        std::vector<std::vector<unsigned int>> of(n);
        for (unsigned int r = 0; r < velocity_constraints.n_constraints(); ++r)
          for (const index_type J : velocity_constraints.row(r).node)
            if (J >= n_fe_nodes && J < n_fe_nodes + n)
              of[J - n_fe_nodes].push_back(r);
        index_constraint_rows(of);
      }
  }



  template <int dim>
  void
  Model<dim>::index_constraint_rows(std::vector<std::vector<unsigned int>> &of)
  {
    constraint_row.clear();
    constraint_row_start.assign(1, 0);
    for (auto &list : of)
      {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
        constraint_row.insert(constraint_row.end(), list.begin(), list.end());
        constraint_row_start.push_back(constraint_row.size());
      }
  }



  template <int dim>
  void
  Model<dim>::update_constraint_rows(const std::vector<unsigned int> &changed)
  {
    std::vector<unsigned int> rows;
    for (const unsigned int i : changed)
      rows.insert(rows.end(),
                  constraint_row.begin() + constraint_row_start[i],
                  constraint_row.begin() + constraint_row_start[i + 1]);
    if (rows.empty())
      return;
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    // Each row's particle part is sum_J N_J(y) v_J at its location y, with
    // the sign it has in the row (+ for a boundary condition, - for a tie);
    // the nearest particle that is not released is the fallback owner (a
    // tie must not hold the far field to a fragment).
    const index_type first = n_fe_nodes, end = n_fe_nodes + n_particles();
    const auto      &X = particle_domain->particles().position;
    std::vector<dealii::Point<dim>> y;
    std::vector<unsigned int>       owner;
    std::vector<double>             sign;
    for (const unsigned int r : rows)
      {
        const auto  &row     = velocity_constraints.row(r);
        double       sum     = 0;
        double       nearest = std::numeric_limits<double>::max();
        unsigned int own     = 0;
        for (std::size_t k = 0; k < row.node.size(); ++k)
          if (row.node[k] >= first && row.node[k] < end)
            {
              sum += row.coefficient[k];
              const unsigned int J = row.node[k] - first;
              const double       d = X[J].distance_square(row.location) +
                               (particle_domain->is_released(J) ? 1e300 : 0);
              if (d < nearest)
                {
                  nearest = d;
                  own     = J;
                }
            }
        y.push_back(row.location);
        owner.push_back(own);
        sign.push_back(sum < 0 ? -1.0 : 1.0);
      }
    const EFG::CSRRows<double> values = particle_domain->shape_values_at(
      y, owner, [](const index_type, const dealii::Point<dim> &) {
        return true;
      });
    for (unsigned int k = 0; k < rows.size(); ++k)
      {
        std::vector<index_type> nodes;
        std::vector<double>     coefficients;
        for (unsigned int j = values.start[k]; j < values.start[k + 1]; ++j)
          {
            nodes.push_back(first + values.node[j]);
            coefficients.push_back(sign[k] * values.coefficient[j]);
          }
        velocity_constraints.replace_entries(
          rows[k], first, end, nodes, coefficients);
      }
    velocity_constraints.refresh();
    // The rows may now hold other particles: index them too.
    std::vector<std::vector<unsigned int>> of(n_particles());
    for (unsigned int i = 0; i < n_particles(); ++i)
      of[i].assign(constraint_row.begin() + constraint_row_start[i],
                   constraint_row.begin() + constraint_row_start[i + 1]);
    for (unsigned int k = 0; k < rows.size(); ++k)
      for (unsigned int j = values.start[k]; j < values.start[k + 1]; ++j)
        of[values.node[j]].push_back(rows[k]);
    index_constraint_rows(of);
  }



  template <int dim>
  unsigned int
  Model<dim>::n_particles() const
  {
    return particle_domain ? particle_domain->n_particles() : 0;
  }



  template <int dim>
  std::size_t
  Model<dim>::n_fe_cells() const
  {
    return fe_domain ? fe_domain->n_global_cells() : 0;
  }



  template <int dim>
  unsigned int
  Model<dim>::n_band_cells() const
  {
    return conversion ? conversion->n_band_cells : 0;
  }



  template <int dim>
  double
  Model<dim>::compute_forces(const double       dt,
                             Vector            &force,
                             const bool         probe,
                             const unsigned int level)
  {
    force.resize(n_nodes());
    if (fe_domain)
      fe_domain->compute_forces(
        displacement.data(), dt, force.data(), probe, level);
    double stabilization = 0;
    if (particle_domain)
      stabilization = particle_domain->compute_forces(
        displacement.data() + n_fe_nodes, dt, force.data() + n_fe_nodes, probe);
    if (rebuilds_rows() && !probe)
      {
        time += dt;
        update_fracture();
      }
    if (contact)
      {
        force[contact->node()] = dealii::Tensor<1, dim>();
        contact->add_forces(displacement, velocity, dt, force, probe);
        if (!node_level.empty() && !probe)
          for (const index_type i : contact->touched_nodes())
            if (i < n_fe_nodes && node_level[i] > 0)
              {
                std::ostringstream message;
                message << "the projectile touched the FE vertex at "
                        << point_string(positions[i])
                        << ", which is on subcycling level "
                        << int(node_level[i]) << " (it advances every "
                        << (1u << node_level[i])
                        << " steps): only the FE cells within a diameter of "
                           "the flight line stay on every step; it has left "
                           "its line (obliquity, ricochet). Set "
                           "Time/Subcycling = false, or make the EFG zone "
                           "wider";
                throw std::runtime_error(message.str());
              }
      }
    return stabilization;
  }



  template <int dim>
  void
  Model<dim>::check_subcycling()
  {
    node_level.assign(n_nodes(), 0);
    const auto &fe_level = fe_domain->node_levels();
    std::copy(fe_level.begin(), fe_level.end(), node_level.begin());
    // A coupling row moves its nodes together at every step: its FE
    // nodes (those of the overlap band) are on the global step.
    for (unsigned int r = 0; r < velocity_constraints.n_constraints(); ++r)
      {
        const auto &row = velocity_constraints.row(r);
        if (row.node.size() < 2)
          continue;
        for (const index_type i : row.node)
          if (i < n_fe_nodes && node_level[i] > 0)
            {
              std::ostringstream message;
              message << "the FE node at " << point_string(positions[i])
                      << " is on subcycling level " << int(node_level[i])
                      << " (it advances every " << (1u << node_level[i])
                      << " steps) and in a constraint that ties it to other "
                         "nodes at every step; only the overlap band's "
                         "nodes can be tied";
              throw InputError("Time/Subcycling", message.str());
            }
      }
  }



  template <int dim>
  double
  Model<dim>::particle_eigenvalue()
  {
    // The particles alone, free where the far field will be.
    const auto &cloud = particle_domain->particles();
    return power_iteration<dim>(
      cloud.position,
      cloud.spacing,
      particle_domain->mass(),
      [](const unsigned int) { return false; },
      [](const unsigned int) { return false; },
      [&](const Vector &dz, Vector &f) {
        f.resize(dz.size());
        particle_domain->compute_forces(dz.data(), 0.0, f.data(), true);
      },
      40,
      communicator);
  }



  template <int dim>
  std::vector<std::size_t>
  Model<dim>::cells_per_level() const
  {
    return fe_domain ? fe_domain->cells_per_level()
                     : std::vector<std::size_t>();
  }



  template <int dim>
  double
  Model<dim>::hourglass_energy() const
  {
    return fe_domain && parameters.fe.reduced() ? fe_domain->hourglass_energy()
                                                : 0.0;
  }



  template <int dim>
  bool
  Model<dim>::reduced_integration() const
  {
    return fe_domain && parameters.fe.reduced();
  }



  template <int dim>
  double
  Model<dim>::released_kinetic_energy() const
  {
    double energy = 0;
    if (fracture)
      for (unsigned int i = 0; i < n_particles(); ++i)
        if (particle_domain->is_released(i))
          energy += 0.5 * lumped_mass[n_fe_nodes + i] *
                    velocity[n_fe_nodes + i].norm_square();
    return energy;
  }



  template <int dim>
  bool
  Model<dim>::rebuilds_rows() const
  {
    return fracture || (particle_domain && particle_domain->rebasing());
  }



  template <int dim>
  void
  Model<dim>::update_fracture()
  {
    std::vector<unsigned int> changed, constraints_changed;
    if (fracture)
      {
        changed = fracture->update(time);
        // Boundary conditions and ties see releases, not cracks: the FE
        // part of the band never cracks and carries the load across a
        // crack there anyway, and a system whose rows stay fixed between
        // releases keeps its factorisation (doc/theory.md §16).
        constraints_changed = fracture->released_by_last_update();
      }
    if (particle_domain->rebasing())
      {
        // The rows past the Re-basing strain that fracture has not just
        // rebuilt (and so re-based) already. The constraint rows keep their
        // shape functions, as they do across cracks: they change with
        // releases only (doc/theory.md §17).
        std::vector<unsigned int> due;
        std::set_difference(particle_domain->due_for_rebasing().begin(),
                            particle_domain->due_for_rebasing().end(),
                            changed.begin(),
                            changed.end(),
                            std::back_inserter(due));
        if (!due.empty())
          {
            particle_domain->rebuild_rows(
              due,
              fracture ? fracture->visibility()
                       : [](const index_type, const dealii::Point<dim> &) {
                           return true;
                         });
            std::vector<unsigned int> merged;
            std::merge(changed.begin(),
                       changed.end(),
                       due.begin(),
                       due.end(),
                       std::back_inserter(merged));
            changed.swap(merged);
          }
      }
    if (changed.empty())
      return;
    update_constraint_rows(constraints_changed);
    if (!contact)
      return;
    // The contact points of the changed particles, with the shape
    // functions as cut by the cracks; released particles leave the
    // contact (mass 0), as eroded elements do.
    Contact::TargetPoints<dim>     &target = contact->target_for_update();
    std::vector<unsigned int>       which, owner;
    std::vector<dealii::Point<dim>> x;
    for (const unsigned int i : changed)
      for (unsigned int k = contact_point_start[i];
           k < contact_point_start[i + 1];
           ++k)
        {
          which.push_back(contact_point[k]);
          owner.push_back(i);
        }
    std::vector<unsigned int> order(which.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
      return which[a] < which[b];
    });
    std::vector<unsigned int> sorted_which, sorted_owner;
    for (const unsigned int k : order)
      {
        sorted_which.push_back(which[k]);
        sorted_owner.push_back(owner[k]);
        x.push_back(target.position[which[k]]);
      }
    EFG::CSRRows<double> rows = particle_domain->shape_values_at(
      x,
      sorted_owner,
      fracture
        ? fracture->visibility()
        : [](const index_type, const dealii::Point<dim> &) { return true; });
    for (auto &J : rows.node)
      J += n_fe_nodes;
    std::vector<double> masses(sorted_which.size());
    for (unsigned int k = 0; k < sorted_which.size(); ++k)
      {
        const unsigned int p = sorted_which[k];
        masses[k] =
          particle_domain->is_released(sorted_owner[k]) ? 0.0 : target.mass[p];
        // The point must not jump: its reference position absorbs the
        // difference between the old and the new rows' displacement.
        dealii::Tensor<1, dim> jump;
        for (unsigned int j = target.start[p]; j < target.start[p + 1]; ++j)
          jump += target.coefficient[j] * displacement[target.node[j]];
        for (unsigned int j = rows.start[k]; j < rows.start[k + 1]; ++j)
          jump -= rows.coefficient[j] * displacement[rows.node[j]];
        target.position[p] += jump;
      }
    target.replace(
      sorted_which, rows.start, rows.node, rows.coefficient, masses);
  }



  template <int dim>
  double
  Model<dim>::max_eigenvalue_estimate(const unsigned int iterations,
                                      const unsigned int min_level)
  {
    // Subcycling: the nodes of levels min_level and up, the others held
    // (fixed) as they are while those advance.
    const Vector u0     = displacement;
    const double lambda = power_iteration<dim>(
      positions,
      spacing,
      lumped_mass,
      [this](const unsigned int i) { return i < n_fe_nodes; },
      [&](const unsigned int i) {
        return min_level > 0 && node_level[i] < min_level;
      },
      [&](const Vector &dz, Vector &f) {
        for (unsigned int i = 0; i < dz.size(); ++i)
          displacement[i] = u0[i] + dz[i];
        compute_forces(0.0, f, true);
      },
      iterations,
      communicator);
    displacement = u0;
    return lambda;
  }



  template <int dim>
  double
  Model<dim>::max_wave_speed(dealii::Point<dim> *where) const
  {
    double             c = 0;
    dealii::Point<dim> fe_where, efg_where;
    // Where it is costs a cell lookup: only when asked.
    if (fe_domain)
      c = fe_domain->max_wave_speed(where ? &fe_where : nullptr);
    if (particle_domain)
      {
        const double c_efg =
          particle_domain->max_wave_speed(where ? &efg_where : nullptr);
        if (c_efg > c || !fe_domain)
          {
            c        = c_efg;
            fe_where = efg_where;
          }
      }
    if (where != nullptr)
      *where = fe_where;
    return c;
  }



  template <int dim>
  double
  Model<dim>::far_field_strength_ratio(dealii::Point<dim> &where) const
  {
    // A material without a threshold (NaN for the virgin state) costs no
    // pass over the far field.
    Material::Tensor2 identity;
    for (unsigned int d = 0; d < 3; ++d)
      identity[d][d] = 1;
    const Material::Interface &zone = material[material.zone_material()];
    if (!fe_domain || !particle_domain ||
        std::isnan(zone.strength_ratio(identity)))
      return std::numeric_limits<double>::quiet_NaN();
    return fe_domain->max_strength_ratio(zone, where);
  }



  template <int dim>
  std::string
  Model<dim>::describe_node(const unsigned int i) const
  {
    if (i < n_fe_nodes)
      return "FE node at " + point_string(positions[i]);
    if (contact && i == contact->node())
      return "the projectile (nose tip at " +
             point_string(contact->tip(displacement)) + ")";
    return "particle " + std::to_string(i - n_fe_nodes) +
           " (reference position " + point_string(positions[i]) + ")";
  }



  template <int dim>
  double
  Model<dim>::total_volume() const
  {
    double volume = fe_domain ? fe_domain->total_volume() : 0.0;
    if (particle_domain)
      {
        const auto &cloud = particle_domain->particles();
        for (unsigned int i = 0; i < cloud.n_particles(); ++i)
          if (!conversion || !(conversion->zone->depth(cloud.position[i]) <
                               conversion->overlap_width))
            volume += particle_domain->volume()[i];
      }
    return volume;
  }



  template <int dim>
  double
  Model<dim>::dissipated_energy() const
  {
    if (!material.tracks_dissipation())
      return 0.0;
    const std::vector<int> slot = material.dissipated_energy_slots();
    double energy = fe_domain ? fe_domain->integrate_state(slot) : 0.0;
    if (particle_domain)
      energy += particle_domain->integrate_state(slot);
    return energy;
  }



  template <int dim>
  double
  Model<dim>::integrate_state(const std::string &name) const
  {
    const std::vector<int> slot = material.slots(name);
    double sum = fe_domain ? fe_domain->integrate_state(slot) : 0.0;
    if (particle_domain)
      sum += particle_domain->integrate_state(slot);
    return sum;
  }



  template <int dim>
  std::string
  Model<dim>::description() const
  {
    std::ostringstream s;
    s << std::setprecision(3);
    if (fe_domain)
      s << "FE: " << fe_domain->n_global_cells() << " Q1 cells, "
        << fe_domain->n_global_nodes() << " nodes"
        << (n_ranks() > 1 ? " on " + std::to_string(n_ranks()) + " ranks"
                          : std::string());
    if (fe_domain && particle_domain)
      s << "; ";
    if (particle_domain)
      s << "EFG: " << particle_domain->particles().description << ", "
        << particle_domain->mean_neighbors() << " neighbours per particle";
    if (conversion)
      s << "; overlap band " << conversion->overlap_width << " m wide, "
        << conversion->n_band_cells << " cells ("
        << 100 * conversion->band_fraction << " % of the zone's volume), "
        << n_coupling_constraints << " coupling constraints";
    s << "; volume " << total_volume() << " m^3, "
      << velocity_constraints.n_constraints() << " velocity constraints";
    if (parameters.subcycling_levels > 0 && fe_domain)
      {
        const std::vector<std::size_t> count = cells_per_level();
        s << "; subcycling: FE cells advancing every";
        for (unsigned int l = 0; l < count.size(); ++l)
          s << (l == 0 ? " " : ", ") << (1u << l) << (l == 0 ? " step: " : ": ")
            << count[l];
      }
    return s.str();
  }



  template <int dim>
  void
  Model<dim>::set_state_variable(
    const unsigned int                                       k,
    const unsigned int                                       component,
    const std::function<double(const dealii::Point<dim> &)> &value)
  {
    if (fe_domain)
      fe_domain->set_state_variable(k, component, value);
    if (particle_domain)
      particle_domain->set_state_variable(k, component, value);
  }



  template <int dim>
  void
  Model<dim>::checkpoint(Checkpoint::Archive &archive)
  {
    archive.section("model");
    std::uint64_t n = n_nodes();
    archive.expect(n, "another number of nodes");
    archive.expect(lumped_mass, "other lumped masses");
    archive(displacement, velocity, time);
    velocity_constraints.checkpoint(archive);
    if (fe_domain)
      fe_domain->checkpoint(archive);
    if (particle_domain)
      particle_domain->checkpoint(archive);
    if (fracture)
      fracture->checkpoint(archive);
    if (contact)
      contact->checkpoint(archive);
    if (archive.loading() && (displacement.size() != n || velocity.size() != n))
      throw Checkpoint::Error("the nodal fields are inconsistent");
  }



#define INSTANTIATE(dim) template class Model<dim>;
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
