#ifndef spall_model_model_h
#define spall_model_model_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/base/effects.h>
#include <spall/base/idealization.h>
#include <spall/constraints/boundary_conditions.h>
#include <spall/constraints/velocity_constraints.h>
#include <spall/contact/penalty_contact.h>
#include <spall/contact/projectile.h>
#include <spall/coupling/conversion.h>
#include <spall/efg/particle_generator.h>
#include <spall/efg/subdomain.h>
#include <spall/fe/subdomain.h>
#include <spall/fracture/cracking_particles.h>
#include <spall/material/library.h>

#include <functional>
#include <memory>
#include <string>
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

  /** How a scene is discretised (top-level entry "Discretization"). */
  enum class Discretization
  {
    /** EFG particles everywhere. */
    efg,
    /** Finite elements everywhere. */
    fe,
    /** FE far field, EFG zone, bridging-domain overlap (doc/coupling.md). */
    coupled
  };

  /** The discretisation named @p name; throws InputError otherwise. */
  Discretization parse_discretization(const std::string &name);
  std::string    to_string(const Discretization discretization);

  /**
   * What a Model is built from: the parsed parameters of the subsystems it
   * owns (geometry, particles, coupling, boundary and initial conditions).
   */
  struct ModelParameters
  {
    Discretization                           discretization;
    Idealization                             idealization;
    EFG::GeometryParameters                  geometry;
    EFG::Parameters                          efg;
    FE::Parameters                           fe;
    Coupling::Parameters                     coupling;
    Constraints::BoundaryConditionParameters boundary_conditions;
    /** Whether a rigid projectile strikes the body (Effects/Contact). */
    bool contact = false;
    /** The projectile, read with Effects/Contact = true. */
    Contact::ProjectileParameters projectile;
    /** Whether particles crack (Effects/Cracking). */
    bool cracking = false;
    /** Subsection "Fracture", read with Effects/Cracking = true. */
    Fracture::Parameters fracture;
    /** Directory of the scene file, for relative mesh paths. */
    std::string scene_directory;
    /** The largest subcycling level of the FE cells (Time/Subcycling
     * levels, Time::Parameters owns the entry); 0: no subcycling. */
    unsigned int subcycling_levels = 0;

    /**
     * Parse the entries of a scene of dimension @p dim (its discretisation
     * named @p discretization, its file in @p scene_directory), in the
     * order geometry, EFG, coupling (coupled only), boundary conditions,
     * projectile (with @p effects' contact on). Throws InputError naming
     * the first entry that is wrong.
     */
    void parse_parameters(dealii::ParameterHandler &prm,
                          const unsigned int        dim,
                          const std::string        &discretization,
                          const std::string        &scene_directory,
                          const Effects            &effects);
  };

  /**
   * The discretised body as the explicit loop sees it: one set of nodes,
   * the locally owned FE vertices first, the particles after them and, if
   * a projectile strikes the body, its node last (its displacement is the
   * nose tip's, its mass the projectile's),
   * with lumped masses, internal forces, and the velocity constraints of
   * the boundary conditions and of the bridging-domain coupling (the ties
   * of Coupling::add_ties()). Each coupling row sums to zero (partitions of
   * unity), so the constraint forces conserve linear momentum.
   *
   * The model owns its subdomains; they do not know of each other, nor that
   * they are coupled: the model joins them through their node offsets.
   *
   * Under MPI only Discretization = fe is distributed; efg and coupled
   * refuse to start on several ranks.
   *
   * Implemented in source/model/model.cc, its VTU output in
   * source/model/output.cc.
   */
  template <int dim>
  class Model
  {
  public:
    using Vector = std::vector<dealii::Tensor<1, dim>>;

    /**
     * The model of @p parameters, of the materials of @p materials (one
     * model converts to a library of one).
     */
    Model(const ModelParameters   &parameters,
          const Material::Library &materials,
          const MPI_Comm           communicator);
    ~Model();

    /**
     * Build meshes, particles, weights, constraints, initial velocity.
     * Throws InputError, also for a mesh with fewer than 2 cells across
     * the smallest extent of the body (Region = mesh).
     */
    void setup();

    /**
     * Free what only the set-up needs: the particles' cell faces, by which
     * in_body() tells inside from outside. Call after the probes are
     * placed; the step loop never needs them.
     */
    void release_setup_data();

    /**
     * Whether the reference point @p x lies in the body: in an FE cell on
     * this rank or in a particle's cell. Needs the set-up data (before
     * release_setup_data()).
     */
    bool in_body(const dealii::Point<dim> &x) const;

    /**
     * Warnings about the discretisation the scene asked for: an overlap
     * band that takes most of the EFG zone (Coupling::Conversion).
     */
    Warnings plausibility_warnings() const;

    /**
     * The body's bounding box in the reference configuration (FE vertices
     * and the particles' cells, over all ranks), set by setup(). Units: m.
     */
    const dealii::BoundingBox<dim> &
    bounding_box() const
    {
      return reference_box;
    }

    /** Nodes on this rank: FE nodes, particles, the projectile. */
    unsigned int
    n_nodes() const
    {
      return n_fe_nodes + n_particles() + (contact ? 1 : 0);
    }
    /** Locally owned FE nodes (the first n_fe_nodes nodes). */
    unsigned int n_fe_nodes = 0;
    /** Particles (the last n_particles() nodes). */
    unsigned int n_particles() const;
    /** FE cells over all ranks. */
    std::size_t n_fe_cells() const;
    /** Overlap-band cells (covered twice). */
    unsigned int n_band_cells() const;

    /** Nodal displacement and velocity parameters. */
    Vector displacement, velocity;

    const std::vector<double> &
    mass() const
    {
      return lumped_mass;
    }

    /** Reference position of each node. */
    const std::vector<dealii::Point<dim>> &
    node_positions() const
    {
      return positions;
    }

    /**
     * Internal force for the current displacement after a material update
     * over @p dt (state unchanged with @p probe). Returns the
     * stabilisation energy. Collective.
     */
    double compute_forces(const double       dt,
                          Vector            &force,
                          const bool         probe = false,
                          const unsigned int level = 255);

    /**
     * Subcycling: the level of each node (0 for particles and the
     * projectile; a node advances every 2^level steps) and the largest
     * level over all ranks; empty and 0 without subcycling. With @p level
     * below top_level(), compute_forces() sets the forces of the nodes on
     * levels up to @p level only.
     */
    const std::vector<unsigned char> &
    node_levels() const
    {
      return node_level;
    }
    unsigned int
    top_level() const
    {
      return fe_domain ? fe_domain->top_level() : 0;
    }
    /** The FE cells of each subcycling level, over all ranks. Collective. */
    std::vector<std::size_t> cells_per_level() const;

    /**
     * Largest eigenvalue of M^-1 K by power iteration. With @p min_level >
     * 0 (subcycling), of the nodes on that level and above, the others
     * fixed. Collective.
     */
    double max_eigenvalue_estimate(const unsigned int iterations,
                                   const unsigned int min_level = 0);

    /**
     * Largest material wave speed. Units: m/s. Collective. If @p where is
     * given, where it is (a particle's reference position or an FE cell's
     * centre) goes there.
     */
    double max_wave_speed(dealii::Point<dim> *where = nullptr) const;

    /**
     * In a coupled model: the far field's (the FE's) largest strength
     * ratio (outside the overlap band) with respect to the material of the
     * particle zone (Material::Library::zone_material(),
     * Material::Interface::strength_ratio()), and where it is (an FE
     * cell's centre). NaN without FE or particles or when the material has
     * no threshold. Collective.
     */
    double far_field_strength_ratio(dealii::Point<dim> &where) const;

    /** Velocity constraints (boundary conditions and coupling). */
    const Constraints::VelocityConstraints<dim> &
    constraints() const
    {
      return velocity_constraints;
    }
    unsigned int n_coupling_constraints = 0;

    const Constraints::BoundaryConditions<dim> &
    boundary_conditions() const
    {
      return *conditions;
    }

    /** A description of node @p i for messages. */
    std::string describe_node(const unsigned int i) const;

    /** Physical volume of the body (FE outside the band plus particles
     * weighted by 1 - alpha, plus FE band weighted by alpha). */
    double total_volume() const;

    /**
     * Energy dissipated by the material in the whole body (FE and
     * particles, weighted as the internal force weights them), from the
     * state variable that Material::Interface::dissipated_energy_index()
     * names; 0 if there is none. Collective. Units: J.
     */
    double dissipated_energy() const;

    /**
     * Integral over the body of state variable @p name of the materials
     * that have it, weighted as dissipated_energy(). Collective.
     */
    double integrate_state(const std::string &name) const;

    /** The materials of the body. */
    const Material::Library &
    materials() const
    {
      return material;
    }

    /**
     * Hourglass energy of the FE far field's reduced integration
     * (FE::Subdomain::hourglass_energy()); 0 without it. Collective.
     */
    double hourglass_energy() const;

    /** Whether the FE far field uses reduced integration. */
    bool reduced_integration() const;

    /** A one-line description for the start-up output. */
    std::string description() const;

    /**
     * Write the output of one time level into @p directory: the FE mesh
     * (fe-NNNNN.pvtu) if @p fe_mesh and the particles (particles-NNNNN.vtu)
     * if @p particles; returns the files written, for the .pvd record, as
     * (file, part). Implemented in source/model/output.cc.
     */
    std::vector<std::pair<std::string, unsigned int>>
    write_output(const std::string &directory,
                 const unsigned int number,
                 const bool         fe_mesh,
                 const bool         particles);

    /**
     * The cracks so far as a CSV table @p filename (written atomically):
     * time formed, particle, reference centre, reference unit normal and
     * radius of each.
     */
    void write_crack_table(const std::string &filename) const;

    /** The particles, or nullptr (Discretization = fe). */
    const EFG::Subdomain<dim> *
    efg() const
    {
      return particle_domain.get();
    }
    /** The FE far field, or nullptr (Discretization = efg). */
    const FE::Subdomain<dim> *
    fe() const
    {
      return fe_domain.get();
    }

    /**
     * Kinetic energy of the released particles (fragments, eroded
     * material): part of the kinetic energy, shown on its own. Units: J.
     */
    double released_kinetic_energy() const;

    /** The cracks of the particles, or nullptr (no Effects/Cracking). */
    const Fracture::CrackingParticles<dim> *
    cracking() const
    {
      return fracture.get();
    }

    /** The projectile's contact with the body, or nullptr (no contact). */
    const Contact::PenaltyContact<dim> *
    projectile_contact() const
    {
      return contact.get();
    }

    /** Number of MPI ranks. */
    unsigned int n_ranks() const;

    /**
     * Set state variable @p component of material @p material (an index
     * into materials()) at every particle and FE quadrature point of it to
     * @p value at its reference position (a random field). After setup().
     */
    void set_state_variable(
      const unsigned int                                       material,
      const unsigned int                                       component,
      const std::function<double(const dealii::Point<dim> &)> &value);

    /**
     * Everything a run changes into or from @p archive
     * (Checkpoint::Archive), after setup(): nodal displacements and
     * velocities, the constraint rows and their solver, the subdomains'
     * state, cracks and contact. Refuses a checkpoint of another model.
     */
    void checkpoint(Checkpoint::Archive &archive);

    /** The communicator the model lives on. */
    MPI_Comm
    get_communicator() const
    {
      return communicator;
    }

  private:
    /** Refuse efg and coupled on several ranks. */
    void check_ranks() const;
    /** The hexahedral mesh of the geometry (fe and coupled). */
    void create_fe_mesh(dealii::Triangulation<dim, dim> &mesh) const;
    /**
     * The particles (efg: the geometry; coupled: the converted zone) and
     * the FE subdomain (fe: the mesh; coupled: the far field and band, with
     * the energy weights of both sides).
     */
    void create_subdomains(const dealii::Triangulation<dim, dim> &mesh);
    /** The one node set: positions, masses, spacings, zero u and v. */
    void assemble_nodes();
    /**
     * The projectile's node (appended to the node set) and its contact
     * with the particles and the FE boundary vertices.
     */
    void create_contact();
    /** Boundary conditions on both sides, the coupling ties, and the
     * projectile's prescribed path. */
    void create_constraints();
    /** Subcycling: node_level, and that no coupling row ties a node that
     * does not advance at every step (InputError). */
    void check_subcycling();
    /** Subcycling: the largest eigenvalue of M^-1 K of the particles
     * alone (power iteration), before the far field exists. */
    double particle_eigenvalue();
    /** The particle slices of u and v into the EFG subdomain. */
    void copy_particle_slices();
    /**
     * projectile-NNNNN.vtu in @p directory, the projectile's outline at
     * its current position (line segments); returns its name.
     */
    std::string write_projectile(const std::string &directory,
                                 const unsigned int number) const;
    /** cracks-NNNNN.vtu in @p directory; returns its name. */
    std::string write_cracks(const std::string &directory,
                             const unsigned int number) const;
    /** constraint_row(_start) from the constraint rows of each particle. */
    void index_constraint_rows(std::vector<std::vector<unsigned int>> &of);
    /** The particle parts of the constraints that hold the @p changed
     *  particles, rebuilt without them if released (cracks not seen). */
    void update_constraint_rows(const std::vector<unsigned int> &changed);
    /** Whether rows change during the run (fracture or re-basing). */
    bool rebuilds_rows() const;
    /**
     * After a force call: fracture's releases and cracks, the re-basing of
     * the rows past the Re-basing strain, and the contact points and
     * constraints of the particles whose shape functions changed.
     */
    void update_fracture();

    const ModelParameters   parameters;
    const Material::Library material;
    const MPI_Comm          communicator;

    std::unique_ptr<FE::Subdomain<dim>>        fe_domain;
    std::unique_ptr<EFG::Subdomain<dim>>       particle_domain;
    std::unique_ptr<Coupling::Conversion<dim>> conversion;
    std::vector<std::unique_ptr<Constraints::BoundarySource<dim>>> sources;
    std::unique_ptr<Constraints::BoundaryConditions<dim>>          conditions;
    Constraints::VelocityConstraints<dim>             velocity_constraints;
    std::unique_ptr<Contact::PenaltyContact<dim>>     contact;
    std::unique_ptr<Fracture::CrackingParticles<dim>> fracture;
    /**
     * With fracture and contact: the contact points of each particle
     * (CSR over the particles) and their reference positions.
     */
    std::vector<unsigned int> contact_point_start;
    std::vector<unsigned int> contact_point;
    /**
     * With fracture: the velocity constraints that hold each particle
     * (CSR over the particles), whose rows change with its shape functions.
     */
    std::vector<unsigned int> constraint_row_start;
    std::vector<unsigned int> constraint_row;
    /** Time of the last force call (for the crack records). Units: s. */
    double time = 0;
    /** The projectile's velocity, for a prescribed path. */
    std::unique_ptr<dealii::Function<dim>> projectile_path;

    std::vector<double> lumped_mass;
    /** Subcycling level of each node (node_levels()). */
    std::vector<unsigned char>      node_level;
    std::vector<dealii::Point<dim>> positions;
    std::vector<double>             spacing;
    /** bounding_box(). */
    dealii::BoundingBox<dim> reference_box;
  };
} // namespace Spall

#endif
