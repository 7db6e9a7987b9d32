#ifndef spall_time_boundary_conditions_h
#define spall_time_boundary_conditions_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <spall/base/idealization.h>
#include <spall/efg/subdomain.h>
#include <spall/time/velocity_constraints.h>

#include <memory>
#include <string>
#include <vector>

namespace Spall
{
  namespace Time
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
     * The boundary conditions of one EFG subdomain: essential conditions
     * (fixed, symmetry, prescribed velocity) as velocity constraints on
     * the physical velocity at the centres of the boundary faces of the
     * particle cells, and pressure as a consistent nodal load
     * f_J = -p(t) sum_q N_J(x_q) n_q w_q over the boundary face points.
     */
    template <int dim>
    class BoundaryConditions
    {
    public:
      BoundaryConditions(const BoundaryConditionParameters &parameters,
                         const EFG::Subdomain<dim>         &subdomain,
                         const Idealization                 idealization);

      /** The essential conditions, factorised. */
      const VelocityConstraints<dim> &
      constraints() const
      {
        return velocity_constraints;
      }

      /** Whether a pressure load is present. */
      bool
      has_pressure() const
      {
        return pressure_function != nullptr;
      }

      /** Add the pressure load at time @p t to @p force. */
      void add_pressure_load(const double                         t,
                             std::vector<dealii::Tensor<1, dim>> &force) const;

      /** Set the nodal velocities to the initial velocity field. */
      void apply_initial_velocity(EFG::Subdomain<dim> &subdomain) const;

    private:
      std::unique_ptr<dealii::FunctionParser<dim>> prescribed_velocity;
      std::unique_ptr<dealii::FunctionParser<1>>   pressure_function;
      std::unique_ptr<dealii::FunctionParser<dim>> initial_velocity;
      VelocityConstraints<dim>                     velocity_constraints;
      /** Nodal load of a unit pressure. Units: m^2 (N per Pa). */
      std::vector<std::pair<index_type, dealii::Tensor<1, dim>>> unit_load;
    };
  } // namespace Time
} // namespace Spall

#endif
