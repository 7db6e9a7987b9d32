#include <spall/output/progress.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace Spall
{
  namespace Output
  {
    namespace
    {
      /** Minimum wall time between rewrites of the line on a terminal. */
      constexpr std::chrono::milliseconds tty_interval(250);

      /** Maximum wall time between lines in a file. */
      constexpr std::chrono::seconds file_interval(30);

      /** Fraction of the end time between lines in a file. */
      constexpr double file_time_fraction = 0.1;

      /**
       * The clock-reading stride doubles while readings come faster than the
       * first and halves while they come slower than the second. Readings
       * about 1 ms apart cost nothing measurable (some 1000 clock readings per
       * second), yet if the steps suddenly become F times slower the next
       * reading comes only about F ms late.
       */
      constexpr std::chrono::microseconds min_clock_interval(500);
      constexpr std::chrono::microseconds max_clock_interval(2000);
      constexpr unsigned int              max_clock_stride = 1u << 16;

      bool
      detect_tty(const std::ostream &out, const int force_tty)
      {
        if (force_tty >= 0)
          return force_tty != 0;
        if (&out == &std::cout)
          return isatty(STDOUT_FILENO) != 0;
        if (&out == &std::cerr || &out == &std::clog)
          return isatty(STDERR_FILENO) != 0;
        return false;
      }

      double
      seconds(const std::chrono::steady_clock::duration d)
      {
        return std::chrono::duration<double>(d).count();
      }

      /** @p s seconds as h:mm:ss, or "-" if unknown or absurdly large. */
      std::string
      hms(const double s)
      {
        // Quiet comparisons: a NaN must not raise FE_INVALID here.
        if (!std::isgreaterequal(s, 0.) || !std::isless(s, 1e9))
          return "-";
        const long long total = std::llround(s);
        char            buffer[32];
        std::snprintf(buffer,
                      sizeof(buffer),
                      "%lld:%02lld:%02lld",
                      total / 3600,
                      (total / 60) % 60,
                      total % 60);
        return buffer;
      }
    } // namespace



    Progress::Progress(const double  end_time,
                       std::ostream &out,
                       const int     force_tty)
      : end_time(end_time)
      , out(out)
      , tty(detect_tty(out, force_tty))
      , start_wall_time(Clock::now())
      , first_wall_time(start_wall_time)
      , last_print_wall_time(start_wall_time)
      , last_clock_reading(start_wall_time)
    {
      if (!std::isgreater(end_time, 0.))
        throw std::invalid_argument("Progress: the end time must be > 0.");
    }



    Progress::~Progress()
    {
      if (tty && shown_length > 0 && !finished)
        try
          {
            out << std::endl;
          }
        catch (...)
          {
            // A destructor must not throw; a missing newline is harmless.
          }
    }



    bool
    Progress::is_tty() const
    {
      return tty;
    }



    bool
    Progress::clock_due(Clock::time_point &now)
    {
      if (--calls_until_clock > 0)
        return false;

      now                                 = Clock::now();
      const Clock::duration since_reading = now - last_clock_reading;
      last_clock_reading                  = now;
      if (since_reading < min_clock_interval && clock_stride < max_clock_stride)
        clock_stride *= 2;
      else if (since_reading > max_clock_interval && clock_stride > 1)
        clock_stride /= 2;
      calls_until_clock = clock_stride;
      return true;
    }



    void
    Progress::update(const double        time_,
                     const unsigned long step_,
                     const double        dt_)
    {
      time                = time_;
      step                = step_;
      dt                  = dt_;
      last_update_printed = false;

      if (!started)
        {
          started         = true;
          first_time      = time;
          first_wall_time = Clock::now();
          print(first_wall_time);
          return;
        }

      Clock::time_point now;
      if (tty)
        {
          if (clock_due(now) && now - last_print_wall_time >= tty_interval)
            print(now);
        }
      else
        {
          // The simulated-time criterion costs no clock reading. The slack
          // lets a time that rounding put just below a multiple of the
          // interval count as on it.
          const double slack = 1e-9 * file_time_fraction * end_time;
          if (std::isgreaterequal(time, next_print_time - slack))
            print(Clock::now());
          else if (clock_due(now) &&
                   now - last_print_wall_time >= file_interval)
            print(now);
        }
    }



    std::string
    Progress::status_line(const Clock::time_point now) const
    {
      const double elapsed = seconds(now - start_wall_time);

      // Average rate since the first update; unknown until time has advanced.
      const double wall_since_first = seconds(now - first_wall_time);
      const double time_since_first = time - first_time;
      double       eta              = -1;
      if (std::isgreater(time_since_first, 0.) && wall_since_first > 0)
        eta = (end_time - time) * wall_since_first / time_since_first;
      if (std::isless(eta, 0.) && std::isgreater(time_since_first, 0.))
        eta = 0; // past the end time

      char buffer[256];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "t = %.3e s (%.1f %%)  step %lu  dt = %.2e s  elapsed %s  "
                    "ETA %s",
                    time,
                    100. * time / end_time,
                    step,
                    dt,
                    hms(elapsed).c_str(),
                    hms(eta).c_str());
      return note ? buffer + ("  " + note()) : std::string(buffer);
    }



    void
    Progress::print(const Clock::time_point now)
    {
      const std::string line = status_line(now);
      if (tty)
        {
          // Blank what is left of a longer previous line.
          const std::size_t padding =
            shown_length > line.size() ? shown_length - line.size() : 0;
          out << '\r' << line << std::string(padding, ' ') << std::flush;
          shown_length = line.size();
        }
      else
        {
          out << line << std::endl;
          // The next multiple of the interval above time (with the slack of
          // update(), so that a rounded time does not print twice).
          const double interval = file_time_fraction * end_time;
          if (std::isfinite(time))
            next_print_time =
              (std::floor(time / interval + 1e-9) + 1) * interval;
        }
      last_print_wall_time = now;
      last_update_printed  = true;
    }



    void
    Progress::finish()
    {
      if (finished)
        return;

      const Clock::time_point now = Clock::now();
      if (started && (tty || !last_update_printed))
        print(now);
      if (tty && shown_length > 0)
        out << '\n';
      finished = true;

      const double total = seconds(now - start_wall_time);
      char         buffer[64];
      std::snprintf(buffer, sizeof(buffer), " (%.1f s)", total);
      // The run's total (set-up included) is the run's to say.
      out << "Step loop wall time " << hms(total) << buffer << std::endl;
    }
  } // namespace Output
} // namespace Spall
