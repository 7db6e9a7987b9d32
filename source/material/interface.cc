#include <deal.II/base/parameter_handler.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/interface.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      struct RegistryEntry
      {
        std::string                                     description;
        std::function<void(dealii::ParameterHandler &)> declare;
        std::function<std::unique_ptr<Interface>()>     create;
      };

      /**
       * The registry. A function-local static is constructed on first use,
       * so models registering themselves from static initialisers of other
       * translation units find it ready whatever the initialisation order.
       */
      std::map<std::string, RegistryEntry> &
      registry()
      {
        static std::map<std::string, RegistryEntry> models;
        return models;
      }

      /** "'a', 'b'" or @p if_empty. */
      std::string
      quoted_list(const std::vector<std::string> &names,
                  const std::string              &if_empty)
      {
        if (names.empty())
          return if_empty;
        std::string list;
        for (unsigned int i = 0; i < names.size(); ++i)
          list += (i == 0 ? "'" : ", '") + names[i] + "'";
        return list;
      }

      /** Enters a subsection and leaves it again, also on an exception. */
      class SubsectionScope
      {
      public:
        SubsectionScope(dealii::ParameterHandler &prm, const std::string &name)
          : prm(prm)
        {
          prm.enter_subsection(name);
        }

        ~SubsectionScope()
        {
          prm.leave_subsection();
        }

        SubsectionScope(const SubsectionScope &)            = delete;
        SubsectionScope &operator=(const SubsectionScope &) = delete;

      private:
        dealii::ParameterHandler &prm;
      };

      const std::string default_model_name = "linear elastic";
    } // namespace



    std::string
    model_subsection(const std::string &name)
    {
      std::string subsection = name;
      if (!subsection.empty())
        subsection[0] = static_cast<char>(
          std::toupper(static_cast<unsigned char>(subsection[0])));
      return subsection;
    }



    void
    register_material_model(
      const std::string                                     &name,
      const std::string                                     &description,
      const std::function<void(dealii::ParameterHandler &)> &declare,
      const std::function<std::unique_ptr<Interface>()>     &create)
    {
      if (name.empty() || name.find('|') != std::string::npos)
        throw std::logic_error("Material model name '" + name +
                               "' is empty or contains '|'.");
      const bool inserted =
        registry()
          .emplace(name, RegistryEntry{description, declare, create})
          .second;
      if (!inserted)
        throw std::logic_error("Material model '" + name +
                               "' is registered twice.");
    }



    std::vector<std::string>
    registered_model_names()
    {
      std::vector<std::string> names;
      for (const auto &entry : registry())
        names.push_back(entry.first);
      return names;
    }



    void
    declare_model_choice(dealii::ParameterHandler &prm)
    {
      const std::vector<std::string> names = registered_model_names();
      if (names.empty())
        throw std::logic_error("No material model is registered.");

      std::string selection;
      std::string help =
        "The material model, chosen by name. Its parameters are in the "
        "subsection of \"Material\" named like the model with the first "
        "letter capitalised (e.g. \"Material/Linear elastic\"). Available "
        "models:";
      for (const std::string &name : names)
        {
          selection += (selection.empty() ? "" : "|") + name;
          help += "\n'" + name + "': " + registry().at(name).description;
        }

      const std::string default_name =
        registry().count(default_model_name) ? default_model_name : names[0];

      prm.declare_entry("Model name",
                        default_name,
                        dealii::Patterns::Selection(selection),
                        help);
      for (const std::string &name : names)
        {
          SubsectionScope model(prm, model_subsection(name));
          registry().at(name).declare(prm);
        }
    }



    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      SubsectionScope material(prm, "Material");
      declare_model_choice(prm);
      prm.declare_entry(
        "Regions",
        "",
        dealii::Patterns::Anything(),
        "Parts of the body with a material of their own, a comma-separated "
        "list of: 'zone' (the points inside the coupling zone of subsection "
        "Coupling, in every Discretization: a particle's position or a "
        "cell's centre), 'far field' (the points outside it), and mesh "
        "material ids (non-negative integers: the gmsh physical volume "
        "tags, physical surfaces in 2D). Each region named here gets a "
        "subsection 'Region <name>' of Material (e.g. 'Material/Region far "
        "field', 'Material/Region 2') with the entries of Material itself: "
        "its 'Model name' and the models' subsections. A material id "
        "region takes precedence over zone and far field; the points of no "
        "region have the material of 'Model name' above. Empty (the "
        "default): one material everywhere.");
    }



    std::unique_ptr<Interface>
    create_model_in(dealii::ParameterHandler &prm,
                    const std::string        &path,
                    const Effects            &effects,
                    const bool                require_effects)
    {
      std::vector<std::string> levels;
      for (std::size_t start = 0;;)
        {
          const std::size_t slash = path.find('/', start);
          levels.push_back(path.substr(start, slash - start));
          if (slash == std::string::npos)
            break;
          start = slash + 1;
        }
      for (const std::string &level : levels)
        prm.enter_subsection(level);
      struct Leave
      {
        dealii::ParameterHandler &prm;
        std::size_t               n;
        ~Leave()
        {
          for (std::size_t i = 0; i < n; ++i)
            prm.leave_subsection();
        }
      } leave{prm, levels.size()};

      const std::string name  = prm.get("Model name");
      const auto        entry = registry().find(name);
      if (entry == registry().end())
        throw InputError(
          path + "/Model name",
          path + "/Model name = '" + name +
            "' is not a registered material model. Registered models: " +
            quoted_list(registered_model_names(), "none") + ".");

      std::unique_ptr<Interface> model = entry->second.create();

      if (require_effects)
        for (const std::string &effect : Effects::material_effect_names())
          if (effects.is_on(effect) && !supports_effect(*model, effect))
            throw InputError(
              "Effects/" + Effects::entry_name(effect),
              "Effects/" + Effects::entry_name(effect) +
                " = true, but material model '" + name + "' cannot simulate " +
                effect + "; models that can: " +
                quoted_list(models_simulating(effect), "none yet") + ".");

      model->set_effects(effects);

      const std::string subsection = model_subsection(name);
      SubsectionScope   model_scope(prm, subsection);
      // A model names the entry it refuses relative to its subsection, and
      // starts its message with that name; prefix both with the path.
      const std::string model_path = path + "/" + subsection;
      try
        {
          model->parse_parameters(prm);
        }
      catch (const InputError &error)
        {
          throw InputError(error.entry().empty()
                             ? model_path
                             : model_path + "/" + error.entry(),
                           model_path + "/" + error.what());
        }
      catch (const std::runtime_error &error)
        {
          throw InputError(model_path,
                           "In subsection " + model_path + ": " + error.what());
        }
      return model;
    }



    bool
    supports_effect(const Interface &model, const std::string &effect)
    {
      const std::vector<std::string> supported = model.supported_effects();
      return std::find(supported.begin(), supported.end(), effect) !=
             supported.end();
    }



    std::vector<std::string>
    models_simulating(const std::string &effect)
    {
      std::vector<std::string> capable;
      for (const auto &other : registry())
        if (supports_effect(*other.second.create(), effect))
          capable.push_back(other.first);
      return capable;
    }



    std::unique_ptr<Interface>
    create_material_model(dealii::ParameterHandler &prm, const Effects &effects)
    {
      return create_model_in(prm, "Material", effects, true);
    }



    Warnings
    plausibility_warnings(const Interface &model, const std::string &name)
    {
      const std::string path = "Material/" + model_subsection(name) + "/";
      Warnings          warnings;
      for (const InputError &w : model.plausibility_warnings())
        warnings.emplace_back(path + w.entry(), w.what());
      return warnings;
    }



    double
    Interface::reference_wave_speed() const
    {
      std::vector<double> state(n_state_variables());
      if (!state.empty())
        initialize_state(state.data());

      Tensor2 identity;
      for (unsigned int d = 0; d < 3; ++d)
        identity[d][d] = 1.;
      return wave_speed(identity, state.data());
    }



    unsigned int
    Interface::vary_per_point(const std::string &name)
    {
      const auto  allowed = point_parameters();
      std::string list;
      for (const auto &a : allowed)
        list += (list.empty() ? "'" : ", '") + a + "'";
      throw InputError(name,
                       "this material model takes no parameter per point" +
                         (list.empty() ? std::string(" (with these effects)")
                                       : ": it can vary " + list));
    }
  } // namespace Material
} // namespace Spall
