// Build a Model from a scene text the way a run does, for tests
// that look inside the discretisation (patch test, conversion).
#ifndef spall_tests_coupling_build_model_h
#define spall_tests_coupling_build_model_h

#include <spall/base/effects.h>
#include <spall/model/model.h>
#include <spall/scene/scene.h>

#include "../test_utilities.h"

#include <fstream>
#include <memory>
#include <string>

namespace SpallTest
{
  template <int dim>
  struct BuiltModel
  {
    std::unique_ptr<Spall::Scene>               scene;
    Spall::Effects                              effects;
    Spall::ModelParameters                      parameters;
    std::unique_ptr<Spall::Material::Interface> material;
    std::unique_ptr<Spall::Model<dim>>          model;
  };

  /** Write @p text to a scratch scene file and build its model. */
  template <int dim>
  BuiltModel<dim>
  build_model(const std::string &name, const std::string &text)
  {
    BuiltModel<dim>   b;
    const std::string file = scratch_dir(name) + "/scene.prm";
    std::ofstream(file) << text;
    b.scene = std::make_unique<Spall::Scene>(file, std::vector<std::string>{});
    auto &prm = b.scene->prm;
    b.effects.parse_parameters(prm);
    b.parameters.parse_parameters(
      prm, dim, b.scene->discretization(), "", b.effects);
    b.material = Spall::Material::create_material_model(prm, b.effects);
    b.model    = std::make_unique<Spall::Model<dim>>(b.parameters,
                                                  *b.material,
                                                  MPI_COMM_WORLD);
    b.model->setup();
    return b;
  }
} // namespace SpallTest

#endif
