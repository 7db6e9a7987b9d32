#ifndef spall_output_progress_h
#define spall_output_progress_h

/**
 * @file
 * The progress report of a run on the screen.
 */

#include <chrono>
#include <functional>
#include <iostream>
#include <string>

namespace Spall
{
  namespace Output
  {
    /**
     * Reports the progress of the time loop.
     *
     * On a terminal one line is rewritten in place (with '\\r') at most every
     * 0.25 s of wall time:
     * `t = 1.234e-04 s (45.1 %)  step 1234  dt = 1.10e-08 s  elapsed 0:00:12
     * ETA 0:00:15`. Otherwise (a log file, a batch job) the same line is
     * printed as a line of its own, at the first update and then whenever the
     * simulated time passes the next multiple of 10 % of the end time or 30 s
     * of wall time have passed since the last line, whichever comes first.
     *
     * The ETA assumes that the rest of the run proceeds at the average rate,
     * in simulated time per wall time, since the first update.
     *
     * update() is called every time step and is cheap when it prints nothing:
     * it reads the clock only every few calls, with a stride that adapts so
     * that the clock is read about once per millisecond of wall time.
     *
     * Under MPI, construct it on one rank only.
     */
    class Progress
    {
    public:
      /**
       * @p end_time: the simulated time at which the run ends, > 0. Units: s.
       * @p out: where to print. @p force_tty: 1 to write as to a terminal,
       * 0 as to a file, -1 to detect: a terminal if @p out is std::cout
       * (std::cerr or std::clog) and isatty() says that standard output
       * (standard error) is one; any other stream is taken as a file.
       *
       * The wall time counts from construction.
       *
       * @throws std::invalid_argument unless @p end_time > 0.
       */
      Progress(const double  end_time,
               std::ostream &out       = std::cout,
               const int     force_tty = -1);

      /** On a terminal, end an unfinished progress line. */
      ~Progress();

      Progress(const Progress &)            = delete;
      Progress &operator=(const Progress &) = delete;

      /**
       * Report that the step with number @p step brought the simulated time
       * to @p time with the time step @p dt. Units of @p time and @p dt: s.
       */
      void update(const double time, const unsigned long step, const double dt);

      /**
       * Print the final state (on a terminal: rewrite the line, then end it),
       * then the wall time since construction ("Step loop wall time
       * 0:00:01 (0.4 s)": the run constructs it when its loop starts).
       * Later calls do nothing.
       */
      void finish();

      /** Whether the output is written as to a terminal. */
      bool is_tty() const;

      /**
       * Append the text that @p note returns to each progress line (e.g.
       * the projectile's velocity). Called only when a line is printed.
       */
      void
      set_note(std::function<std::string()> note)
      {
        this->note = std::move(note);
      }

    private:
      using Clock = std::chrono::steady_clock;

      /** The progress line for the last update, without '\\r' or newline. */
      std::string status_line(const Clock::time_point now) const;

      /** Print the progress line, as a terminal or a file needs it. */
      void print(const Clock::time_point now);

      /**
       * Count down to the next reading of the clock; return true, with the
       * time in @p now, when it is due, and adapt the stride.
       */
      bool clock_due(Clock::time_point &now);

      const double                 end_time;
      std::function<std::string()> note;
      std::ostream                &out;
      const bool                   tty;
      const Clock::time_point      start_wall_time;

      /** Whether update() has been called. */
      bool started = false;
      /** Whether finish() has been called. */
      bool finished = false;
      /** Whether the last update has been printed. */
      bool last_update_printed = false;

      /** Simulated and wall time at the first update, for the ETA. */
      double            first_time = 0;
      Clock::time_point first_wall_time;

      /** The last update. */
      double        time = 0;
      unsigned long step = 0;
      double        dt   = 0;

      /** Wall time of the last line printed, and of the last clock reading. */
      Clock::time_point last_print_wall_time;
      Clock::time_point last_clock_reading;

      /** Calls of update() between clock readings, and until the next one. */
      unsigned int clock_stride      = 1;
      unsigned int calls_until_clock = 1;

      /** Not on a terminal: the simulated time of the next line. */
      double next_print_time = 0;

      /** On a terminal: length of the line now shown, to blank its rest. */
      std::size_t shown_length = 0;
    };
  } // namespace Output
} // namespace Spall

#endif
