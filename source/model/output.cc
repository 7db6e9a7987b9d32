// Model<dim>::write_output: the VTU files of one time level.
#include <spall/model/model.h>
#include <spall/output/vtu_writer.h>

#include <iomanip>
#include <sstream>

namespace Spall
{
  template <int dim>
  void
  Model<dim>::copy_particle_slices()
  {
    if (!particle_domain)
      return;
    const unsigned int end = n_fe_nodes + n_particles();
    std::copy(displacement.begin() + n_fe_nodes,
              displacement.begin() + end,
              particle_domain->displacement.begin());
    std::copy(velocity.begin() + n_fe_nodes,
              velocity.begin() + end,
              particle_domain->velocity.begin());
  }



  template <int dim>
  std::vector<std::pair<std::string, unsigned int>>
  Model<dim>::write_output(const std::string &directory,
                           const unsigned int number,
                           const bool         fe_mesh,
                           const bool         particles)
  {
    std::vector<std::pair<std::string, unsigned int>> files;
    if (fe_domain && fe_mesh)
      files.emplace_back(fe_domain->write_vtu(directory,
                                              "fe",
                                              number,
                                              displacement.data(),
                                              velocity.data()),
                         0);
    if (!particle_domain || !particles)
      return files;

    copy_particle_slices();
    const auto         &sub = *particle_domain;
    const unsigned int  n   = sub.n_particles();
    const Vector        u   = sub.physical_displacement();
    const Vector        v   = sub.physical_velocity();
    std::vector<double> disp(3 * n, 0.0), vel(3 * n, 0.0), stress(9 * n),
      pressure(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        for (unsigned int d = 0; d < dim; ++d)
          {
            disp[3 * i + d] = u[i][d];
            vel[3 * i + d]  = v[i][d];
          }
        const Material::Tensor2 s =
          Material::cauchy_stress(sub.first_piola_stress()[i],
                                  sub.deformation_gradient()[i]);
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            stress[9 * i + 3 * a + b] = s[a][b];
        pressure[i] = -dealii::trace(s) / 3;
      }
    std::vector<Output::PointField>  fields = {{"displacement", 3, disp.data()},
                                               {"velocity", 3, vel.data()},
                                               {"stress", 9, stress.data()},
                                               {"pressure", 1, pressure.data()},
                                               {"volume",
                                                1,
                                                sub.volume().data()}};
    const auto                       names  = material.state_variable_names();
    const unsigned int               n_state = names.size();
    std::vector<std::vector<double>> state(n_state, std::vector<double>(n));
    for (unsigned int s = 0; s < n_state; ++s)
      {
        for (unsigned int i = 0; i < n; ++i)
          state[s][i] = sub.material_state()[i * n_state + s];
        fields.push_back({names[s], 1, state[s].data()});
      }
    std::ostringstream name;
    name << "particles-" << std::setw(5) << std::setfill('0') << number
         << ".vtu";
    Output::write_point_cloud_vtu(directory + "/" + name.str(),
                                  sub.current_positions(),
                                  fields);
    // Part 1 beside an FE part 0, part 0 alone.
    files.emplace_back(name.str(), fe_domain ? 1 : 0);
    return files;
  }



#define INSTANTIATE(dim)                                     \
  template std::vector<std::pair<std::string, unsigned int>> \
  Model<dim>::write_output(const std::string &,              \
                           const unsigned int,               \
                           const bool,                       \
                           const bool);
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
