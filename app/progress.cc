#include "app/progress.h"

#include <cstdio>
#include <iostream>

namespace hyflume::app {

using Clock = std::chrono::steady_clock;

Progress::Progress(double end_time, RunOutput &out, bool terminal, double every)
  : end_time_(end_time), out_(out), terminal_(terminal), every_(terminal ? 0.2 : every),
    start_(Clock::now()), last_(start_)
{}

namespace {
std::string hms(double s)
{
  if (!(s >= 0) || s > 1e7) return "--:--:--";
  const long v = static_cast<long>(s + 0.5);
  char b[32];
  std::snprintf(b, sizeof b, "%02ld:%02ld:%02ld", v / 3600, (v / 60) % 60, v % 60);
  return b;
}
} // namespace

std::string Progress::line(double t, std::size_t steps, double elapsed) const
{
  const double frac = end_time_ > 0 ? std::min(1.0, t / end_time_) : 1.0;
  // Time left at this session's pace (a resumed run started at first_time_).
  const double done = end_time_ > first_time_ ? std::min(1.0, (t - first_time_) / (end_time_ - first_time_)) : 1.0;
  const double left = done > 0 ? elapsed * (1.0 - done) / done : -1;
  char b[256];
  if (terminal_)
    {
      const int width = 30, fill = static_cast<int>(frac * width);
      std::string bar(fill, '#');
      bar += std::string(width - fill, '.');
      std::snprintf(b, sizeof b, "\r[%s] %5.1f%%  t = %.4f / %.4g s  %7.0f steps/s  left %s ", bar.c_str(),
                    100 * frac, t, end_time_, rate_, hms(left).c_str());
    }
  else
    std::snprintf(b, sizeof b, "progress: t = %.4f / %.4g s (%.1f%%), step %zu, %.0f steps/s, elapsed %s, left %s",
                  t, end_time_, 100 * frac, steps, rate_, hms(elapsed).c_str(), hms(left).c_str());
  return b;
}

void Progress::resumed_at(double t, std::size_t steps)
{
  first_time_ = t;
  first_steps_ = last_steps_ = steps;
}

void Progress::update(double t, std::size_t steps)
{
  if ((++calls_ & 7) != 0) return; // check the clock every 8 steps only
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < every_) return;
  rate_ = (steps - last_steps_) / since;
  last_steps_ = steps;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (terminal_)
    {
      std::cout << line(t, steps, elapsed) << std::flush;
    }
  else
    out_.log(line(t, steps, elapsed));
}

void Progress::finish(double t, std::size_t steps)
{
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  rate_ = elapsed > 0 ? (steps - first_steps_) / elapsed : 0;
  if (terminal_) std::cout << line(t, steps, elapsed) << std::endl;
}

} // namespace hyflume::app
