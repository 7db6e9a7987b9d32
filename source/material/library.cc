#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/library.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      /** "Region zone", "Region 2": the subsection of a region. */
      std::string
      region_subsection(const RegionKey &key)
      {
        return "Region " + key.text();
      }
    } // namespace



    std::string
    RegionKey::text() const
    {
      switch (kind)
        {
          case Kind::zone:
            return "zone";
          case Kind::far_field:
            return "far field";
          default:
            return std::to_string(id);
        }
    }



    std::vector<RegionKey>
    parse_region_keys(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Material");
      const std::string list = prm.get("Regions");
      prm.leave_subsection();

      std::vector<RegionKey> keys;
      std::set<std::string>  seen;
      std::size_t            start = 0;
      while (start <= list.size())
        {
          const std::size_t comma =
            std::min(list.find(',', start), list.size());
          const std::string item =
            dealii::Utilities::trim(list.substr(start, comma - start));
          start = comma + 1;
          if (item.empty())
            {
              if (comma < list.size() || !keys.empty())
                throw InputError("Material/Regions",
                                 "an empty item in '" + list +
                                   "'; give a comma-separated list of zone, "
                                   "far field and material ids");
              continue;
            }
          RegionKey key;
          if (item == "zone")
            key.kind = RegionKey::Kind::zone;
          else if (item == "far field")
            key.kind = RegionKey::Kind::far_field;
          else if (std::all_of(item.begin(),
                               item.end(),
                               [](const char c) {
                                 return std::isdigit(
                                   static_cast<unsigned char>(c));
                               }) &&
                   item.size() <= 9)
            key.id = std::stoul(item);
          else
            throw InputError(
              "Material/Regions",
              "'" + item +
                "' is not a region; allowed: zone, far field, and mesh "
                "material ids (non-negative integers: the gmsh physical "
                "volume tags)");
          if (!seen.insert(key.text()).second)
            throw InputError("Material/Regions",
                             "region '" + item + "' is named twice");
          keys.push_back(key);
        }
      if (keys.size() + 1 > Library::max_materials)
        throw InputError("Material/Regions",
                         "at most " +
                           std::to_string(Library::max_materials - 1) +
                           " regions");
      return keys;
    }



    bool
    regions_need_zone(dealii::ParameterHandler &prm)
    {
      for (const RegionKey &key : parse_region_keys(prm))
        if (key.kind != RegionKey::Kind::material_id)
          return true;
      return false;
    }



    void
    declare_region_subsections(dealii::ParameterHandler &prm)
    {
      const std::vector<RegionKey> keys = parse_region_keys(prm);
      prm.enter_subsection("Material");
      for (const RegionKey &key : keys)
        {
          prm.enter_subsection(region_subsection(key));
          declare_model_choice(prm);
          prm.leave_subsection();
        }
      prm.leave_subsection();
    }



    Library::Library(const Interface &only, const std::string &model_name)
      : models{&only}
      , names{model_name}
      , paths{"Material"}
    {}



    unsigned int
    Library::n_state_variables() const
    {
      // Computed each time: a random field adds a variable to its model
      // (Interface::vary_per_point()) after the library is made.
      unsigned int n = 0;
      for (const Interface *model : models)
        n = std::max(n, model->n_state_variables());
      return n;
    }



    void
    Library::add_region(const RegionKey   &key,
                        const Interface   &model,
                        const std::string &model_name,
                        const std::string &path)
    {
      if (models.size() >= max_materials)
        throw std::logic_error("Material::Library: too many materials");
      models.push_back(&model);
      names.push_back(model_name);
      paths.push_back(path);
      keys.push_back(key);
    }



    std::string
    Library::label(const unsigned int k) const
    {
      if (k == 0)
        return "body";
      const RegionKey &key = keys[k - 1];
      return key.kind == RegionKey::Kind::material_id
               ? "material id " + key.text()
               : key.text();
    }



    bool
    Library::needs_zone() const
    {
      for (const RegionKey &key : keys)
        if (key.kind != RegionKey::Kind::material_id)
          return true;
      return false;
    }



    unsigned int
    Library::index(const unsigned int material_id, const bool in_zone) const
    {
      unsigned int found = 0;
      for (unsigned int k = 1; k < models.size(); ++k)
        {
          const RegionKey &key = keys[k - 1];
          if (key.kind == RegionKey::Kind::material_id)
            {
              if (key.id == material_id)
                return k;
            }
          else if ((key.kind == RegionKey::Kind::zone) == in_zone)
            found = k;
        }
      return found;
    }



    unsigned int
    Library::zone_material() const
    {
      for (unsigned int k = 1; k < models.size(); ++k)
        if (keys[k - 1].kind == RegionKey::Kind::zone)
          return k;
      return 0;
    }



    std::vector<std::string>
    Library::state_variable_names() const
    {
      std::vector<std::string> all;
      for (const Interface *model : models)
        for (const std::string &name : model->state_variable_names())
          if (std::find(all.begin(), all.end(), name) == all.end())
            all.push_back(name);
      return all;
    }



    std::vector<int>
    Library::slots(const std::string &name) const
    {
      std::vector<int> slot(models.size(), -1);
      for (unsigned int k = 0; k < models.size(); ++k)
        {
          const auto own   = models[k]->state_variable_names();
          const auto found = std::find(own.begin(), own.end(), name);
          if (found != own.end())
            slot[k] = found - own.begin();
        }
      return slot;
    }



    std::vector<int>
    Library::dissipated_energy_slots() const
    {
      std::vector<int> slot(models.size());
      for (unsigned int k = 0; k < models.size(); ++k)
        slot[k] = models[k]->dissipated_energy_index();
      return slot;
    }



    bool
    Library::tracks_dissipation() const
    {
      for (const Interface *model : models)
        if (model->dissipated_energy_index() >= 0)
          return true;
      return false;
    }



    double
    Library::reference_wave_speed() const
    {
      double c = 0;
      for (const Interface *model : models)
        c = std::max(c, model->reference_wave_speed());
      return c;
    }



    std::string
    Library::model_path(const unsigned int k) const
    {
      return paths[k] + "/" + model_subsection(names[k]);
    }



    bool
    Library::find_entry(const std::string &entry,
                        unsigned int      &k,
                        std::string       &relative) const
    {
      for (unsigned int m = 0; m < models.size(); ++m)
        {
          const std::string prefix = model_path(m) + "/";
          if (entry.rfind(prefix, 0) == 0)
            {
              k        = m;
              relative = entry.substr(prefix.size());
              return true;
            }
        }
      return false;
    }



    void
    Library::update(const PointBatch    &batch,
                    const std::uint8_t  *material,
                    std::vector<double> &scratch) const
    {
      // One material: its own layout is the stride (no count per call).
      if (models.size() == 1)
        {
          models[0]->update(batch);
          return;
        }
      const unsigned int n_state = n_state_variables();
      for (std::size_t i = 0; i < batch.n;)
        {
          const unsigned int k = material ? material[i] : 0;
          std::size_t        j = i + 1;
          while (j < batch.n && (material ? material[j] : 0) == k)
            ++j;
          PointBatch part = batch;
          part.n          = j - i;
          part.F          = batch.F + i;
          part.F_old      = batch.F_old + i;
          part.P          = batch.P + i;
          if (batch.characteristic_length)
            part.characteristic_length = batch.characteristic_length + i;
          const unsigned int own = models[k]->n_state_variables();
          double *const      all = batch.state + i * n_state;
          if (own == n_state)
            part.state = all;
          else
            {
              // The model reads its own count per point: pack them.
              scratch.resize(part.n * own);
              for (std::size_t p = 0; p < part.n; ++p)
                std::copy(all + p * n_state,
                          all + p * n_state + own,
                          scratch.data() + p * own);
              part.state = scratch.data();
            }
          models[k]->update(part);
          if (own != n_state)
            for (std::size_t p = 0; p < part.n; ++p)
              std::copy(scratch.data() + p * own,
                        scratch.data() + (p + 1) * own,
                        all + p * n_state);
          i = j;
        }
    }



    void
    Library::initialize_state(const unsigned int k, double *state) const
    {
      std::fill(state, state + n_state_variables(), 0.0);
      models[k]->initialize_state(state);
    }



    Warnings
    Library::plausibility_warnings() const
    {
      Warnings warnings;
      for (unsigned int k = 0; k < models.size(); ++k)
        for (const InputError &w : models[k]->plausibility_warnings())
          warnings.emplace_back(model_path(k) + "/" + w.entry(), w.what());
      return warnings;
    }



    std::string
    Library::description() const
    {
      std::string text = names[0];
      for (unsigned int k = 1; k < models.size(); ++k)
        text += "; " + label(k) + ": " + names[k];
      return text;
    }



    MaterialSet
    create_materials(dealii::ParameterHandler &prm, const Effects &effects)
    {
      const std::vector<RegionKey> keys = parse_region_keys(prm);
      const auto model_name             = [&prm](const std::string &path) {
        prm.enter_subsection("Material");
        if (path != "Material")
          prm.enter_subsection(path.substr(std::string("Material/").size()));
        const std::string name = prm.get("Model name");
        if (path != "Material")
          prm.leave_subsection();
        prm.leave_subsection();
        return name;
      };

      // One material: it must simulate every effect that is on.
      MaterialSet set;
      set.models.push_back(
        create_model_in(prm, "Material", effects, keys.empty()));
      std::vector<std::string> model_names{model_name("Material")};
      set.library =
        std::make_unique<Library>(*set.models[0], model_names.back());
      for (const RegionKey &key : keys)
        {
          const std::string path = "Material/" + region_subsection(key);
          set.models.push_back(create_model_in(prm, path, effects, false));
          model_names.push_back(model_name(path));
          set.library->add_region(key,
                                  *set.models.back(),
                                  model_names.back(),
                                  path);
        }

      // Every effect that is on needs a model that simulates it (one
      // material was checked by create_model_in()).
      for (const std::string &effect : Effects::material_effect_names())
        if (!keys.empty() && effects.is_on(effect))
          {
            bool simulated = false;
            for (const auto &model : set.models)
              simulated = simulated || supports_effect(*model, effect);
            if (!simulated)
              {
                std::string in_use;
                for (const std::string &name : model_names)
                  in_use += (in_use.empty() ? "'" : ", '") + name + "'";
                std::string capable;
                for (const std::string &name : models_simulating(effect))
                  capable += (capable.empty() ? "'" : ", '") + name + "'";
                throw InputError("Effects/" + Effects::entry_name(effect),
                                 "Effects/" + Effects::entry_name(effect) +
                                   " = true, but no material model in use (" +
                                   in_use + ") can simulate " + effect +
                                   "; models that can: " +
                                   (capable.empty() ? std::string("none yet")
                                                    : capable) +
                                   ".");
              }
          }
      return set;
    }
  } // namespace Material
} // namespace Spall
