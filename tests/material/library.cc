// Materials per region (Material/Regions, Material::Library): the region
// subsections exist once a scene names the regions (also from --set),
// every region has its own model and parameters, a material id takes
// precedence over zone and far field, bad lists are refused with the file,
// line and entry, an effect needs one model that simulates it, and a batch
// of points of several materials (with different numbers of state
// variables) is updated exactly as each material alone would update its
// points.
#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/library.h>
#include <spall/scene/scene.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace
{
  using namespace Spall;

  const std::string scene_text = R"(
subsection Material
  set Model name = linear elastic
  subsection Linear elastic
    set Density = 2300
  end
  set Regions = zone, 3
  subsection Region zone
    set Model name = viscous damage
    subsection Viscous damage
      set Preset = hanchak 48 MPa
    end
  end
  subsection Region 3
    set Model name = linear elastic
    subsection Linear elastic
      set Density         = 3400
      set Young's modulus = 60e9
    end
  end
end
)";

  ParameterFile
  parse(const std::string &text, const std::vector<std::string> &overrides = {})
  {
    return ParameterFile(Scene::file_kind(), "regions.prm", text, overrides);
  }

  /** The error message of parsing @p text, or "" if it parses. */
  std::string
  parse_error(const std::string              &text,
              const std::vector<std::string> &overrides = {})
  {
    try
      {
        parse(text, overrides);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  Effects
  effects(ParameterFile &file)
  {
    Effects e;
    e.parse_parameters(file.prm);
    return e;
  }
} // namespace



TEST(MaterialLibrary, EachRegionHasItsOwnModelAndParameters)
{
  ParameterFile         file = parse(scene_text, {"Effects/Damage=true"});
  Material::MaterialSet set =
    Material::create_materials(file.prm, effects(file));
  const Material::Library &library = *set.library;
  ASSERT_EQ(library.size(), 3u);
  EXPECT_EQ(library.model_name(0), "linear elastic");
  EXPECT_EQ(library.model_name(1), "viscous damage");
  EXPECT_EQ(library.model_name(2), "linear elastic");
  EXPECT_EQ(library.label(1), "zone");
  EXPECT_EQ(library.label(2), "material id 3");
  EXPECT_DOUBLE_EQ(library[0].reference_density(), 2300);
  EXPECT_DOUBLE_EQ(library[2].reference_density(), 3400);
  EXPECT_EQ(library.description(),
            "linear elastic; zone: viscous damage; material id 3: linear "
            "elastic");
  EXPECT_TRUE(library.needs_zone());
  EXPECT_EQ(library.zone_material(), 1u);
  EXPECT_EQ(library.n_state_variables(), library[1].n_state_variables());
  // Precedence: material id, then zone / far field, then the body.
  EXPECT_EQ(library.index(3, true), 2u);
  EXPECT_EQ(library.index(3, false), 2u);
  EXPECT_EQ(library.index(0, true), 1u);
  EXPECT_EQ(library.index(0, false), 0u);
  // State variables by name, where each material keeps them.
  const std::vector<int> damage = library.slots("damage");
  EXPECT_EQ(damage[0], -1);
  EXPECT_GE(damage[1], 0);
  EXPECT_EQ(damage[2], -1);
  // An entry of a region's model.
  unsigned int k = 0;
  std::string  relative;
  EXPECT_TRUE(library.find_entry(
    "Material/Region zone/Viscous damage/Tensile strength", k, relative));
  EXPECT_EQ(k, 1u);
  EXPECT_EQ(relative, "Tensile strength");
  EXPECT_FALSE(library.find_entry("Material/Viscous damage/Tensile strength",
                                  k,
                                  relative));
}



TEST(MaterialLibrary, MaterialIdBeforeZoneInAnyOrder)
{
  // The material id region listed first: the zone does not override it.
  ParameterFile         file = parse(scene_text, {"Material/Regions=3, zone"});
  Material::MaterialSet set =
    Material::create_materials(file.prm, effects(file));
  ASSERT_EQ(set.library->label(1), "material id 3");
  EXPECT_EQ(set.library->index(3, true), 1u);
  EXPECT_EQ(set.library->index(3, false), 1u);
  EXPECT_EQ(set.library->index(0, true), 2u);
  EXPECT_EQ(set.library->index(0, false), 0u);
}



TEST(MaterialLibrary, RegionsFromTheCommandLine)
{
  // The regions and their entries from --set alone.
  ParameterFile file =
    parse("set Dimension = 3\n",
          {"Material/Regions=far field",
           "Material/Region far field/Model name=linear elastic",
           "Material/Region far field/Linear elastic/Density=2000"});
  Material::MaterialSet set =
    Material::create_materials(file.prm, effects(file));
  ASSERT_EQ(set.library->size(), 2u);
  EXPECT_EQ(set.library->label(1), "far field");
  EXPECT_DOUBLE_EQ((*set.library)[1].reference_density(), 2000);
  EXPECT_EQ(set.library->index(0, false), 1u);
  EXPECT_EQ(set.library->index(0, true), 0u);
}



TEST(MaterialLibrary, BadRegionsAreRefusedWithFileLineAndEntry)
{
  const std::string prefix  = "subsection Material\n  set Regions = ";
  std::string       message = parse_error(prefix + "zone, zone\nend\n");
  EXPECT_NE(message.find("regions.prm:2: Material/Regions"), std::string::npos)
    << message;
  EXPECT_NE(message.find("named twice"), std::string::npos) << message;
  message = parse_error(prefix + "core\nend\n");
  EXPECT_NE(message.find("'core' is not a region"), std::string::npos)
    << message;
  EXPECT_NE(message.find("allowed: zone, far field, and mesh material ids"),
            std::string::npos)
    << message;
  message = parse_error(prefix + "zone,\nend\n");
  EXPECT_NE(message.find("an empty item"), std::string::npos) << message;
  // A region's subsection without the region: an unknown subsection.
  message = parse_error("subsection Material\n  subsection Region zone\n"
                        "    set Model name = linear elastic\n  end\nend\n");
  EXPECT_NE(message.find("regions.prm:2"), std::string::npos) << message;
  EXPECT_NE(message.find("Region zone"), std::string::npos) << message;
  EXPECT_NE(message.find("Material/Regions"), std::string::npos) << message;
}



TEST(MaterialLibrary, AnEffectNeedsOneModelThatSimulatesIt)
{
  // Damage on: the zone's viscous damage simulates it, the far field's
  // linear elastic model need not.
  {
    ParameterFile file = parse(scene_text, {"Effects/Damage=true"});
    EXPECT_NO_THROW(Material::create_materials(file.prm, effects(file)));
  }
  {
    ParameterFile file =
      parse(scene_text,
            {"Effects/Damage=true",
             "Material/Region zone/Model name=linear elastic"});
    try
      {
        Material::create_materials(file.prm, effects(file));
        ADD_FAILURE() << "no model simulates damage, and no error";
      }
    catch (const InputError &e)
      {
        EXPECT_EQ(e.entry(), "Effects/Damage");
        EXPECT_NE(std::string(e.what()).find("no material model in use"),
                  std::string::npos)
          << e.what();
      }
  }
  // A bad value in a region's model names its path: one the pattern
  // refuses when the file is read, one the model refuses.
  EXPECT_NE(parse_error(scene_text,
                        {"Material/Region 3/Linear elastic/Density=-1"})
              .find("Material/Region 3/Linear elastic/Density: the value '-1' "
                    "is not allowed"),
            std::string::npos);
  {
    ParameterFile file =
      parse(scene_text, {"Material/Region 3/Linear elastic/Density=0"});
    try
      {
        Material::create_materials(file.prm, effects(file));
        ADD_FAILURE() << "a zero density, and no error";
      }
    catch (const InputError &e)
      {
        EXPECT_EQ(e.entry(), "Material/Region 3/Linear elastic/Density")
          << e.what();
      }
  }
}



TEST(MaterialLibrary, MixedBatchUpdatesAsEachMaterialAlone)
{
  // Four materials: linear elastic (no state), viscous damage, linear
  // elastic, HJC (the most state: viscous damage's is packed).
  ParameterFile file =
    parse(scene_text,
          {"Effects/Damage=true",
           "Material/Regions=zone, 3, 5",
           "Material/Region 5/Model name=holmquist johnson cook"});
  Material::MaterialSet set =
    Material::create_materials(file.prm, effects(file));
  const Material::Library &library = *set.library;
  const unsigned int       S       = library.n_state_variables();
  ASSERT_EQ(library.size(), 4u);
  ASSERT_EQ(S, library[3].n_state_variables());
  ASSERT_GT(S, library[1].n_state_variables());
  ASSERT_GT(library[1].n_state_variables(), 0u);
  // 14 points of mixed materials, stretched along x.
  const std::vector<std::uint8_t> material{
    0, 0, 1, 1, 1, 2, 0, 1, 2, 2, 1, 3, 3, 0};
  const std::size_t              n = material.size();
  std::vector<Material::Tensor2> F(n), F_old(n), P(n), P_alone(n);
  std::vector<double>            length(n, 0.01);
  std::vector<double>            state(n * S, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    {
      library.initialize_state(material[i], state.data() + i * S);
      for (unsigned int d = 0; d < 3; ++d)
        F[i][d][d] = F_old[i][d][d] = 1;
      F[i][0][0] += 1e-4 * (1 + i);
      F[i][0][1] = 1e-5 * i;
    }
  std::vector<double> expected = state;
  // Each point alone, in its own model's state layout.
  for (std::size_t i = 0; i < n; ++i)
    {
      const Material::Interface &m = library[material[i]];
      std::vector<double>        own(expected.begin() + i * S,
                              expected.begin() + i * S + m.n_state_variables());
      Material::PointBatch       one;
      one.n                     = 1;
      one.F                     = &F[i];
      one.F_old                 = &F_old[i];
      one.dt                    = 1e-6;
      one.characteristic_length = &length[i];
      one.state                 = own.data();
      one.P                     = &P_alone[i];
      m.update(one);
      std::copy(own.begin(), own.end(), expected.begin() + i * S);
    }
  Material::PointBatch batch;
  batch.n                     = n;
  batch.F                     = F.data();
  batch.F_old                 = F_old.data();
  batch.dt                    = 1e-6;
  batch.characteristic_length = length.data();
  batch.state                 = state.data();
  batch.P                     = P.data();
  std::vector<double> scratch;
  library.update(batch, material.data(), scratch);
  for (std::size_t i = 0; i < n; ++i)
    {
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b)
          EXPECT_EQ(P[i][a][b], P_alone[i][a][b]) << "point " << i;
      for (unsigned int s = 0; s < S; ++s)
        EXPECT_EQ(state[i * S + s], expected[i * S + s])
          << "point " << i << ", state " << s;
    }
  // The materials differ: the body's model everywhere gives another
  // stress at the point of material id 3 (so the comparison above could
  // fail).
  std::vector<double>            body_state(n * S, 0.0);
  std::vector<Material::Tensor2> P_body(n);
  for (std::size_t i = 0; i < n; ++i)
    library.initialize_state(0, body_state.data() + i * S);
  batch.state = body_state.data();
  batch.P     = P_body.data();
  library.update(batch, nullptr, scratch);
  EXPECT_GT(std::abs(P_body[5][0][0] - P[5][0][0]), 0.1 * std::abs(P[5][0][0]));
}
