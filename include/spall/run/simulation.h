#ifndef spall_run_simulation_h
#define spall_run_simulation_h

#include <deal.II/base/timer.h>

#include <spall/base/effects.h>
#include <spall/checkpoint/parameters.h>
#include <spall/checkpoint/store.h>
#include <spall/material/library.h>
#include <spall/model/model.h>
#include <spall/model/probes.h>
#include <spall/output/output_parameters.h>
#include <spall/output/progress.h>
#include <spall/output/statistics_file.h>
#include <spall/output/vtu_writer.h>
#include <spall/run/run.h>
#include <spall/scene/scene.h>
#include <spall/stochastic/parameters.h>
#include <spall/time/central_difference.h>
#include <spall/time/time_parameters.h>

#include <chrono>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace Spall
{
  /**
   * One run of a scene of dimension dim: the scene's parameters, the model
   * they describe, its explicit loop and the outputs (the data path
   * scene -> model -> loop -> outputs of doc/architecture.md).
   *
   * Implemented in source/run/run.cc (set-up and the loop) and
   * source/run/postprocess.cc (statistics, probes, VTU, summary).
   */
  template <int dim>
  class Simulation
  {
  public:
    /**
     * A run of @p scene on the ranks of @p communicator, talking on @p out
     * and warning on @p warnings (give every rank but the first silent
     * streams).
     */
    Simulation(const Scene   &scene,
               std::ostream  &out,
               const MPI_Comm communicator,
               std::ostream  &warnings);

    /**
     * Parse the scene, build the model and choose the time step; throws
     * InputError (before anything is written).
     */
    void setup();

    /**
     * The time loop, writing output; with @p resume from the last
     * checkpoint in the output directory, if there is one (from the start
     * otherwise).
     */
    RunResult run(const bool resume = false);

  private:
    // Set-up, in run.cc.
    /** Every subsystem's entries, in the order the scene lists them. */
    void parse_parameters();
    /** The model and its probes, with the start-up lines. */
    void create_model();
    /**
     * The start-up lines of the time step: the P-wave speed, the stable
     * and the chosen step, the steps to the end time and per load
     * duration; and their plausibility warnings.
     */
    void report_time_step();
    /**
     * Print @p found ("spall: warning: FILE:LINE: Entry: ...") and keep
     * them for summary.json; with Output/Strict = true throw the first as
     * an InputError instead.
     */
    void warn(const Warnings &found);
    /** Seconds since the run was constructed (the set-up's start). */
    double elapsed() const;

    // Outputs, in postprocess.cc.
    /** The output directory, the input copy, statistics and probe files. */
    void start_output();
    /** The statistics row and, at the output interval, the VTU files. */
    void postprocess(const bool last);
    /** One row of statistics.csv (and of probes.csv). */
    void write_statistics();
    /** The VTU files of time @p t and the .pvd record. */
    void write_output(const double t);
    /** summary.json, with @p wall_time (units: s) as the run's. */
    /** A warning when Projectile/Contact damping exceeds what the step
     * keeps stable (ProjectileParameters::stable_damping()). */
    void check_contact_damping();
    void write_summary(const std::string &status,
                       const std::string &message,
                       const double       wall_time);
    /** The projectile's penetration and perforation at this level. */
    void record_impact();

    // Checkpoints, in checkpoint.cc.
    /**
     * Load the last checkpoint of the output directory into the model,
     * the loop and the output records; false if there is none. Throws
     * InputError if it is of another scene or cannot be read.
     */
    bool load_checkpoint();
    /** Whether the level just completed is due for a checkpoint. */
    bool checkpoint_due();
    /** Write the checkpoint of the level just completed (a failure is a
     * warning: the run goes on, the last good checkpoint stays). */
    void write_checkpoint();
    /** The run's state into or from @p archive (all subsystems). */
    void checkpoint(Checkpoint::Archive &archive);

    const Scene  &scene;
    std::ostream &out;
    std::ostream &warnings_out;
    /** The plausibility warnings printed, as "Entry: message". */
    std::vector<std::string> warnings;
    /** The ranks this run is spread over. */
    const MPI_Comm communicator;

    Effects                effects;
    Time::Parameters       time_parameters;
    Output::Parameters     output_parameters;
    Checkpoint::Parameters checkpoint_parameters;
    /** Subsection Stochastic: the random fields a run applies. */
    Stochastic::Parameters stochastic;
    /** The state variable of each field applied (Field sample >= 0). */
    std::vector<unsigned int> field_state;
    ModelParameters           model_parameters;
    /** The body's material and those of its regions (Material/Regions). */
    Material::MaterialSet materials;
    /** The body's model (Material/Model name). */
    std::string material_name;
    /** The material of each random field applied. */
    std::vector<unsigned int>                     field_material;
    std::unique_ptr<Model<dim>>                   model;
    std::unique_ptr<Probes<dim>>                  probes;
    dealii::Tensor<1, dim>                        gravity;
    std::unique_ptr<Time::CentralDifference<dim>> integrator;
    /** Rank 0 of the communicator writes the files that are not per rank. */
    const bool root;

    dealii::TimerOutput                   timer;
    std::chrono::steady_clock::time_point start_time;
    /**
     * Whether the peak memory is this run's (the high-water mark was reset
     * when it started) or the process's so far.
     */
    bool peak_memory_of_run = false;
    /** Wall time of the time loop, from the first step to the last
     * output (set-up excluded). Units: s. */
    double loop_time = 0;

    // Output state.
    std::string                             directory;
    Output::PVDRecord                       pvd;
    unsigned int                            n_outputs   = 0;
    double                                  next_output = 0;
    std::unique_ptr<Output::StatisticsFile> statistics, probe_file;

    /** The checkpoints of the run (if they are on, or it resumes). */
    std::unique_ptr<Checkpoint::Store> checkpoints;
    /** The step of the checkpoint the run resumed from (-1: none). */
    long long resumed_from = -1;
    /** Loop wall time of the last checkpoint (or the loop's start). */
    double last_checkpoint_time = 0;
    /** Sizes of statistics.csv and probes.csv at the checkpoint loaded,
     * which the resumed run continues (0: a fresh run). */
    std::uintmax_t statistics_size = 0, probe_file_size = 0;

    /** What the projectile did (with a projectile only). */
    struct ImpactRecord
    {
      /** The initial direction of flight. */
      dealii::Tensor<1, dim> direction;
      /** Extent of the target along it: front and back face. Units: m. */
      double front = 0, back = 0;
      /** Deepest nose position below the front face so far. Units: m. */
      double max_penetration = 0;
      /** Whether the projectile's base has passed the back face. */
      bool perforated = false;
    } impact;

    /**
     * In a coupled run whose zone material has a damage threshold: the far
     * field's largest strength ratio at the statistics rows so far
     * (Model::far_field_strength_ratio()), where and when.
     */
    struct FarFieldRecord
    {
      double             max_strength_ratio = -1;
      dealii::Point<dim> where;
      double             time = 0;
    } far_field;

    /** Update far_field at the current level (collective). */
    void record_far_field();
  };
} // namespace Spall

#endif
