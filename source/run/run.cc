#include <deal.II/base/mpi.h>

#include <spall/base/input_error.h>
#include <spall/base/memory.h>
#include <spall/run/run.h>
#include <spall/run/simulation.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace Spall
{
  template <int dim>
  Simulation<dim>::Simulation(const Scene   &scene,
                              std::ostream  &out,
                              const MPI_Comm communicator,
                              std::ostream  &warnings)
    : scene(scene)
    , out(out)
    , warnings_out(warnings)
    , communicator(communicator)
    , root(dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
    // CPU times too: on a shared machine the wall time of a phase includes
    // the time other processes held the cores, and a benchmark that
    // compares two runs needs what the run itself spent.
    , timer(out,
            dealii::TimerOutput::never,
            dealii::TimerOutput::cpu_and_wall_times)
    , start_time(std::chrono::steady_clock::now())
    , peak_memory_of_run(Memory::reset_peak_resident_set())
  {}



  template <int dim>
  void
  Simulation<dim>::parse_parameters()
  {
    dealii::ParameterHandler &prm = scene.prm;
    effects.parse_parameters(prm);
    time_parameters.parse_parameters(prm);
    if (effects.contact && time_parameters.mass_damping > 0)
      throw InputError("Time/Mass damping",
                       "mass damping would also damp the projectile's "
                       "flight; set it to 0 in a scene with "
                       "Effects/Contact = true");
    output_parameters.parse_parameters(prm, dim);
    checkpoint_parameters.parse_parameters(prm);
    const std::string scene_directory =
      scene.name() == "<default scene>"
        ? std::string()
        : std::filesystem::path(scene.name()).parent_path().string();
    model_parameters.parse_parameters(
      prm, dim, scene.discretization(), scene_directory, effects);
    model_parameters.subcycling_levels = time_parameters.subcycling_levels;
    prm.enter_subsection("Material");
    material_name = prm.get("Model name");
    prm.leave_subsection();
    try
      {
        materials = Material::create_materials(prm, effects);
      }
    catch (const InputError &)
      {
        throw;
      }
    catch (const std::exception &e)
      {
        throw InputError("Material/Model name", e.what());
      }
    if (effects.gravity)
      for (unsigned int d = 0; d < dim; ++d)
        gravity[d] = effects.gravity_acceleration[d];

    // Random fields: the material keeps each as a state variable (before
    // any state is allocated); create_model() fills them.
    stochastic.parse_parameters(prm);
    field_state.clear();
    field_material.clear();
    const Material::Library &library = *materials.library;
    if (stochastic.field_sample >= 0)
      for (std::size_t j = 0; j < stochastic.fields.size(); ++j)
        {
          const std::string &entry = stochastic.fields[j].entry;
          const std::string  which =
            "field " + std::to_string(j + 1) + " '" + entry + "': ";
          unsigned int k = 0;
          std::string  relative;
          if (!library.find_entry(entry, k, relative))
            {
              std::string in_use;
              for (unsigned int m = 0; m < library.size(); ++m)
                in_use += (m == 0 ? "" : ", ") + library.model_path(m) + "/...";
              throw InputError("Stochastic/Random fields",
                               which +
                                 "not an entry of a material model in "
                                 "use (" +
                                 in_use + ")");
            }
          try
            {
              field_state.push_back(
                materials.models[k]->vary_per_point(relative));
              field_material.push_back(k);
            }
          catch (const InputError &e)
            {
              throw InputError("Stochastic/Random fields", which + e.what());
            }
        }
  }



  template <int dim>
  void
  Simulation<dim>::create_model()
  {
    {
      dealii::TimerOutput::Scope scope(timer, "discretization");
      model = std::make_unique<Model<dim>>(model_parameters,
                                           *materials.library,
                                           communicator);
      model->setup();
    }
    std::vector<dealii::Point<dim>> points;
    for (const auto &x : output_parameters.probe_points)
      {
        dealii::Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = x[d];
        points.push_back(p);
      }
    for (std::size_t j = 0; j < field_state.size(); ++j)
      {
        dealii::TimerOutput::Scope         scope(timer, "random fields");
        const auto                        &f = stochastic.fields[j];
        const Stochastic::RandomField<dim> field(f.distribution,
                                                 f.length,
                                                 stochastic.correlation,
                                                 stochastic.seed,
                                                 stochastic.field_sample,
                                                 j);
        model->set_state_variable(field_material[j],
                                  field_state[j],
                                  [&](const dealii::Point<dim> &x) {
                                    return field.value(x);
                                  });
        std::ostringstream line;
        line << std::setprecision(4) << "  random field " << f.entry << ": "
             << f.distribution.description() << ", correlation length "
             << f.length << " m ("
             << (stochastic.correlation == Stochastic::Correlation::exponential
                   ? "exponential"
                   : "gaussian")
             << "), realisation of sample " << stochastic.field_sample;
        out << line.str() << "\n";
      }
    probes = std::make_unique<Probes<dim>>(*model, points);
    model->release_setup_data();
    out << "  " << model->description() << "\n";
    warn(model->plausibility_warnings());
  }



  template <int dim>
  void
  Simulation<dim>::warn(const Warnings &found)
  {
    for (const InputError &w : found)
      {
        if (output_parameters.strict)
          throw InputError(w.entry(),
                           std::string(w.what()) +
                             " (an error because Output/Strict = true)");
        warnings_out << "spall: warning: " << scene.location(w.entry()) << ": "
                     << w.entry() << ": " << w.what() << "\n";
        warnings.push_back(w.entry() + ": " + w.what());
      }
  }



  template <int dim>
  double
  Simulation<dim>::elapsed() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start_time)
      .count();
  }



  template <int dim>
  void
  Simulation<dim>::report_time_step()
  {
    // Fewer steps than this to the end time or per load duration resolve
    // nothing: a unit slip or a load far shorter than the step.
    constexpr unsigned int minimum_steps = 10;
    const double           dt            = integrator->clock().dt;
    const double wave_speed = materials.library->reference_wave_speed();
    out << "  P-wave speed " << wave_speed << " m/s; time step " << dt
        << " s (stable " << integrator->stable_time_step << " s), "
        << time_parameters.n_steps(dt) << " steps to "
        << time_parameters.end_time << " s\n";
    const auto &level_steps = integrator->subcycling_stable_steps;
    if (!level_steps.empty())
      {
        out << "  subcycling: stable step of the FE nodes of level";
        for (unsigned int l = 0; l < level_steps.size(); ++l)
          out << (l == 0 ? " " : ", ") << l + 1 << ": " << level_steps[l]
              << " s (" << level_steps[l] / dt << " dt)";
        out << "\n";
      }
    Constraints::LoadDuration load =
      model->boundary_conditions().load_duration(time_parameters.end_time, dt);
    // A prescribed velocity is sampled at each rank's own boundary points:
    // every rank must see the same load, or a strict run would stop on
    // some ranks only.
    load.acts = dealii::Utilities::MPI::max(int(load.acts), communicator) != 0;
    load.duration = dealii::Utilities::MPI::max(load.duration, communicator);
    load.pulse =
      dealii::Utilities::MPI::max(int(load.pulse), communicator) != 0;
    std::ostringstream line;
    line << std::setprecision(3) << "  load: " << load.description();
    if (load.duration > 0)
      line << ", " << load.duration / dt << " steps per load duration";
    out << line.str() << "\n";
    Warnings found =
      time_parameters.plausibility_warnings(dt, wave_speed, minimum_steps);
    // The particles' stable step is a fraction of the order of one of
    // their spacing over the wave speed; far below it, some MLS support is
    // nearly singular (a distorted or strongly graded mesh at a small
    // dilation), which the moment matrix check lets pass but which makes
    // the run that many times dearer.
    if (const auto *particles = model->efg();
        particles != nullptr && particles->n_particles() > 0)
      {
        const auto  &spacing = particles->particles().spacing;
        const double h_min = *std::min_element(spacing.begin(), spacing.end());
        const double expected      = h_min / wave_speed;
        constexpr double far_below = 0.05;
        if (integrator->stable_time_step < far_below * expected)
          {
            std::ostringstream message;
            message << std::setprecision(3) << "the stable time step "
                    << integrator->stable_time_step << " s is "
                    << expected / integrator->stable_time_step
                    << " times below the particles' smallest spacing over the "
                       "P-wave speed ("
                    << expected
                    << " s): some particle's MLS support is nearly singular "
                       "(a distorted or strongly graded mesh), and the run "
                       "takes that many more steps; a larger EFG/Dilation "
                       "(e.g. 2) restores it";
            found.push_back(InputError("EFG/Dilation", message.str()));
          }
      }
    const Warnings of_load = load.plausibility_warnings(dt, minimum_steps);
    found.insert(found.end(), of_load.begin(), of_load.end());
    warn(found);
  }



  template <int dim>
  void
  Simulation<dim>::check_contact_damping()
  {
    if (!model_parameters.contact)
      return;
    const auto  &projectile = model_parameters.projectile;
    const double ratio = integrator->clock().dt / integrator->stable_time_step;
    const double bound = projectile.stable_damping(ratio);
    if (!(projectile.contact_damping > bound))
      return;
    std::ostringstream message;
    message << std::setprecision(3) << projectile.contact_damping
            << " (a fraction of critical) may make the contact unstable at "
            << ratio << " of the stable step with Projectile/Penalty factor = "
            << projectile.penalty_factor
            << ": a node that carries a whole contact point (an FE vertex) "
               "is stable only for (omega_max dt)^2 + factor + 4 zeta "
               "sqrt(factor) < 4, i.e. a damping of at most "
            << bound << " at this step";
    const double safe = projectile.stable_step_ratio();
    if (safe > 0)
      message << ", or this damping at a step of at most " << safe
              << " of the stable one (Time/Safety factor)";
    message << ". Particles share a point's mass with their neighbours and "
               "often stay stable beyond it; the guards stop a run that is "
               "not";
    warn({InputError("Projectile/Contact damping", message.str())});
  }



  template <int dim>
  void
  Simulation<dim>::setup()
  {
    parse_parameters();
    const Idealization idealization = model_parameters.idealization;
    out << "Spall: " << scene.name() << "\n"
        << "  model: " << dim << "D"
        << (dim == 2 ? " " + to_string(idealization) : std::string())
        << ", discretization " << scene.discretization() << ", material "
        << materials.library->description() << "\n"
        << "  " << effects.banner() << "\n";
    // Before the model is built: a strict run stops at once.
    warn(materials.library->plausibility_warnings());
    create_model();

    integrator = std::make_unique<Time::CentralDifference<dim>>(
      *model, time_parameters, effects.gravity ? &gravity : nullptr, timer);
    integrator->choose_time_step();
    report_time_step();
    check_contact_damping();
  }



  template <int dim>
  RunResult
  Simulation<dim>::run(const bool resume)
  {
    directory = output_parameters.directory;
    if (checkpoint_parameters.enabled() || resume)
      checkpoints =
        std::make_unique<Checkpoint::Store>(directory, communicator);
    const bool resumed = resume && load_checkpoint();
    start_output();
    const auto loop_start = std::chrono::steady_clock::now();
    last_checkpoint_time  = elapsed();
    if (!resumed)
      integrator->start();
    std::unique_ptr<Output::Progress> progress;
    if (!output_parameters.test_mode)
      progress =
        std::make_unique<Output::Progress>(time_parameters.end_time, out);
    if (progress && model->projectile_contact())
      progress->set_note([this]() {
        const auto        *contact = model->projectile_contact();
        std::ostringstream s;
        s << std::setprecision(4) << "projectile "
          << model->velocity[contact->node()] * impact.direction << " m/s";
        return s.str();
      });

    // One pass per time level t^n (doc/design.md §6): the trial velocity to
    // t^{n+1/2} and its constraint correction (a reaction force at t^n);
    // then the energies of t^n are complete and checked, and written;
    // then the displacement to t^{n+1} and the forces there.
    Time::CentralDifference<dim> &loop          = *integrator;
    const Time::Clock            &clock         = loop.clock();
    std::string                   status        = "completed", message;
    bool                          forces_failed = false;
    while (true)
      {
        loop.begin_level();
        loop.update_velocity();
        loop.apply_constraints();
        loop.complete_energies();
        message = loop.guard();
        if (!message.empty())
          status = "failed";
        else if (loop.at_end() && clock.step >= clock.max_steps &&
                 clock.before_end_time())
          {
            status  = "step limit";
            message = "stopped after Time/Maximum number of steps = " +
                      std::to_string(clock.max_steps) + " steps";
          }
        bool exited = false;
        if (model_parameters.contact &&
            model_parameters.projectile.end_at_exit && status != "failed")
          {
            record_impact();
            exited = impact.perforated;
            if (exited)
              {
                std::ostringstream t;
                t << std::setprecision(4) << clock.t;
                message = "the projectile left the target at t = " + t.str() +
                          " s (Projectile/End at exit)";
              }
          }
        const bool stop = loop.at_end() || status == "failed" || exited;
        if (!loop.level_is_finite())
          {
            // Nothing of a non-finite level is written: the outputs stay
            // those of the levels before, and the summary reports the last
            // finite one (the message names the level that failed).
            loop.rewind_to_last_finite_level();
            break;
          }
        postprocess(stop);
        if (stop)
          break;

        loop.advance();
        try
          {
            loop.compute_forces();
          }
        catch (const std::runtime_error &e)
          {
            std::ostringstream t;
            t << std::setprecision(4) << clock.t;
            status  = "failed";
            message = "at time " + t.str() + " s (step " +
                      std::to_string(clock.step) + "): " + e.what();
            forces_failed = true;
            break;
          }
        loop.complete_step();
        if (progress)
          progress->update(clock.t, clock.step, loop.last_step());
        if (checkpoint_due())
          write_checkpoint();
      }
    if (progress)
      progress->finish();
    if (forces_failed)
      {
        // The forces could not be computed: keep the state that caused it
        // for inspection.
        write_statistics();
        write_output(clock.t);
      }

    loop_time = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                              loop_start)
                  .count();
    const double wall_time = elapsed();
    write_summary(status, message, wall_time);
    if (!output_parameters.test_mode)
      timer.print_summary();
    out << "  " << status << ": " << clock.step << " steps to t = " << clock.t
        << " s, energy balance error " << loop.energies().error << "\n"
        << "  output in " << std::filesystem::absolute(directory).string()
        << "\n";
    if (!output_parameters.test_mode)
      {
        char line[160];
        std::snprintf(line,
                      sizeof(line),
                      "Total wall time %.3f s (the whole run, as "
                      "summary.json's wall_time), of which the step loop "
                      "%.3f s\n",
                      wall_time,
                      loop_time);
        out << line;
      }
    return {status, message, directory};
  }



  RunResult
  run_scene(const Scene   &scene,
            const RunMode  mode,
            std::ostream  &out,
            const MPI_Comm communicator,
            std::ostream  &warnings)
  {
    auto go = [&](auto run) -> RunResult {
      run->setup();
      if (mode == RunMode::validate)
        return {"validated", "", ""};
      return run->run(mode == RunMode::resume);
    };
    // Only rank 0 talks.
    std::ostream silent(nullptr);
    const bool   root =
      dealii::Utilities::MPI::this_mpi_process(communicator) == 0;
    std::ostream &talk = root ? out : silent;
    std::ostream &warn = root ? warnings : silent;
    if (scene.dimension() == 2)
      return go(
        std::make_unique<Simulation<2>>(scene, talk, communicator, warn));
    return go(std::make_unique<Simulation<3>>(scene, talk, communicator, warn));
  }



#define INSTANTIATE(dim) template class Simulation<dim>;
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
