// Breaking-onset and health monitor of the FNPT tank (design notes §4). Runs after every step on
// the surface quantities; it knows nothing about the mesh beyond them.
//
//  - Kinematic breaking onset: B = u_crest / c_crest at every moving crest, u the horizontal
//    particle velocity at the crest (from the consistent flux), c the crest speed from tracking
//    the crest (parabolic fit of the eta maximum, linear regression of its position over the
//    last steps). B > 0.85 predicts breaking up to T/5 ahead (Barthelemy et al. 2018, J. Fluid
//    Mech. 841:463; Saket et al. 2017); B = 1 is the classical kinematic limit.
//  - Geometric: the surface slope max |eta_x|; about 30 deg is the onset without surface tension
//    (McAllister et al. 2023), and the sigma mesh loses accuracy near 45 deg.
//  - Sawtooth: the 2dx content (SurfaceOperators::high_frequency_content) of eta and phi~ over
//    the largest |eta|, |phi~| seen so far (at least 10 x the crest-height threshold, and that times
//    the wave speed for phi~).
//  - Mesh: minimum det J of the sigma map (= smallest column depth / h0).
#pragma once

#include "fnpt/config.h"
#include "fnpt/saved_state.h"

#include <deque>
#include <string>
#include <vector>

namespace hyflume::fnpt {

/// The surface at one time (all arrays at the surface nodes).
struct SurfaceView
{
  double time = 0;
  const std::vector<double> *x = nullptr, *eta = nullptr, *eta_x = nullptr, *u = nullptr, *phis = nullptr;
  double min_jacobian = 1, x_min_jacobian = 0;
};

enum class MonitorStatus { ok, warning, breaking };

struct MonitorReport
{
  MonitorStatus status = MonitorStatus::ok;
  std::string criterion; // "kinematic u/c", "surface slope"
  std::string message;   // what and where
  double time = 0, x = 0, value = 0;
  // Diagnostics of this step.
  double crest_ratio = 0, x_crest = 0;  // largest u/c over the tracked crests
  double crest_speed = 0;               // speed of that crest [m/s]
  double max_slope = 0, x_max_slope = 0;
  double sawtooth_eta = 0, sawtooth_phi = 0;
  double min_jacobian = 1, x_min_jacobian = 0;
};

class BreakingMonitor
{
public:
  /// `wave_speed`: a typical phase speed [m/s] (e.g. omega/k or sqrt(g h)); crests slower than
  /// 0.3 of it (standing waves, nodes) are not tested kinematically. `tracking_window` [s]: the
  /// crest speed is the least-squares slope of the crest position over this time (at least 4
  /// steps); a quarter of the wave period averages out the sub-grid jitter of the crest.
  BreakingMonitor(const MonitorConfig &c, double wave_speed, double crest_height_threshold, double tracking_window);

  MonitorReport update(const SurfaceView &s);

  /// The first report that was not ok: a warning, or the breaking prediction where none came first
  /// (status ok if none).
  const MonitorReport &first_warning() const { return first_warning_; }

  /// Adds what the monitor remembers (the crest tracks, the largest amplitudes, the first
  /// warning) to a checkpoint, as entries named monitor_*; restore() takes them back.
  void save(SavedState &s) const;
  void restore(const SavedState &s);

private:
  struct Crest
  {
    std::deque<std::pair<double, double>> track; // (t, x)
    double last_x = 0;
    bool seen = false;
  };
  MonitorConfig c_;
  double wave_speed_, min_crest_, window_;
  double peak_eta_ = 0, peak_phi_ = 0; // largest |eta|, |phi~| so far
  std::vector<Crest> crests_;
  MonitorReport first_warning_;
};

} // namespace hyflume::fnpt
