#ifndef spall_base_effects_h
#define spall_base_effects_h

#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace Spall
{
  /**
   * Names of the physical effects a scene can switch on, in lower case. The
   * entry of subsection "Effects" that switches an effect is its name with
   * the first letter capitalised (Effects::entry_name()). Material models
   * list these names in Material::Interface::supported_effects(), so use the
   * constants rather than spelling the strings out.
   */
  namespace EffectName
  {
    inline constexpr char damage[]            = "damage";
    inline constexpr char rate_effect[]       = "rate effect";
    inline constexpr char pressure_function[] = "pressure function";
    inline constexpr char cracking[]          = "cracking";
    inline constexpr char contact[]           = "contact";
    inline constexpr char friction[]          = "friction";
    inline constexpr char gravity[]           = "gravity";
  } // namespace EffectName

  /**
   * The physical effects a scene asks for (doc/design.md §2: effects are
   * composed, not branched). All are off by default; an effect that is off
   * allocates nothing and costs nothing in the step loop, so a scene with no
   * effect on is a purely elastic, contact-free run.
   *
   * Read from subsection "Effects" of the parameter file:
   * @code
   * subsection Effects
   *   set Damage               = false
   *   set Rate effect          = false
   *   set Pressure function    = false
   *   set Cracking             = false
   *   set Contact              = false
   *   set Friction             = false
   *   set Gravity              = false
   *   set Gravity acceleration = 0, 0, -9.81
   * end
   * @endcode
   */
  struct Effects
  {
    /** Material damage (softening, loss of stiffness). */
    bool damage = false;
    /** Strain-rate dependence of strength (viscous delay of damage). */
    bool rate_effect = false;
    /** Pressure dependence of the damaged response (compaction). */
    bool pressure_function = false;
    /** Discrete cracks (node splitting / cracking particles). */
    bool cracking = false;
    /** Contact between the projectile and the target. */
    bool contact = false;
    /** Coulomb friction in the contact; requires contact. */
    bool friction = false;
    /** Body force rho * gravity_acceleration. */
    bool gravity = false;

    /**
     * Gravitational acceleration, used when gravity is on. Units: m/s^2.
     */
    dealii::Tensor<1, 3> gravity_acceleration{{0., 0., -9.81}};

    /** Declare subsection "Effects". */
    static void declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Read subsection "Effects". Throws InputError (a std::runtime_error)
     * if Friction is on while Contact is off (friction would silently do
     * nothing).
     */
    void parse_parameters(dealii::ParameterHandler &prm);

    /**
     * Names (EffectName) of the effects that are on, in the order of the
     * parameter file.
     */
    std::vector<std::string> active() const;

    /**
     * One line for the start-up output, e.g. "Active effects: damage,
     * gravity", or "Active effects: none (elastic response only)".
     */
    std::string banner() const;

    /**
     * Whether the effect called @p name (an EffectName) is on. Throws
     * std::invalid_argument for a name that is not an effect.
     */
    bool is_on(const std::string &name) const;

    /** Names of all effects, in the order of the parameter file. */
    static const std::vector<std::string> &all_names();

    /**
     * Names of the effects that are simulated by the material model, which
     * must therefore list them in its supported_effects(): damage, rate
     * effect, pressure function.
     */
    static const std::vector<std::string> &material_effect_names();

    /**
     * The entry of subsection "Effects" that switches effect @p name, e.g.
     * "Rate effect" for "rate effect".
     */
    static std::string entry_name(const std::string &name);
  };
} // namespace Spall

#endif
