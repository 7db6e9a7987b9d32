#ifndef spall_material_interface_h
#define spall_material_interface_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <spall/base/config.h>
#include <spall/base/plausibility.h>

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace Spall
{
  struct Effects;

  namespace Material
  {
    /**
     * Material points always work with 3x3 tensors: plane strain carries
     * F_zz = 1 and the axisymmetric case F_θθ = r/R, so one implementation of
     * a model serves 2D and 3D alike and the out-of-plane stress is exact.
     */
    using Tensor2 = dealii::Tensor<2, 3, double>;

    /**
     * The Cauchy stress sigma = P F^T / det F of the first Piola-Kirchhoff
     * stress @p P at the deformation gradient @p F. Units: those of P (Pa).
     */
    inline Tensor2
    cauchy_stress(const Tensor2 &P, const Tensor2 &F)
    {
      return P * dealii::transpose(F) / dealii::determinant(F);
    }

    /**
     * A contiguous batch of material points updated in one call. Batching
     * keeps the virtual dispatch out of the per-point loop and lets a model
     * vectorise.
     */
    struct PointBatch
    {
      /** Number of points in the batch. */
      std::size_t n = 0;
      /** Deformation gradient at the end of the step, t_{n+1}. */
      const Tensor2 *F = nullptr;
      /** Deformation gradient at the start of the step, t_n. */
      const Tensor2 *F_old = nullptr;
      /** Time step t_{n+1} - t_n. Units: s. */
      double dt = 0;
      /**
       * Characteristic length of each point (particle or element size), for
       * crack-band regularisation. Units: m. May be nullptr for models that
       * do not need it.
       */
      const double *characteristic_length = nullptr;
      /**
       * State variables, n * n_state_variables() doubles, point-major. Holds
       * the state at t_n on entry and at t_{n+1} on exit.
       */
      double *state = nullptr;
      /** Output: first Piola-Kirchhoff stress at t_{n+1}. Units: Pa. */
      Tensor2 *P = nullptr;
    };

    /**
     * The interface every material model implements, for FE quadrature
     * points and EFG integration points alike (doc/design.md §2).
     */
    class Interface
    {
    public:
      virtual ~Interface() = default;

      /**
       * Read this model's parameters. Called inside subsection
       * "Material/<Model name>"; the model's static declare_parameters()
       * declared them there.
       */
      virtual void parse_parameters(dealii::ParameterHandler &prm) = 0;

      /** Mass density in the reference configuration. Units: kg/m^3. */
      virtual double reference_density() const = 0;

      /** Number of doubles of state per material point. */
      virtual unsigned int
      n_state_variables() const
      {
        return 0;
      }

      /** Names of the state variables, for output (e.g. "damage"). */
      virtual std::vector<std::string>
      state_variable_names() const
      {
        return {};
      }

      /**
       * Index among the state variables of the energy this model has
       * dissipated per unit reference volume (J/m^3, non-decreasing), or -1
       * (the default) if it does not track its dissipation. The run sums it
       * into the statistics column "dissipated_energy", so that the internal
       * work splits into stored and dissipated energy.
       */
      virtual int
      dissipated_energy_index() const
      {
        return -1;
      }

      /**
       * The parameters this model can take per point (random fields,
       * Stochastic/Random fields), named as the entries of its subsection
       * ("Tensile strength"). The default: none.
       */
      virtual std::vector<std::string>
      point_parameters() const
      {
        return {};
      }

      /**
       * Let parameter @p name (one of point_parameters()) vary per point:
       * the model keeps it as one more state variable, which
       * initialize_state() sets to the scene's value and update() reads at
       * each point; the caller then writes each point's value there. Returns
       * its index among the state variables. Call after parse_parameters()
       * and before any state is allocated. Without such a call a model
       * reads its parameters from itself, as before: a field that is not
       * declared costs no memory and one predictable branch per point.
       * The default refuses every name (InputError naming @p name).
       */
      virtual unsigned int vary_per_point(const std::string &name);

      /** Set the state of one point to the virgin state. */
      virtual void
      initialize_state(double * /*state*/) const
      {}

      /** Update the points of @p batch: state and stress at t_{n+1}. */
      virtual void update(const PointBatch &batch) const = 0;

      /**
       * Largest wave speed of the point in its current state (for the stable
       * time step). Units: m/s.
       */
      virtual double wave_speed(const Tensor2 &F,
                                const double  *state) const = 0;

      /**
       * Largest wave speed of the undeformed virgin material. Units: m/s.
       */
      double reference_wave_speed() const;

      /**
       * How far the deformation @p F (of this material, virgin) is from
       * where it starts to fail: 1 at its damage threshold, below 1 short
       * of it. NaN (the default) for a material without a threshold. A
       * coupled run asks the zone's material about the far field's points
       * (summary.json's far_field.max_strength_ratio). Dimensionless.
       */
      virtual double
      strength_ratio(const Tensor2 & /*F*/) const
      {
        return std::numeric_limits<double>::quiet_NaN();
      }

      /**
       * Names of the effects of subsection "Effects" that this model can
       * simulate (e.g. "damage", "rate effect"). The default supports none.
       */
      virtual std::vector<std::string>
      supported_effects() const
      {
        return {};
      }

      /** Tell the model which effects are on. Called before parse. */
      virtual void
      set_effects(const Effects & /*effects*/)
      {}

      /**
       * Warnings for parameters that are valid but outside the range usual
       * for the material the model describes (check_usual_range()), each
       * naming its entry relative to the model's subsection, as the errors
       * of parse_parameters() do. Called after parse_parameters(). The
       * default has none.
       */
      virtual Warnings
      plausibility_warnings() const
      {
        return {};
      }
    };

    /**
     * Register a model under @p name. @p declare declares its parameters in
     * the current subsection, @p create makes one. Used through
     * SPALL_REGISTER_MATERIAL_MODEL.
     */
    void register_material_model(
      const std::string                                     &name,
      const std::string                                     &description,
      const std::function<void(dealii::ParameterHandler &)> &declare,
      const std::function<std::unique_ptr<Interface>()>     &create);

    /**
     * Declare subsection "Material" with "Model name" (the registry's names
     * listed in its help), one subsection per registered model, and
     * "Regions" (library.h: each region's subsection is declared once the
     * scene has named it).
     */
    void declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Create the model named in subsection "Material", check that it
     * supports every effect that is on, and parse its parameters. Throws
     * std::runtime_error with a message naming the entry and what is
     * allowed.
     */
    std::unique_ptr<Interface>
    create_material_model(dealii::ParameterHandler &prm,
                          const Effects            &effects);

    /**
     * Declare, in the current subsection, the entry "Model name" (the
     * registry's names listed in its help) and one subsection per
     * registered model. declare_parameters() does so in "Material".
     */
    void declare_model_choice(dealii::ParameterHandler &prm);

    /**
     * Create the model named by "Model name" in subsection @p path
     * ("Material", "Material/Region zone") and parse its parameters from
     * its subsection there. With @p require_effects, throw if it cannot
     * simulate an effect that is on. Errors name their entry with @p path.
     */
    std::unique_ptr<Interface> create_model_in(dealii::ParameterHandler &prm,
                                               const std::string        &path,
                                               const Effects &effects,
                                               const bool     require_effects);

    /** Whether @p model can simulate @p effect (supported_effects()). */
    bool supports_effect(const Interface &model, const std::string &effect);

    /** The registered models that can simulate @p effect. */
    std::vector<std::string> models_simulating(const std::string &effect);

    /** Names of all registered models. */
    std::vector<std::string> registered_model_names();

    /**
     * The subsection of "Material" that holds the parameters of model
     * @p name: the name with its first letter capitalised, as every other
     * subsection of the parameter file ("linear elastic" -> "Linear
     * elastic", "neo-Hookean" -> "Neo-Hookean").
     */
    std::string model_subsection(const std::string &name);

    /**
     * The plausibility_warnings() of @p model, the model named @p name in
     * subsection "Material", with their entries prefixed by the model's
     * subsection path ("Material/Linear elastic/Density").
     */
    Warnings plausibility_warnings(const Interface   &model,
                                   const std::string &name);

    /**
     * The usual ranges of concrete, which the models' plausibility
     * warnings use. Units: kg/m^3, Pa; Poisson's ratio dimensionless.
     */
    namespace ConcreteRange
    {
      constexpr double density[2]              = {1500., 3500.};
      constexpr double youngs_modulus[2]       = {1e9, 1e11};
      constexpr double poissons_ratio[2]       = {0.05, 0.35};
      constexpr double compressive_strength[2] = {5e6, 3e8};
      constexpr double tensile_strength[2]     = {5e5, 2e7};
      /**
       * The shear modulus E / (2 (1 + nu)) over the ranges of E and nu
       * above, rounded outwards.
       */
      constexpr double shear_modulus[2] = {3.5e8, 5e10};
    } // namespace ConcreteRange
  }   // namespace Material
} // namespace Spall

/**
 * Register material model @p classname under @p name (a string) with help
 * text @p description, at load time of the library.
 */
#define SPALL_REGISTER_MATERIAL_MODEL(classname, name, description) \
  namespace                                                         \
  {                                                                 \
    const bool classname##_registered = [] {                        \
      ::Spall::Material::register_material_model(                   \
        name,                                                       \
        description,                                                \
        [](dealii::ParameterHandler &prm) {                         \
          classname::declare_parameters(prm);                       \
        },                                                          \
        [] {                                                        \
          return std::unique_ptr<::Spall::Material::Interface>(     \
            new classname());                                       \
        });                                                         \
      return true;                                                  \
    }();                                                            \
  }

#endif
