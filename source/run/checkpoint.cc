// Simulation<dim>: checkpoints and the resumption of a run from one.
#include <deal.II/base/mpi.h>

#include <spall/base/input_error.h>
#include <spall/checkpoint/archive.h>
#include <spall/run/simulation.h>

#include <tbb/global_control.h>

#include <iomanip>
#include <sstream>

namespace Spall
{
  namespace
  {
    /** The entries that make a run what it is: all but the checkpoints'
     * own, which a resumed run may change. */
    std::vector<std::string>
    run_entries(const Scene &scene)
    {
      std::vector<std::string> kept;
      for (const std::string &e : scene.entries())
        if (e.rfind("Checkpoint/", 0) != 0)
          kept.push_back(e);
      return kept;
    }



    /** @p lines joined by line breaks. */
    std::string
    joined(const std::vector<std::string> &lines)
    {
      std::string s;
      for (const std::string &l : lines)
        s += l + "\n";
      return s;
    }



    /** The first line in which @p saved and @p now differ, as a sentence. */
    std::string
    first_difference(const std::string &saved, const std::string &now)
    {
      std::istringstream a(saved), b(now);
      std::string        x, y;
      while (true)
        {
          const bool more_a = bool(std::getline(a, x));
          const bool more_b = bool(std::getline(b, y));
          if (!more_a && !more_b)
            return "the entries differ";
          if (x != y || more_a != more_b)
            return "the checkpoint has '" + (more_a ? x : "(nothing)") +
                   "', this run '" + (more_b ? y : "(nothing)") + "'";
        }
    }
  } // namespace



  template <int dim>
  void
  Simulation<dim>::checkpoint(Checkpoint::Archive &archive)
  {
    archive.section("run");
    int          dimension = dim;
    unsigned int ranks     = model->n_ranks();
    archive.expect(dimension, "it is of another dimension");
    archive.expect(ranks, "it was written by another number of MPI ranks");
    // The FE far field's sums (lumped masses, cell batches) follow the
    // thread count; the particles' do not (EFG/Force blocks).
    unsigned int threads =
      model->fe() ? static_cast<unsigned int>(tbb::global_control::active_value(
                      tbb::global_control::max_allowed_parallelism))
                  : 0;
    unsigned int saved_threads = threads;
    archive.item(saved_threads);
    if (archive.loading() && saved_threads != threads)
      throw Checkpoint::Error(
        "the checkpoint in " + checkpoints->folder() + " was written with " +
        std::to_string(saved_threads) + " threads, this run has " +
        std::to_string(threads) + ": resume with --threads " +
        std::to_string(saved_threads) +
        " (the FE far field's sums follow the thread count)");
    const std::string now   = joined(run_entries(scene));
    std::string       saved = now;
    archive.item(saved);
    if (archive.loading() && saved != now)
      throw Checkpoint::Error("the checkpoint in " + checkpoints->folder() +
                              " was written by another scene or other "
                              "overrides: " +
                              first_difference(saved, now));

    // The output written up to the checkpoint; a resumed run cuts off
    // what followed and goes on from there.
    statistics_size = statistics ? statistics->size() : statistics_size;
    probe_file_size = probe_file ? probe_file->size() : probe_file_size;
    archive(statistics_size,
            probe_file_size,
            n_outputs,
            next_output,
            impact,
            far_field);
    pvd.checkpoint(archive);

    integrator->checkpoint(archive);
    model->checkpoint(archive);
  }



  template <int dim>
  bool
  Simulation<dim>::load_checkpoint()
  {
    const long long step = checkpoints->last_step();
    if (step < 0)
      {
        out << "  --resume: no checkpoint in " << checkpoints->folder()
            << ", the run starts from the beginning\n";
        return false;
      }
    try
      {
        checkpoints->read([&](Checkpoint::Archive &archive) {
          checkpoint(archive);
          archive.finish();
        });
      }
    catch (const Checkpoint::Error &e)
      {
        throw InputError("", std::string("--resume: ") + e.what());
      }
    resumed_from = step;
    std::ostringstream line;
    line << std::setprecision(6) << "  resumed from the checkpoint of step "
         << step << " (t = " << integrator->clock().t << " s) in "
         << checkpoints->folder();
    out << line.str() << "\n";
    return true;
  }



  template <int dim>
  bool
  Simulation<dim>::checkpoint_due()
  {
    if (!checkpoints || !checkpoint_parameters.enabled())
      return false;
    const Time::Clock &clock = integrator->clock();
    // The next level is the last: nothing would be left to resume.
    if (clock.at_end())
      return false;
    if (checkpoint_parameters.step_interval > 0 &&
        clock.step % checkpoint_parameters.step_interval == 0)
      return true;
    // The wall clock every 64 steps, rank 0's decision for all.
    constexpr unsigned int every = 64;
    if (checkpoint_parameters.wall_time_interval > 0 && clock.step % every == 0)
      {
        const int due = root && elapsed() - last_checkpoint_time >=
                                  checkpoint_parameters.wall_time_interval;
        return dealii::Utilities::MPI::max(due, communicator) != 0;
      }
    return false;
  }



  template <int dim>
  void
  Simulation<dim>::write_checkpoint()
  {
    dealii::TimerOutput::Scope scope(timer, "checkpoint");
    const unsigned int         step = integrator->clock().step;
    try
      {
        checkpoints->write(step, [&](Checkpoint::Archive &archive) {
          checkpoint(archive);
        });
      }
    catch (const Checkpoint::Error &e)
      {
        warnings_out << "spall: warning: the checkpoint of step " << step
                     << " was not written (" << e.what()
                     << "); the last complete one stays\n";
      }
    last_checkpoint_time = elapsed();
  }



#define INSTANTIATE(dim)                                            \
  template void Simulation<dim>::checkpoint(Checkpoint::Archive &); \
  template bool Simulation<dim>::load_checkpoint();                 \
  template bool Simulation<dim>::checkpoint_due();                  \
  template void Simulation<dim>::write_checkpoint();
  SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
} // namespace Spall
