// Progress of a run: a live bar on a terminal (simulated time, steps per second, time left),
// otherwise one log line every few seconds.
#pragma once

#include "app/run_output.h"

#include <chrono>
#include <cstddef>

namespace hyflume::app {

class Progress
{
public:
  Progress(double end_time, RunOutput &out, bool terminal, double log_every_seconds = 5.0);
  /// A resumed run: its time and step count at the start, so that the time left and the rates are
  /// those of this session.
  void resumed_at(double t, std::size_t steps);
  void update(double t, std::size_t steps);
  void finish(double t, std::size_t steps);

private:
  std::string line(double t, std::size_t steps, double elapsed) const;
  double end_time_;
  RunOutput &out_;
  bool terminal_;
  double every_;
  std::chrono::steady_clock::time_point start_, last_;
  std::size_t calls_ = 0;
  std::size_t last_steps_ = 0, first_steps_ = 0;
  double first_time_ = 0;
  double rate_ = 0;
};

} // namespace hyflume::app
