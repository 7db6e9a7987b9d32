#ifndef spall_material_library_h
#define spall_material_library_h

#include <spall/base/plausibility.h>
#include <spall/material/interface.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace Spall
{
  struct Effects;

  namespace Material
  {
    /**
     * Which points a region's material applies to (Material/Regions): the
     * points inside the coupling zone, those outside it, or the points of
     * one mesh material id (a gmsh physical volume).
     */
    struct RegionKey
    {
      enum class Kind
      {
        zone,
        far_field,
        material_id
      };
      Kind         kind = Kind::material_id;
      unsigned int id   = 0;

      /** "zone", "far field" or the id, as Material/Regions writes it. */
      std::string text() const;
    };

    /**
     * The keys of Material/Regions, read from @p prm (at the top level).
     * Throws InputError naming the entry for an item that is no region
     * or is named twice.
     */
    std::vector<RegionKey> parse_region_keys(dealii::ParameterHandler &prm);

    /** Whether Material/Regions names zone or far field. */
    bool regions_need_zone(dealii::ParameterHandler &prm);

    /**
     * Declare, for each region named in Material/Regions, the subsection
     * "Material/Region <key>" with the entries of "Material" itself: its
     * "Model name" and one subsection per model. Called between a first,
     * lenient parse of a scene and the strict one (ParameterFileKind).
     */
    void declare_region_subsections(dealii::ParameterHandler &prm);

    /**
     * The materials of one body and which point has which (doc/theory.md
     * §19): material 0 is the body's (Material/Model name), the others
     * those of Material/Regions. A material-id region takes precedence
     * over zone and far field, which take precedence over the body's. The
     * models are not owned (MaterialSet owns them); a library is cheap to
     * copy, and a body of one material is a library of one, so code that
     * has one model passes it where a library is expected.
     *
     * Every point's state holds n_state_variables() doubles, the largest
     * count of the materials; a model sees only its own first ones.
     */
    class Library
    {
    public:
      /**
       * A body of the one material @p only (called @p model_name in
       * messages and output).
       */
      Library(const Interface   &only, // NOLINT: implicit on purpose
              const std::string &model_name = "");

      /**
       * Add the material @p model, named @p model_name, for the points of
       * @p key; its entries are in subsection @p path ("Material/Region
       * zone").
       */
      void add_region(const RegionKey   &key,
                      const Interface   &model,
                      const std::string &model_name,
                      const std::string &path);

      /** Number of materials (the body's and one per region). */
      unsigned int
      size() const
      {
        return models.size();
      }

      const Interface &
      operator[](const unsigned int k) const
      {
        return *models[k];
      }

      /** Name of material @p k's model ("viscous damage"). */
      const std::string &
      model_name(const unsigned int k) const
      {
        return names[k];
      }

      /** "body", "zone", "far field" or "material id 3". */
      std::string label(const unsigned int k) const;

      /** Whether some region is the zone or the far field. */
      bool needs_zone() const;

      /**
       * The material of a point of mesh material id @p material_id,
       * inside (@p in_zone) the coupling zone or outside it.
       */
      unsigned int index(const unsigned int material_id,
                         const bool         in_zone) const;

      /**
       * The material whose strength the far field is measured against
       * (summary.json far_field.max_strength_ratio): the zone region's if
       * there is one, else the body's.
       */
      unsigned int zone_material() const;

      /** Doubles of state per point: the largest count of the materials. */
      unsigned int n_state_variables() const;

      /** The state variable names of all materials, each once, in order. */
      std::vector<std::string> state_variable_names() const;

      /**
       * For state variable @p name, its index in each material's state,
       * -1 where the material has none.
       */
      std::vector<int> slots(const std::string &name) const;

      /**
       * The index of each material's dissipated energy, -1 where it does
       * not track it (Interface::dissipated_energy_index()).
       */
      std::vector<int> dissipated_energy_slots() const;

      /** Whether some material tracks its dissipation. */
      bool tracks_dissipation() const;

      /** The largest reference_wave_speed() of the materials. Units: m/s. */
      double reference_wave_speed() const;

      /**
       * Material @p k and the entry relative to its model's subsection of
       * a parameter path @p entry ("Material/Viscous damage/Tensile
       * strength", "Material/Region zone/Viscous damage/Tensile strength"):
       * returns false if @p entry is in no material's model subsection.
       */
      bool find_entry(const std::string &entry,
                      unsigned int      &k,
                      std::string       &relative) const;

      /** The subsection path of material @p k's model ("Material/Viscous
       * damage"). */
      std::string model_path(const unsigned int k) const;

      /**
       * Update the points of @p batch, point i being of material
       * @p material[i] (nullptr: all of material 0), state with
       * n_state_variables() per point. Runs of one material go to its model
       * in one call; a model with fewer state variables gets its own packed
       * in @p scratch.
       */
      void update(const PointBatch    &batch,
                  const std::uint8_t  *material,
                  std::vector<double> &scratch) const;

      /** Set the state of a point of material @p k to the virgin state. */
      void initialize_state(const unsigned int k, double *state) const;

      /** Plausibility warnings of every material, entries with paths. */
      Warnings plausibility_warnings() const;

      /** "viscous damage" or "viscous damage; far field: linear elastic". */
      std::string description() const;

      /** The largest number of materials a body can have. */
      static constexpr unsigned int max_materials = 255;

    private:
      std::vector<const Interface *> models;
      std::vector<std::string>       names;
      std::vector<std::string>       paths;
      std::vector<RegionKey>         keys; // keys[k - 1] of material k
    };

    /**
     * The models of a body, owned, and their Library: the body's model of
     * Material/Model name and one per region of Material/Regions, each
     * parsed from its subsection. Every effect that is on must be
     * simulated by at least one of them (a far field may be linear elastic
     * in a scene with damage on); each model is told the effects.
     */
    struct MaterialSet
    {
      std::vector<std::unique_ptr<Interface>> models;
      std::unique_ptr<Library>                library;
    };

    MaterialSet create_materials(dealii::ParameterHandler &prm,
                                 const Effects            &effects);
  } // namespace Material
} // namespace Spall

#endif
