// Simulation<dim>: what a run writes (statistics.csv, probes.csv, VTU/PVD,
// summary.json).
#include <deal.II/base/mpi.h>

#include <spall/base/deterministic_sum.h>
#include <spall/base/memory.h>
#include <spall/base/point_string.h>
#include <spall/output/atomic_file.h>
#include <spall/output/summary_json.h>
#include <spall/run/simulation.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace Spall
{
  template <int dim>
  void
  Simulation<dim>::start_output()
  {
    directory = output_parameters.directory;
    if (root)
      std::filesystem::create_directories(directory);
    MPI_Barrier(communicator);
    if (root)
      {
        const std::string copy =
          scene.name() == "<default scene>"
            ? "default-scene.prm"
            : std::filesystem::path(scene.name()).filename().string();
        Output::write_atomically(directory + "/" + copy,
                                 [&](std::ostream &o) { o << scene.text(); });
        if (!scene.overrides().empty())
          Output::write_atomically(directory + "/overrides.txt",
                                   [&](std::ostream &o) {
                                     for (const auto &s : scene.overrides())
                                       o << "--set \"" << s << "\"\n";
                                   });
      }

    std::vector<Output::StatisticsFile::Column> columns = {
      {"time", "s", false},
      {"step", "-", true},
      {"dt", "s", false},
      {"kinetic_energy", "J", false},
      {"internal_energy", "J", false},
      {"stabilization_energy", "J", false},
      {"external_work", "J", false},
      {"damping_work", "J", false},
      {"energy_balance_error", "-", false},
      {"max_velocity", "m/s", false},
      {"max_displacement", "m", false}};
    for (unsigned int d = 0; d < dim; ++d)
      columns.push_back(
        {std::string("momentum_") + char('x' + d), "kg m/s", false});
    // Only with reduced FE integration (FE/Integration), like the others.
    if (model->reduced_integration())
      columns.push_back({"hourglass_energy", "J", false});
    // Only for a model that tracks its dissipation: a column of zeros for
    // the others would claim that they dissipate nothing.
    if (materials.library->tracks_dissipation())
      columns.push_back({"dissipated_energy", "J", false});
    if (model->cracking())
      columns.insert(columns.end(),
                     {{"n_cracks", "-", true},
                      {"n_released", "-", true},
                      {"released_kinetic_energy", "J", false}});
    const auto *contact = model->projectile_contact();
    if (contact)
      columns.insert(columns.end(),
                     {{"projectile_position", "m", false},
                      {"projectile_velocity", "m/s", false},
                      {"contact_force", "N", false},
                      {"contact_energy", "J", false},
                      {"friction_dissipation", "J", false},
                      {"n_contacts", "-", true}});
    // A resumed run has its impact record from the checkpoint (fracture
    // moves the target points, so their extent now is not the initial).
    if (contact && resumed_from < 0)
      {
        // Penetration and perforation are measured along the initial
        // direction of flight, from the target's extent along it.
        const auto  &projectile = contact->projectile();
        const double speed      = projectile.initial_velocity().norm();
        impact.direction =
          speed > 0 ? projectile.initial_velocity() / speed : projectile.axis();
        const auto &target = contact->target();
        impact.front       = std::numeric_limits<double>::max();
        impact.back        = -std::numeric_limits<double>::max();
        for (const auto &x : target.position)
          {
            impact.front = std::min(impact.front, x * impact.direction);
            impact.back  = std::max(impact.back, x * impact.direction);
          }
      }
    // A resumed run continues the tables where its checkpoint left them.
    const auto open_table =
      [&](const std::string                                 &name,
          const std::vector<Output::StatisticsFile::Column> &table_columns,
          const std::uintmax_t                               size) {
        const std::string file = directory + "/" + name;
        return resumed_from >= 0
                 ? std::make_unique<Output::StatisticsFile>(file,
                                                            table_columns,
                                                            size)
                 : std::make_unique<Output::StatisticsFile>(file,
                                                            table_columns);
      };
    if (root)
      statistics = open_table("statistics.csv", columns, statistics_size);

    if (probes->size() > 0 && root)
      {
        std::vector<Output::StatisticsFile::Column> probe_columns = {
          {"time", "s", false}};
        for (unsigned int p = 0; p < probes->size(); ++p)
          {
            const std::string prefix = "p" + std::to_string(p) + "_";
            for (const char *q : {"u", "v"})
              for (unsigned int d = 0; d < dim; ++d)
                probe_columns.push_back({prefix + q + char('x' + d),
                                         q[0] == 'u' ? "m" : "m/s",
                                         false});
            for (const char *s : {"sxx", "syy", "szz", "sxy", "syz", "sxz"})
              probe_columns.push_back({prefix + s, "Pa", false});
          }
        probe_file = open_table("probes.csv", probe_columns, probe_file_size);
      }
    if (resumed_from < 0)
      next_output = 0;
  }



  template <int dim>
  void
  Simulation<dim>::record_impact()
  {
    const auto *contact = model->projectile_contact();
    if (!contact)
      return;
    const auto  &projectile = contact->projectile();
    const double tip  = contact->tip(model->displacement) * impact.direction;
    const double base = tip - projectile.shape().length() *
                                (projectile.axis() * impact.direction);
    impact.max_penetration =
      std::max(impact.max_penetration, tip - impact.front);
    impact.perforated = base > impact.back && contact->n_active() == 0;
  }



  template <int dim>
  void
  Simulation<dim>::record_far_field()
  {
    dealii::Point<dim> where;
    const double       ratio = model->far_field_strength_ratio(where);
    if (std::isnan(ratio) || !(ratio > far_field.max_strength_ratio))
      return;
    // Once, when it first passes the threshold.
    if (ratio > 1 && !(far_field.max_strength_ratio > 1))
      warnings_out << "spall: warning: at t = " << integrator->clock().t
                   << " s the far field (FE) at " << point_string(where)
                   << " has reached " << ratio
                   << " times the damage threshold of the zone's material: "
                      "damage has left the particle zone, where the FE far "
                      "field can neither crack nor release; enlarge the "
                      "zone (Coupling) if that matters "
                      "(summary.json: far_field)\n";
    far_field.max_strength_ratio = ratio;
    far_field.where              = where;
    far_field.time               = integrator->clock().t;
  }



  template <int dim>
  void
  Simulation<dim>::postprocess(const bool last)
  {
    record_impact();
    const double t = integrator->clock().t;
    if (integrator->clock().step % output_parameters.statistics_every == 0 ||
        last)
      {
        write_statistics();
        record_far_field();
      }
    if (t >= next_output * (1 - 1e-12) || last)
      {
        write_output(t);
        if (output_parameters.output_interval > 0)
          while (next_output <= t * (1 + 1e-12))
            next_output += output_parameters.output_interval;
        else
          next_output = 2 * time_parameters.end_time;
      }
  }



  template <int dim>
  void
  Simulation<dim>::write_statistics()
  {
    // Statistics of time t; v holds the integer-step velocity only in the
    // momentum column's sense of v^{n+1/2} (the difference is O(dt)).
    const unsigned int n     = model->n_nodes();
    const auto        &m     = model->mass();
    const auto        &u     = model->displacement;
    const auto        &v     = model->velocity;
    const auto        &clock = integrator->clock();
    const auto        &e     = integrator->energies();
    // Largest nodal velocity and displacement parameters (they show modes
    // that the MLS interpolant smooths away, e.g. hourglass); the velocity
    // is the speed guard's, found when the level's energies were.
    const double vmax = integrator->speed_now();
    double       umax = 0;
    for (unsigned int i = 0; i < n; ++i)
      umax = std::max(umax, u[i].norm());
    umax                 = dealii::Utilities::MPI::max(umax, communicator);
    const auto  *contact = model->projectile_contact();
    const double contact_energy = contact ? contact->absorbed_energy() : 0.0;
    std::vector<double> row     = {clock.t,
                                   double(clock.step),
                                   clock.dt,
                                   e.kinetic,
                                   e.internal() - contact_energy,
                                   e.stabilization,
                                   e.external_work,
                                   e.damping_work,
                                   e.error,
                                   vmax,
                                   umax};
    for (unsigned int d = 0; d < dim; ++d)
      row.push_back(deterministic_sum(
        n, [&](const unsigned int i) { return m[i] * v[i][d]; }, communicator));
    if (model->reduced_integration())
      row.push_back(e.hourglass);
    if (materials.library->tracks_dissipation())
      row.push_back(model->dissipated_energy());
    if (const auto *fracture = model->cracking())
      row.insert(row.end(),
                 {double(fracture->cracks().size()),
                  double(fracture->n_released()),
                  model->released_kinetic_energy()});
    if (contact)
      {
        const unsigned int i = contact->node();
        row.insert(row.end(),
                   {contact->tip(u) * impact.direction,
                    v[i] * impact.direction,
                    contact->force_on_projectile() * -impact.direction,
                    contact_energy,
                    contact->friction_dissipation(),
                    double(contact->n_active())});
      }
    if (statistics)
      statistics->add_row(row);
    if (probe_file)
      {
        std::vector<double> values = {clock.t};
        const auto          p      = probes->values();
        values.insert(values.end(), p.begin(), p.end());
        probe_file->add_row(values);
      }
  }



  template <int dim>
  void
  Simulation<dim>::write_output(const double time)
  {
    // The crack table is small and the tests read it: always written.
    if (model->cracking() && root)
      model->write_crack_table(directory + "/cracks.csv");
    if (!output_parameters.write_particles && !output_parameters.write_fe_mesh)
      return;
    dealii::TimerOutput::Scope scope(timer, "output");
    for (const auto &file :
         model->write_output(directory,
                             n_outputs,
                             output_parameters.write_fe_mesh,
                             output_parameters.write_particles))
      pvd.add(time, file.first, file.second);
    if (root)
      pvd.write(directory + "/solution.pvd");
    ++n_outputs;
  }



  template <int dim>
  void
  Simulation<dim>::write_summary(const std::string &status,
                                 const std::string &message,
                                 const double       wall_time)
  {
    const auto        &clock = integrator->clock();
    const auto        &e     = integrator->energies();
    Output::JsonObject summary;
    summary.set("status", status);
    if (!message.empty())
      summary.set("message", message);
    summary.set("scene", scene.name());
    summary.set("dimension", dim);
    if (dim == 2)
      summary.set("two_dimensional_model",
                  to_string(model_parameters.idealization));
    summary.set("discretization", scene.discretization());
    summary.set("material_model", material_name);
    if (materials.library->size() > 1)
      {
        // Each material's model and its number of particles and FE cells.
        const Material::Library  &library = *materials.library;
        std::vector<unsigned int> count(library.size(), 0);
        if (model->efg())
          count = model->efg()->material_counts();
        if (model->fe())
          {
            const auto cells = model->fe()->material_counts();
            for (unsigned int k = 0; k < library.size(); ++k)
              count[k] += cells[k];
          }
        Output::JsonObject record;
        for (unsigned int k = 0; k < library.size(); ++k)
          {
            Output::JsonObject one;
            one.set("model", library.model_name(k));
            one.set("n_points", count[k]);
            record.set(library.label(k), one);
          }
        summary.set("materials", record);
      }
    summary.set("active_effects", effects.active());
    summary.set("n_particles", model->n_particles());
    summary.set("n_fe_cells",
                static_cast<unsigned long long>(model->n_fe_cells()));
    // Vector Q1: dim DoFs per FE vertex, over all ranks (DoF-steps per
    // second = n_fe_dofs n_steps / the step loop's time).
    summary.set("n_fe_dofs",
                static_cast<unsigned long long>(
                  model->fe() ? dim * model->fe()->n_global_nodes() : 0));
    summary.set("n_band_cells", model->n_band_cells());
    if (time_parameters.subcycling_levels > 0 && model->fe())
      {
        // The FE cells by the number of steps between their evaluations
        // (1, 2, 4, ...), and whether the loop cycled (until the last
        // cycle that fitted before the end).
        Output::JsonObject             record;
        const std::vector<std::size_t> count = model->cells_per_level();
        record.set("cells_per_level",
                   std::vector<double>(count.begin(), count.end()));
        record.set("top_level", model->top_level());
        summary.set("subcycling", record);
      }
    summary.set("n_constraints",
                static_cast<unsigned int>(dealii::Utilities::MPI::sum(
                  model->constraints().n_constraints(), communicator)));
    // Of them applied directly, outside the multiplier system.
    summary.set("n_direct_constraints",
                static_cast<unsigned int>(dealii::Utilities::MPI::sum(
                  model->constraints().n_direct_constraints(), communicator)));
    summary.set("n_coupling_constraints", model->n_coupling_constraints);
    summary.set("n_mpi_ranks", model->n_ranks());
    if (model->efg())
      {
        summary.set("neighbors_per_particle", model->efg()->mean_neighbors());
        summary.set("bytes_per_particle", model->efg()->bytes_per_particle());
      }
    // The FE far field's per-cell arrays (quadrature state, and the cell
    // data of reduced integration), without deal.II's own.
    if (model->fe())
      summary.set("bytes_per_fe_cell", model->fe()->bytes_per_cell());
    summary.set("volume", model->total_volume());
    if (probes->size() > 0)
      {
        std::vector<std::string> reads;
        for (unsigned int p = 0; p < probes->size(); ++p)
          reads.push_back(probes->reads(p));
        summary.set("probe_reads", reads);
      }
    summary.set("warnings", warnings);
    summary.set("n_steps", clock.step);
    summary.set("simulated_time", clock.t);
    summary.set("time_step", clock.dt);
    summary.set("stable_time_step", integrator->stable_time_step);
    // The guards' quantities: the fastest node of the run and the limit.
    summary.set("max_speed", integrator->max_speed());
    if (far_field.max_strength_ratio >= 0)
      {
        // Only in a coupled run whose zone material has a threshold.
        Output::JsonObject record;
        record.set("max_strength_ratio", far_field.max_strength_ratio);
        record.set("position",
                   std::vector<double>(far_field.where.begin_raw(),
                                       far_field.where.end_raw()));
        record.set("time", far_field.time);
        summary.set("far_field", record);
      }
    summary.set("speed_limit", integrator->speed_limit());
    summary.set("kinetic_energy", e.kinetic);
    const auto  *contact        = model->projectile_contact();
    const double contact_energy = contact ? contact->absorbed_energy() : 0.0;
    summary.set("internal_energy", e.internal() - contact_energy);
    summary.set("stabilization_energy", e.stabilization);
    if (model->reduced_integration())
      summary.set("hourglass_energy", e.hourglass);
    summary.set("external_work", e.external_work);
    summary.set("damping_work", e.damping_work);
    if (materials.library->tracks_dissipation())
      summary.set("dissipated_energy", model->dissipated_energy());
    {
      // The volume of fully damaged material the damage amounts to.
      const auto slot = materials.library->slots("damage");
      if (std::any_of(slot.begin(), slot.end(), [](const int k) {
            return k >= 0;
          }))
        summary.set("damaged_volume", model->integrate_state("damage"));
    }
    if (const auto *fracture = model->cracking())
      {
        Output::JsonObject cracks;
        cracks.set("n_cracks", fracture->cracks().size());
        cracks.set("n_released", fracture->n_released());
        cracks.set("released_kinetic_energy", model->released_kinetic_energy());
        // Rows that fracture changed are solved by conjugate gradients
        // until a refactorisation pays (VelocityConstraints::refresh()).
        const auto solver = model->constraints().solver_statistics();
        cracks.set("constraint_factorizations", solver.n_factorizations);
        cracks.set("constraint_pcg_solves", solver.n_pcg_solves);
        cracks.set("constraint_pcg_iterations", solver.n_pcg_iterations);
        summary.set("fracture", cracks);
      }
    if (model->efg() && model->efg()->rebasing())
      {
        // Large deformation: how often the shape functions were re-based.
        Output::JsonObject rebasing;
        rebasing.set("n_rebasings", model->efg()->n_rebasings());
        rebasing.set("n_rebased_rows", model->efg()->n_rebased_rows());
        summary.set("rebasing", rebasing);
      }
    if (contact)
      {
        const auto        &p = contact->projectile();
        const unsigned int i = contact->node();
        Output::JsonObject projectile;
        projectile.set("mass", p.mass());
        projectile.set("striking_velocity", p.initial_velocity().norm());
        // Along the initial direction of flight: negative for a rebound.
        projectile.set("residual_velocity",
                       model->velocity[i] * impact.direction);
        projectile.set("perforated", impact.perforated);
        projectile.set("max_penetration", impact.max_penetration);
        projectile.set("contact_energy", contact_energy);
        projectile.set("friction_dissipation", contact->friction_dissipation());
        summary.set("projectile", projectile);
      }
    if (checkpoints)
      {
        // Not a result: an interrupted and resumed run differs from an
        // uninterrupted one here only (and in the timings).
        Output::JsonObject record;
        record.set("written", checkpoints->n_written());
        record.set("resumed_from_step", resumed_from);
        summary.set("checkpoint", record);
      }
    summary.set("energy_balance_error", e.error);
    summary.set("max_energy_balance_error", e.max_error);
    summary.set("n_threads",
                static_cast<unsigned int>(tbb::global_control::active_value(
                  tbb::global_control::max_allowed_parallelism)));
    summary.set("wall_time", wall_time);
    summary.set("loop_wall_time", loop_time);
    summary.set("peak_memory_bytes",
                dealii::Utilities::MPI::sum(Memory::peak_resident_set_bytes(),
                                            communicator));
    summary.set("peak_memory_scope", peak_memory_of_run ? "run" : "process");
    Output::JsonObject timers;
    for (const auto &entry :
         timer.get_summary_data(dealii::TimerOutput::total_wall_time))
      timers.set(entry.first, entry.second);
    summary.set("timers", timers);
    Output::JsonObject cpu_timers;
    for (const auto &entry :
         timer.get_summary_data(dealii::TimerOutput::total_cpu_time))
      cpu_timers.set(entry.first, entry.second);
    summary.set("cpu_timers", cpu_timers);
    if (root)
      summary.write(directory + "/summary.json");
  }



#define INSTANTIATE(dim)                                            \
  template void Simulation<dim>::start_output();                    \
  template void Simulation<dim>::postprocess(const bool);           \
  template void Simulation<dim>::record_impact();                   \
  template void Simulation<dim>::write_statistics();                \
  template void Simulation<dim>::write_output(const double);        \
  template void Simulation<dim>::write_summary(const std::string &, \
                                               const std::string &, \
                                               const double);
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
