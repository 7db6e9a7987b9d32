// The material registry and the parameter handling of subsections
// "Material" and "Effects": models are chosen by name, bad values are
// refused with a message naming the entry, and an effect that the model
// cannot simulate is refused rather than silently ignored.
#include <deal.II/base/parameter_handler.h>

#include <spall/base/effects.h>
#include <spall/base/input_error.h>
#include <spall/material/interface.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace Spall
{
  namespace Material
  {
    namespace
    {
      /**
       * A model that claims to simulate damage, registered only in this
       * test, so that the "models that can" part of the message is tested.
       */
      class DamageTestModel : public Interface
      {
      public:
        static void
        declare_parameters(dealii::ParameterHandler &prm)
        {
          prm.declare_entry("Density", "1000", dealii::Patterns::Double(0.));
        }
        void
        parse_parameters(dealii::ParameterHandler &prm) override
        {
          density = prm.get_double("Density");
        }
        double
        reference_density() const override
        {
          return density;
        }
        void
        update(const PointBatch &) const override
        {}
        double
        wave_speed(const Tensor2 &, const double *) const override
        {
          return 1.;
        }
        std::vector<std::string>
        supported_effects() const override
        {
          return {EffectName::damage};
        }

      private:
        double density = 0.;
      };
    } // namespace

    SPALL_REGISTER_MATERIAL_MODEL(DamageTestModel,
                                  "test damage model",
                                  "A stub that claims to simulate damage.")
  } // namespace Material
} // namespace Spall

namespace
{
  using Spall::Effects;

  /** Declare Material and Effects, parse @p input, return the model. */
  std::unique_ptr<Spall::Material::Interface>
  create(const std::string &input)
  {
    dealii::ParameterHandler prm;
    Spall::Material::declare_parameters(prm);
    Effects::declare_parameters(prm);
    prm.parse_input_from_string(input);
    Effects effects;
    effects.parse_parameters(prm);
    return Spall::Material::create_material_model(prm, effects);
  }

  /** The message of the std::runtime_error that @p f throws, or "". */
  template <typename Function>
  std::string
  runtime_error_message(const Function &f)
  {
    try
      {
        f();
      }
    catch (const std::runtime_error &error)
      {
        return error.what();
      }
    return "";
  }

  /**
   * The entry named by the Spall::InputError that @p f throws (the front
   * end points at the line that set it), or "<none>".
   */
  template <typename Function>
  std::string
  input_error_entry(const Function &f)
  {
    try
      {
        f();
      }
    catch (const Spall::InputError &error)
      {
        return error.entry();
      }
    return "<none>";
  }

  bool
  contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }
} // namespace



