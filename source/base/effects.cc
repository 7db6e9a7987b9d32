#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>

#include <cctype>
#include <stdexcept>

namespace Spall
{
  namespace
  {
    /** Pointer to the flag of effect @p name, nullptr if there is none. */
    template <typename EffectsType>
    auto
    flag(EffectsType &effects, const std::string &name)
      -> decltype(&effects.damage)
    {
      if (name == EffectName::damage)
        return &effects.damage;
      if (name == EffectName::rate_effect)
        return &effects.rate_effect;
      if (name == EffectName::pressure_function)
        return &effects.pressure_function;
      if (name == EffectName::cracking)
        return &effects.cracking;
      if (name == EffectName::contact)
        return &effects.contact;
      if (name == EffectName::friction)
        return &effects.friction;
      if (name == EffectName::gravity)
        return &effects.gravity;
      return nullptr;
    }

    /** Help text of each effect's entry, in the order of all_names(). */
    const char *
    help(const std::string &name)
    {
      if (name == EffectName::damage)
        return "Simulate material damage: softening and loss of stiffness "
               "once the strength is exceeded. Needs a material model that "
               "can simulate damage (see Material/Model name).";
      if (name == EffectName::rate_effect)
        return "Simulate the strain-rate dependence of the strength (the "
               "viscous delay of damage under fast loading, which gives the "
               "dynamic increase factor). Needs a material model that "
               "supports it.";
      if (name == EffectName::pressure_function)
        return "Simulate the pressure dependence of the damaged response "
               "(stiffness restored under hydrostatic compression, "
               "compaction). Needs a material model that supports it.";
      if (name == EffectName::cracking)
        return "Simulate discrete cracks: material points whose damage "
               "reaches the critical value are cut or split (node splitting, "
               "cracking particles), and particles deformed beyond the "
               "limits of subsection Fracture are released. Needs particles "
               "(Discretization = efg or coupled) and a material model with "
               "damage (Effects/Damage = true).";
      if (name == EffectName::contact)
        return "Simulate contact between the projectile and the target.";
      if (name == EffectName::friction)
        return "Coulomb friction in the projectile-target contact. Requires "
               "Contact = true.";
      if (name == EffectName::gravity)
        return "Apply the body force density * (Gravity acceleration) to all "
               "material.";
      return "";
    }
  } // namespace



  const std::vector<std::string> &
  Effects::all_names()
  {
    static const std::vector<std::string> names = {
      EffectName::damage,
      EffectName::rate_effect,
      EffectName::pressure_function,
      EffectName::cracking,
      EffectName::contact,
      EffectName::friction,
      EffectName::gravity};
    return names;
  }



  const std::vector<std::string> &
  Effects::material_effect_names()
  {
    static const std::vector<std::string> names = {
      EffectName::damage,
      EffectName::rate_effect,
      EffectName::pressure_function};
    return names;
  }



  std::string
  Effects::entry_name(const std::string &name)
  {
    std::string entry = name;
    if (!entry.empty())
      entry[0] =
        static_cast<char>(std::toupper(static_cast<unsigned char>(entry[0])));
    return entry;
  }



  void
  Effects::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Effects");
    {
      for (const std::string &name : all_names())
        prm.declare_entry(entry_name(name),
                          "false",
                          dealii::Patterns::Bool(),
                          std::string(help(name)) +
                            " An effect that is off allocates nothing and "
                            "costs nothing in the step loop.");

      prm.declare_entry(
        "Gravity acceleration",
        "0, 0, -9.81",
        dealii::Patterns::List(dealii::Patterns::Double(), 3, 3, ","),
        "Gravitational acceleration vector (x, y, z), used when Gravity = "
        "true. In 2D scenes (x, y) the z component is ignored, so point it "
        "along y there, e.g. 0, -9.81, 0. Units: m/s^2.");
    }
    prm.leave_subsection();
  }



  void
  Effects::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Effects");
    {
      for (const std::string &name : all_names())
        *flag(*this, name) = prm.get_bool(entry_name(name));

      const std::vector<std::string> components =
        dealii::Utilities::split_string_list(prm.get("Gravity acceleration"),
                                             ',');
      for (unsigned int d = 0; d < 3; ++d)
        gravity_acceleration[d] =
          dealii::Utilities::string_to_double(components[d]);
    }
    prm.leave_subsection();

    if (friction && !contact)
      throw InputError(
        "Effects/Friction",
        "Effects/Friction = true, but Effects/Contact = false: friction acts "
        "only in the contact. Set Contact = true, or Friction = false.");
  }



  bool
  Effects::is_on(const std::string &name) const
  {
    const bool *const f = flag(*this, name);
    if (f == nullptr)
      throw std::invalid_argument("'" + name +
                                  "' is not the name of an effect");
    return *f;
  }



  std::vector<std::string>
  Effects::active() const
  {
    std::vector<std::string> names;
    for (const std::string &name : all_names())
      if (is_on(name))
        names.push_back(name);
    return names;
  }



  std::string
  Effects::banner() const
  {
    const std::vector<std::string> names = active();
    if (names.empty())
      return "Active effects: none (elastic response only)";

    std::string line = "Active effects: ";
    for (unsigned int i = 0; i < names.size(); ++i)
      line += (i == 0 ? "" : ", ") + names[i];
    return line;
  }
} // namespace Spall
