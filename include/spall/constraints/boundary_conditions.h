#ifndef spall_constraints_boundary_conditions_h
#define spall_constraints_boundary_conditions_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <spall/base/config.h>
#include <spall/base/idealization.h>
#include <spall/base/plausibility.h>
#include <spall/constraints/velocity_constraints.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace Spall
{
  namespace Constraints
  {
    /**
     * Parameters of subsections "Boundary conditions" and "Initial
     * conditions". Boundaries are named by the boundary ids of the
     * geometry (box faces: 2d lower, 2d+1 upper face of axis d; meshes:
     * physical groups).
     */
    struct BoundaryConditionParameters
    {
      std::vector<unsigned int> fixed, symmetry, velocity, pressure;
      std::string               velocity_expression, velocity_constants;
      std::vector<bool>         velocity_components;
      std::string               pressure_expression, pressure_constants;
      std::string               initial_velocity_expression;
      std::string               initial_velocity_constants;

      static void declare_parameters(dealii::ParameterHandler &prm);
      void        parse_parameters(dealii::ParameterHandler &prm,
                                   const unsigned int        dim);
    };

    /**
     * The time a scene's prescribed load acts, which the time step must
     * resolve (BoundaryConditions::load_duration()).
     */
    struct LoadDuration
    {
      /** The entry of the load's expression; empty without a load. */
      std::string entry;
      /** "pressure" or "prescribed velocity". */
      std::string load;
      /**
       * Whether the load is ever non-zero (at the points sampled; under
       * MPI, reduce it over the ranks with the duration).
       */
      bool acts = false;
      /**
       * Whether the load ends before the end time (a pulse: duration is
       * its length) or not (duration is its rise time).
       */
      bool pulse = false;
      /** Units: s; 0 without a load that acts, or for a step. */
      double duration = 0;

      /** "pressure pulse of 5e-05 s" or "pressure rise of ...". */
      std::string description() const;

      /**
       * A warning naming the entry when the time step @p dt (units: s)
       * resolves the duration with fewer than @p minimum_steps steps.
       */
      Warnings plausibility_warnings(const double       dt,
                                     const unsigned int minimum_steps) const;
    };

    /** A point where an essential condition can act on the velocity. */
    template <int dim>
    struct ConstraintPoint
    {
      /** Boundary id of the face the point lies on. */
      unsigned int boundary_id;
      /** Reference position. Units: m. */
      dealii::Point<dim> location;
      /** Unit outward normal of the face. */
      dealii::Tensor<1, dim> normal;
      /**
       * The physical velocity there is sum_k coefficient[k] v[node[k]], with
       * node indices into the time loop's nodal vectors.
       */
      std::vector<index_type> node;
      std::vector<double>     coefficient;
    };

    /**
     * What a discretisation tells the boundary conditions about its
     * boundary: the EFG subdomain (face centres of the particle cells, MLS
     * rows) and the FE subdomain (mesh vertices, one node each) implement
     * it, with their nodes offset into the time loop's nodal vectors.
     */
    template <int dim>
    class BoundarySource
    {
    public:
      virtual ~BoundarySource() = default;

      /** Boundary ids present on this discretisation's outer boundary. */
      virtual std::set<unsigned int> boundary_ids() const = 0;

      /** Constraint points on the faces with the ids @p ids. */
      virtual std::vector<ConstraintPoint<dim>>
      constraint_points(const std::vector<unsigned int> &ids) const = 0;

      /**
       * Nodal force of a unit pressure (1 Pa, pushing inwards) on the faces
       * with the ids @p ids. Units: N/Pa.
       */
      virtual std::vector<std::pair<index_type, dealii::Tensor<1, dim>>>
      unit_pressure_load(const std::vector<unsigned int> &ids) const = 0;
    };

    /**
     * The boundary conditions of a scene over all its discretisations:
     * essential conditions (fixed, symmetry, prescribed velocity) as
     * velocity constraints on the physical velocity at the constraint
     * points of the sources, and pressure as a consistent nodal load.
     */
    template <int dim>
    class BoundaryConditions
    {
    public:
      /**
       * Check that every boundary id of @p parameters occurs on one of the
       * @p sources (throws InputError naming the entry and listing the ids
       * that exist) and build the loads.
       */
      BoundaryConditions(
        const BoundaryConditionParameters              &parameters,
        const std::vector<const BoundarySource<dim> *> &sources);

      /**
       * Add the essential conditions to @p constraints (the caller
       * initialises them with the masses). Throws InputError for a symmetry
       * boundary that is not a coordinate plane.
       */
      void add_constraints(VelocityConstraints<dim> &constraints) const;

      /** Whether a pressure load is present. */
      bool
      has_pressure() const
      {
        return pressure_function != nullptr;
      }

      /** Add the pressure load at time @p t to @p force. */
      void add_pressure_load(const double                         t,
                             std::vector<dealii::Tensor<1, dim>> &force) const;

      /**
       * The time scale of the load within [0, @p end_time]: of the
       * pressure if there is one, otherwise of the prescribed velocity
       * (its magnitude, the largest over up to 64 of its constraint
       * points). The load acts while its magnitude exceeds 1e-6 of its
       * largest; if that ends before @p end_time it is a pulse of that
       * length, otherwise the duration is its rise time, from its start to
       * where it first comes within 0.1 % of its largest. Sampled at
       * intervals of at most @p dt / 4 (at least 1000, at most 1e5
       * samples), the ends refined by bisection. Units: s. Duration 0:
       * no prescribed load, or one that is zero throughout.
       */
      LoadDuration load_duration(const double end_time, const double dt) const;

      /** The initial velocity at reference position @p x, component @p d. */
      double initial_velocity(const dealii::Point<dim> &x,
                              const unsigned int        d) const;

    private:
      const BoundaryConditionParameters             &parameters;
      const std::vector<const BoundarySource<dim> *> sources;
      std::unique_ptr<dealii::FunctionParser<dim>>   prescribed_velocity;
      std::unique_ptr<dealii::FunctionParser<1>>     pressure_function;
      std::unique_ptr<dealii::FunctionParser<dim>>   initial_velocity_function;
      /** Nodal load of a unit pressure. Units: m^2 (N per Pa). */
      std::vector<std::pair<index_type, dealii::Tensor<1, dim>>> unit_load;
    };
  } // namespace Constraints
} // namespace Spall

#endif
