// Model<dim>::write_output: the VTU files of one time level.
#include <spall/model/model.h>
#include <spall/output/atomic_file.h>
#include <spall/output/vtu_writer.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace Spall
{
  namespace
  {
    /**
     * Two unit vectors that with the unit vector @p n make an orthonormal
     * basis (3D; the crack disks and the projectile's rings).
     */
    template <int dim>
    std::array<dealii::Tensor<1, dim>, 2>
    plane_basis(const dealii::Tensor<1, dim> &n)
    {
      dealii::Tensor<1, dim> a, b;
      a[std::abs(n[0]) < 0.9 ? 0 : 1] = 1;
      a -= (a * n) * n;
      a /= a.norm();
      b[0] = n[1] * a[2] - n[2] * a[1];
      b[1] = n[2] * a[0] - n[0] * a[2];
      b[2] = n[0] * a[1] - n[1] * a[0];
      return {{a, b}};
    }
  } // namespace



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
      {
        // The projectile's outline, the part after the others.
        if (contact)
          files.emplace_back(write_projectile(directory, number), files.size());
        return files;
      }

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
    std::vector<Output::PointField> fields = {{"displacement", 3, disp.data()},
                                              {"velocity", 3, vel.data()},
                                              {"stress", 9, stress.data()},
                                              {"pressure", 1, pressure.data()},
                                              {"volume",
                                               1,
                                               sub.volume().data()}};
    // Each name once; 0 where a particle's material has no such variable.
    const auto                       names  = material.state_variable_names();
    const unsigned int               stride = material.n_state_variables();
    std::vector<std::vector<double>> state(names.size(),
                                           std::vector<double>(n));
    for (unsigned int s = 0; s < names.size(); ++s)
      {
        const std::vector<int> slot = material.slots(names[s]);
        for (unsigned int i = 0; i < n; ++i)
          {
            const int component = slot[sub.material_of(i)];
            state[s][i]         = component >= 0
                                    ? sub.material_state()[i * stride + component]
                                    : 0.0;
          }
        fields.push_back({names[s], 1, state[s].data()});
      }
    std::vector<double> material_index;
    if (material.size() > 1)
      {
        material_index.resize(n);
        for (unsigned int i = 0; i < n; ++i)
          material_index[i] = sub.material_of(i);
        fields.push_back({"material", 1, material_index.data()});
      }
    std::vector<double> cracked, released;
    if (fracture)
      {
        cracked.resize(n);
        released.resize(n);
        for (unsigned int i = 0; i < n; ++i)
          {
            cracked[i]  = fracture->is_cracked(i);
            released[i] = sub.is_released(i);
          }
        fields.push_back({"cracked", 1, cracked.data()});
        fields.push_back({"released", 1, released.data()});
      }
    std::ostringstream name;
    name << "particles-" << std::setw(5) << std::setfill('0') << number
         << ".vtu";
    Output::write_point_cloud_vtu(directory + "/" + name.str(),
                                  sub.current_positions(),
                                  fields);
    // Part 1 beside an FE part 0, part 0 alone.
    files.emplace_back(name.str(), fe_domain ? 1 : 0);
    unsigned int part = fe_domain ? 2 : 1;
    if (fracture)
      files.emplace_back(write_cracks(directory, number), part++);
    if (contact)
      files.emplace_back(write_projectile(directory, number), part++);
    return files;
  }



  template <int dim>
  std::string
  Model<dim>::write_projectile(const std::string &directory,
                               const unsigned int number) const
  {
    // The outline of the rigid projectile at its current position: in 2D
    // its profile on both sides of the axis (a closed polyline of
    // segments), in 3D rings of 16 segments at stations along the axis and
    // 8 generators.
    const auto                         &body  = contact->projectile();
    const auto                         &shape = body.shape();
    const dealii::Point<dim>            tip   = contact->tip(displacement);
    const dealii::Tensor<1, dim>        e     = body.axis();
    std::vector<dealii::Tensor<1, dim>> radial;
    if (dim == 2)
      {
        dealii::Tensor<1, dim> p;
        p[0]   = -e[1];
        p[1]   = e[0];
        radial = {p, -p};
      }
    else
      {
        const auto [a, b] = plane_basis(e);
        for (unsigned int k = 0; k < 16; ++k)
          radial.push_back(std::cos(k * M_PI / 8) * a +
                           std::sin(k * M_PI / 8) * b);
      }
    // Stations along the axis: dense on the nose, then the shank.
    std::vector<double> zeta;
    const double        nose = shape.nose_length(), length = shape.length();
    for (unsigned int k = 0; k <= 16; ++k)
      zeta.push_back(nose * k / 16.0);
    for (unsigned int k = 1; k <= 8; ++k)
      zeta.push_back(nose + (length - nose) * k / 8.0);
    std::vector<std::array<double, 3>>     points;
    std::vector<std::vector<unsigned int>> cells;
    auto point = [&](const double z, const dealii::Tensor<1, dim> &r) {
      const dealii::Point<dim> x =
        tip - z * e + shape.radius(std::min(z, length * (1 - 1e-12))) * r;
      std::array<double, 3> p = {{0, 0, 0}};
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = x[d];
      points.push_back(p);
      return static_cast<unsigned int>(points.size() - 1);
    };
    // Generators (in 3D every second radial direction).
    for (unsigned int g = 0; g < radial.size(); g += (dim == 2 ? 1 : 2))
      {
        unsigned int previous = point(0, radial[g]);
        for (std::size_t k = 1; k < zeta.size(); ++k)
          {
            const unsigned int next = point(zeta[k], radial[g]);
            cells.push_back({previous, next});
            previous = next;
          }
      }
    // Rings (3D) or the base (2D).
    if (dim == 2)
      cells.push_back({point(length * (1 - 1e-12), radial[0]),
                       point(length * (1 - 1e-12), radial[1])});
    else
      for (std::size_t k = 4; k < zeta.size(); k += 4)
        {
          std::vector<unsigned int> ring;
          for (const auto &r : radial)
            ring.push_back(point(zeta[k], r));
          for (std::size_t j = 0; j < ring.size(); ++j)
            cells.push_back({ring[j], ring[(j + 1) % ring.size()]});
        }
    std::ostringstream name;
    name << "projectile-" << std::setw(5) << std::setfill('0') << number
         << ".vtu";
    Output::write_polygons_vtu(directory + "/" + name.str(), points, cells, {});
    return name.str();
  }



  template <int dim>
  void
  Model<dim>::write_crack_table(const std::string &filename) const
  {
    Output::write_atomically(filename, [&](std::ostream &out) {
      out << "time,particle";
      for (const char *q : {"x", "n"})
        for (unsigned int d = 0; d < dim; ++d)
          out << ',' << q << char('x' + d);
      out << ",radius\n" << std::setprecision(10);
      for (const auto &crack : fracture->cracks())
        {
          out << crack.time << ',' << crack.particle;
          for (unsigned int d = 0; d < dim; ++d)
            out << ',' << crack.centre[d];
          for (unsigned int d = 0; d < dim; ++d)
            out << ',' << crack.normal[d];
          out << ',' << crack.radius << '\n';
        }
    });
  }



  template <int dim>
  std::string
  Model<dim>::write_cracks(const std::string &directory,
                           const unsigned int number) const
  {
    // Each crack in the current configuration: its particle's current
    // position plus F times the crack's reference extent (a segment in 2D,
    // an octagon in its plane in 3D); cell data: when it formed, and its
    // current unit normal (F^{-T} n).
    const auto                            &sub   = *particle_domain;
    const auto                            &x_now = sub.current_positions();
    std::vector<std::array<double, 3>>     points;
    std::vector<std::vector<unsigned int>> cells;
    std::vector<double>                    formed, normal;
    for (const auto &crack : fracture->cracks())
      {
        const Material::Tensor2 &F = sub.deformation_gradient()[crack.particle];
        std::vector<dealii::Tensor<1, dim>> extent;
        if (dim == 2)
          {
            dealii::Tensor<1, dim> t;
            t[0]   = -crack.normal[1];
            t[1]   = crack.normal[0];
            extent = {crack.radius * t, -crack.radius * t};
          }
        else
          {
            const auto [a, b] = plane_basis(crack.normal);
            for (unsigned int k = 0; k < 8; ++k)
              extent.push_back(crack.radius * (std::cos(k * M_PI / 4) * a +
                                               std::sin(k * M_PI / 4) * b));
          }
        std::vector<unsigned int> cell;
        for (const auto &e : extent)
          {
            std::array<double, 3> p = x_now[crack.particle];
            for (unsigned int r = 0; r < dim; ++r)
              for (unsigned int c = 0; c < dim; ++c)
                p[r] += F[r][c] * e[c];
            cell.push_back(points.size());
            points.push_back(p);
          }
        cells.push_back(cell);
        formed.push_back(crack.time);
        const Material::Tensor2 G    = dealii::transpose(dealii::invert(F));
        std::array<double, 3>   m    = {{0, 0, 0}};
        double                  norm = 0;
        for (unsigned int r = 0; r < dim; ++r)
          {
            for (unsigned int c = 0; c < dim; ++c)
              m[r] += G[r][c] * crack.normal[c];
            norm += m[r] * m[r];
          }
        for (unsigned int r = 0; r < 3; ++r)
          normal.push_back(norm > 0 ? m[r] / std::sqrt(norm) : 0.0);
      }
    std::ostringstream name;
    name << "cracks-" << std::setw(5) << std::setfill('0') << number << ".vtu";
    Output::write_polygons_vtu(directory + "/" + name.str(),
                               points,
                               cells,
                               {{"time formed", 1, formed.data()},
                                {"normal", 3, normal.data()}});
    return name.str();
  }



#define INSTANTIATE(dim)                                                         \
  template std::vector<std::pair<std::string, unsigned int>>                     \
                       Model<dim>::write_output(const std::string &,             \
                           const unsigned int,              \
                           const bool,                      \
                           const bool);                     \
  template void        Model<dim>::write_crack_table(const std::string &) const; \
  template std::string Model<dim>::write_cracks(const std::string &,             \
                                                const unsigned int) const;       \
  template std::string Model<dim>::write_projectile(const std::string &,         \
                                                    const unsigned int) const;
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