TEST(MaterialRegistry, BothElasticModelsAreRegistered)
{
  const std::vector<std::string> names =
    Spall::Material::registered_model_names();
  for (const std::string name : {"linear elastic", "neo-Hookean"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}



TEST(MaterialRegistry, DefaultIsLinearElastic)
{
  const auto model = create("");
  // Defaults: concrete with rho = 2400, E = 30 GPa, nu = 0.2.
  EXPECT_EQ(model->reference_density(), 2400.);
  const double lambda = 30e9 * 0.2 / (1.2 * 0.6), mu = 30e9 / 2.4;
  EXPECT_NEAR(model->reference_wave_speed(),
              std::sqrt((lambda + 2. * mu) / 2400.),
              1e-12 * 4000.);
}



// Each model is selected by name and reads its own subsection, named like
// the model with the first letter capitalised.
TEST(MaterialRegistry, SelectEachModelByName)
{
  const auto elastic = create("subsection Material\n"
                              "  set Model name = linear elastic\n"
                              "  subsection Linear elastic\n"
                              "    set Density = 2000\n"
                              "    set Young's modulus = 20e9\n"
                              "    set Poisson's ratio = 0.25\n"
                              "    set Kinematics = small strain\n"
                              "  end\n"
                              "end\n");
  EXPECT_EQ(elastic->reference_density(), 2000.);
  // nu = 0.25: lambda = mu = E / 2.5, lambda + 2 mu = 1.2 E.
  EXPECT_NEAR(elastic->reference_wave_speed(),
              std::sqrt(1.2 * 20e9 / 2000.),
              1e-12 * 4000.);

  const auto neo = create("subsection Material\n"
                          "  set Model name = neo-Hookean\n"
                          "  subsection Neo-Hookean\n"
                          "    set Density = 1000\n"
                          "    set Young's modulus = 1e6\n"
                          "    set Poisson's ratio = 0\n"
                          "  end\n"
                          "end\n");
  EXPECT_EQ(neo->reference_density(), 1000.);
  // nu = 0: lambda = 0, 2 mu = E.
  EXPECT_NEAR(neo->reference_wave_speed(), std::sqrt(1e6 / 1000.), 1e-12);
}



// An unknown name is refused when the file is read: "Model name" is a
// Patterns::Selection of the registered names, and deal.II's message names
// the entry. create_material_model() checks again for a handler declared
// some other way.
TEST(MaterialRegistry, UnknownModelNameIsRefused)
{
  dealii::ParameterHandler prm;
  Spall::Material::declare_parameters(prm);
  try
    {
      prm.parse_input_from_string("subsection Material\n"
                                  "  set Model name = granite\n"
                                  "end\n");
      ADD_FAILURE() << "unknown model name accepted";
    }
  catch (const std::exception &error)
    {
      EXPECT_TRUE(contains(error.what(), "Model name")) << error.what();
      EXPECT_TRUE(contains(error.what(), "granite")) << error.what();
    }

  dealii::ParameterHandler loose;
  loose.enter_subsection("Material");
  loose.declare_entry("Model name", "granite", dealii::Patterns::Anything());
  loose.leave_subsection();
  const std::string message = runtime_error_message(
    [&] { Spall::Material::create_material_model(loose, Effects()); });
  EXPECT_TRUE(contains(message, "Material/Model name = 'granite'")) << message;
  EXPECT_TRUE(contains(message, "'linear elastic'")) << message;
  EXPECT_TRUE(contains(message, "'neo-Hookean'")) << message;
  EXPECT_EQ(input_error_entry([&] {
              Spall::Material::create_material_model(loose, Effects());
            }),
            "Material/Model name");
}



TEST(MaterialRegistry, PoissonsRatioOfOneHalfIsRefused)
{
  for (const std::string model : {"Linear elastic", "Neo-Hookean"})
    {
      std::string name          = model;
      name[0]                   = static_cast<char>(std::tolower(name[0]));
      const std::string message = runtime_error_message([&] {
        create("subsection Material\n"
               "  set Model name = " +
               name +
               "\n"
               "  subsection " +
               model +
               "\n"
               "    set Poisson's ratio = 0.5\n"
               "  end\n"
               "end\n");
      });
      EXPECT_TRUE(contains(message, "Material/" + model)) << message;
      EXPECT_TRUE(contains(message, "Poisson's ratio = 0.5")) << message;
      EXPECT_TRUE(contains(message, "[0, 0.5)")) << message;
      EXPECT_EQ(input_error_entry([&] {
                  create("subsection Material\n"
                         "  set Model name = " +
                         name + "\n  subsection " + model +
                         "\n    set Poisson's ratio = 0.5\n  end\nend\n");
                }),
                "Material/" + model + "/Poisson's ratio");
    }
}



// Zero density passes the pattern (Patterns::Double(0)) but is refused by
// the model; a negative one is refused by the pattern. Both messages name
// the entry.
TEST(MaterialRegistry, NonPositiveDensityIsRefused)
{
  const std::string message = runtime_error_message([] {
    create("subsection Material\n"
           "  subsection Linear elastic\n"
           "    set Density = 0\n"
           "  end\n"
           "end\n");
  });
  EXPECT_TRUE(contains(message, "Material/Linear elastic")) << message;
  EXPECT_TRUE(contains(message, "Density = 0")) << message;
  EXPECT_TRUE(contains(message, "must be > 0")) << message;
  EXPECT_EQ(input_error_entry([] {
              create("subsection Material\n"
                     "  subsection Linear elastic\n"
                     "    set Density = 0\n"
                     "  end\n"
                     "end\n");
            }),
            "Material/Linear elastic/Density");

  try
    {
      create("subsection Material\n"
             "  subsection Neo-Hookean\n"
             "    set Density = -1\n"
             "  end\n"
             "end\n");
      ADD_FAILURE() << "negative density accepted";
    }
  catch (const std::exception &error)
    {
      EXPECT_TRUE(contains(error.what(), "Density")) << error.what();
      EXPECT_TRUE(contains(error.what(), "-1")) << error.what();
    }
}



// An effect that the chosen model cannot simulate is refused, naming the
// entry, the model and the models that can.
TEST(MaterialRegistry, UnsupportedEffectIsRefused)
{
  const std::string damage = runtime_error_message([] {
    create("subsection Effects\n"
           "  set Damage = true\n"
           "end\n");
  });
  EXPECT_TRUE(contains(damage,
                       "Effects/Damage = true, but material model 'linear "
                       "elastic' cannot simulate damage"))
    << damage;
  EXPECT_TRUE(contains(damage,
                       "models that can: 'holmquist johnson cook', 'test "
                       "damage model', 'viscous damage'"))
    << damage;
  EXPECT_EQ(input_error_entry(
              [] { create("subsection Effects\n  set Damage = true\nend\n"); }),
            "Effects/Damage");

  const std::string rate = runtime_error_message([] {
    create("subsection Effects\n"
           "  set Rate effect = true\n"
           "end\n"
           "subsection Material\n"
           "  set Model name = neo-Hookean\n"
           "end\n");
  });
  EXPECT_TRUE(contains(rate,
                       "Effects/Rate effect = true, but material model "
                       "'neo-Hookean' cannot simulate rate effect"))
    << rate;
  EXPECT_TRUE(contains(rate,
                       "models that can: 'holmquist johnson cook', "
                       "'viscous damage'"))
    << rate;

  // Effects that are not the material's business do not involve it.
  EXPECT_NO_THROW(create("subsection Effects\n"
                         "  set Contact = true\n"
                         "  set Gravity = true\n"
                         "end\n"));
  // A model that supports damage is accepted.
  EXPECT_NO_THROW(create("subsection Effects\n"
                         "  set Damage = true\n"
                         "end\n"
                         "subsection Material\n"
                         "  set Model name = test damage model\n"
                         "end\n"));
}



TEST(Effects, BannerListsActiveEffects)
{
  Effects effects;
  EXPECT_TRUE(effects.active().empty());
  EXPECT_EQ(effects.banner(), "Active effects: none (elastic response only)");

  effects.damage  = true;
  effects.gravity = true;
  EXPECT_EQ(effects.active(), (std::vector<std::string>{"damage", "gravity"}));
  EXPECT_EQ(effects.banner(), "Active effects: damage, gravity");
}



TEST(Effects, ParseParameters)
{
  dealii::ParameterHandler prm;
  Effects::declare_parameters(prm);
  prm.parse_input_from_string("subsection Effects\n"
                              "  set Rate effect = true\n"
                              "  set Pressure function = true\n"
                              "  set Cracking = true\n"
                              "  set Contact = true\n"
                              "  set Friction = true\n"
                              "  set Gravity acceleration = 0, -9.81, 0\n"
                              "end\n");
  Effects effects;
  effects.parse_parameters(prm);
  EXPECT_EQ(effects.banner(),
            "Active effects: rate effect, pressure function, cracking, "
            "contact, friction");
  EXPECT_FALSE(effects.damage);
  EXPECT_FALSE(effects.gravity);
  EXPECT_EQ(effects.gravity_acceleration,
            (dealii::Tensor<1, 3>({0., -9.81, 0.})));
  EXPECT_TRUE(effects.is_on(Spall::EffectName::cracking));
  EXPECT_EQ(Effects::entry_name(Spall::EffectName::pressure_function),
            "Pressure function");
  EXPECT_THROW(effects.is_on("telepathy"), std::invalid_argument);

  // The default gravity points down z.
  EXPECT_EQ(Effects().gravity_acceleration,
            (dealii::Tensor<1, 3>({0., 0., -9.81})));

  // Friction without contact would do nothing: refused.
  dealii::ParameterHandler prm2;
  Effects::declare_parameters(prm2);
  prm2.parse_input_from_string("subsection Effects\n"
                               "  set Friction = true\n"
                               "end\n");
  const std::string message =
    runtime_error_message([&] { Effects().parse_parameters(prm2); });
  EXPECT_TRUE(contains(message, "Effects/Friction = true")) << message;
}
