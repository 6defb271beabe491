#include "fnpt/breaking_monitor.h"

#include "fnpt/surface_operators.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hyflume::fnpt {

BreakingMonitor::BreakingMonitor(const MonitorConfig &c, double wave_speed, double crest_height_threshold,
                                 double tracking_window)
  : c_(c), wave_speed_(wave_speed), min_crest_(crest_height_threshold), window_(tracking_window)
{
}

namespace {
/// Crest of eta around node j: the vertex of the least-squares parabola through the nodes
/// j - m ... j + m, and the same fit of u evaluated there. A least-squares fit over a few nodes
/// is insensitive to grid-scale ripples on a flat crest (a three-point vertex jumps from one
/// nodal maximum to the next).
void fitted_crest(const std::vector<double> &x, const std::vector<double> &eta, const std::vector<double> &u,
                  std::size_t j, std::size_t m, double &xc, double &uc)
{
  const std::size_t a = j >= m ? j - m : 0, b = std::min(x.size() - 1, j + m);
  // Normal equations of y = c0 + c1 s + c2 s^2, s = x - x_j (scaled by the span).
  const double scale = std::max(x[b] - x[a], 1e-300);
  double S[5] = {0, 0, 0, 0, 0}, Ye[3] = {0, 0, 0}, Yu[3] = {0, 0, 0};
  for (std::size_t k = a; k <= b; ++k)
    {
      const double sk = (x[k] - x[j]) / scale;
      double pw = 1;
      for (int q = 0; q < 5; ++q)
        {
          S[q] += pw;
          if (q < 3)
            {
              Ye[q] += pw * eta[k];
              Yu[q] += pw * u[k];
            }
          pw *= sk;
        }
    }
  auto solve3 = [&](const double *y, double *c) {
    const double M[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
    const double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                       M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    for (int col = 0; col < 3; ++col)
      {
        double A[3][3];
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < 3; ++q) A[r][q] = q == col ? y[r] : M[r][q];
        c[col] = (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                  A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0])) /
                 det;
      }
  };
  double ce[3], cu[3];
  solve3(Ye, ce);
  solve3(Yu, cu);
  double sc = 0;
  if (ce[2] < 0) sc = std::clamp(-ce[1] / (2 * ce[2]), (x[a] - x[j]) / scale, (x[b] - x[j]) / scale);
  xc = x[j] + sc * scale;
  uc = cu[0] + cu[1] * sc + cu[2] * sc * sc;
}

std::string where(double t, double x)
{
  std::ostringstream os;
  os.precision(6);
  os << "at t = " << t << " s, x = " << x << " m";
  return os.str();
}
} // namespace

MonitorReport BreakingMonitor::update(const SurfaceView &s)
{
  const auto &x = *s.x, &eta = *s.eta, &u = *s.u, &ex = *s.eta_x;
  const std::size_t n = x.size();
  MonitorReport r;
  r.time = s.time;
  r.min_jacobian = s.min_jacobian;
  r.x_min_jacobian = s.x_min_jacobian;
  for (std::size_t j = 0; j < n; ++j)
    if (std::abs(ex[j]) > r.max_slope)
      {
        r.max_slope = std::abs(ex[j]);
        r.x_max_slope = x[j];
      }
  // 2dx content relative to the largest amplitude seen so far (a standing wave passes through
  // eta = 0 twice a period; the instantaneous peak is no scale then), and to no less than 1 % of
  // the depth (phi~: that times the wave speed): at the first steps of a wavemaker, with eta of
  // 1e-6 to 1e-3 m, the ratio of two small numbers would warn of a sawtooth of no consequence.
  for (std::size_t j = 0; j < n; ++j) peak_eta_ = std::max(peak_eta_, std::abs(eta[j]));
  const double floor_eta = 10 * min_crest_, floor_phi = floor_eta * wave_speed_;
  r.sawtooth_eta = SurfaceOperators::high_frequency_content(eta) / std::max(peak_eta_, floor_eta);
  if (s.phis)
    {
      for (double v : *s.phis) peak_phi_ = std::max(peak_phi_, std::abs(v));
      if (std::max(peak_phi_, floor_phi) > 0)
        r.sawtooth_phi = SurfaceOperators::high_frequency_content(*s.phis) / std::max(peak_phi_, floor_phi);
    }

  // Crests and their tracks.
  const double dx = (x.back() - x.front()) / double(n - 1);
  std::vector<std::pair<double, double>> found; // (x_c, u_c)
  // Crests: local maxima higher than the threshold and a quarter of the highest crest (ripples
  // on a wave are not crests of their own); maxima closer than 8 nodes are one crest (the
  // highest), located by a least-squares parabola over 7 nodes.
  const double threshold = std::max(min_crest_, 0.25 * *std::max_element(eta.begin(), eta.end()));
  std::vector<std::size_t> peaks;
  for (std::size_t j = 1; j + 1 < n; ++j)
    if (eta[j] >= eta[j - 1] && eta[j] > eta[j + 1] && eta[j] > threshold)
      {
        if (!peaks.empty() && j - peaks.back() < 8)
          {
            if (eta[j] > eta[peaks.back()]) peaks.back() = j;
          }
        else
          peaks.push_back(j);
      }
  for (std::size_t j : peaks)
    {
      double xc, uc;
      fitted_crest(x, eta, u, j, 3, xc, uc);
      found.emplace_back(xc, uc);
    }
  std::vector<Crest> next;
  std::vector<bool> used(crests_.size(), false);
  for (const auto &[xc, uc] : found)
    {
      Crest cr;
      // Nearest previous crest within what a crest can travel in one step.
      double best = 1e300;
      std::size_t which = crests_.size();
      for (std::size_t k = 0; k < crests_.size(); ++k)
        {
          if (used[k]) continue;
          const double dt = crests_[k].track.empty() ? 0 : s.time - crests_[k].track.back().first;
          const double reach = 2.0 * wave_speed_ * dt + 2.0 * dx;
          const double d = std::abs(xc - crests_[k].last_x);
          if (d < reach && d < best)
            {
              best = d;
              which = k;
            }
        }
      if (which < crests_.size())
        {
          cr = crests_[which];
          used[which] = true;
        }
      cr.track.emplace_back(s.time, xc);
      while (cr.track.size() > 4 && s.time - cr.track.front().first > window_) cr.track.pop_front();
      cr.last_x = xc;
      // Crest speed: x_c(t) fitted by a least-squares quadratic over the track (a shoaling crest
      // decelerates; a straight line would report the window's mean speed), differentiated at
      // the newest time.
      if (cr.track.size() >= 4)
        {
          const double tn = cr.track.back().first;
          double S[5] = {0, 0, 0, 0, 0}, Y[3] = {0, 0, 0};
          const double span = std::max(tn - cr.track.front().first, 1e-300);
          for (const auto &p : cr.track)
            {
              const double tau = (p.first - tn) / span;
              double pw = 1;
              for (int q = 0; q < 5; ++q)
                {
                  S[q] += pw;
                  if (q < 3) Y[q] += pw * p.second;
                  pw *= tau;
                }
            }
          // Cramer's rule for the slope coefficient c1 of x = c0 + c1 tau + c2 tau^2.
          const double M[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
          auto det3 = [](const double A[3][3]) {
            return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                   A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
          };
          const double A1[3][3] = {{S[0], Y[0], S[2]}, {S[1], Y[1], S[3]}, {S[2], Y[2], S[4]}};
          const double det = det3(M);
          const double c = det != 0 ? det3(A1) / det / span : 0.0;
          if (std::abs(c) > 0.3 * wave_speed_)
            {
              const double B = uc / c;
              if (B > r.crest_ratio)
                {
                  r.crest_ratio = B;
                  r.x_crest = xc;
                  r.crest_speed = c;
                }
            }
        }
      next.push_back(std::move(cr));
    }
  crests_.swap(next);

  // Status.
  std::ostringstream msg;
  msg.precision(4);
  if (r.crest_ratio > c_.breaking_ratio)
    {
      r.status = MonitorStatus::breaking;
      r.criterion = "kinematic u/c";
      r.value = r.crest_ratio;
      r.x = r.x_crest;
      msg << "breaking predicted: crest particle velocity / crest speed = " << r.crest_ratio << " > "
          << c_.breaking_ratio << " (crest speed " << r.crest_speed << " m/s) " << where(s.time, r.x);
    }
  else if (r.max_slope > c_.max_slope)
    {
      r.status = MonitorStatus::breaking;
      r.criterion = "surface slope";
      r.value = r.max_slope;
      r.x = r.x_max_slope;
      msg << "breaking predicted: surface slope |eta_x| = " << r.max_slope << " > " << c_.max_slope << " "
          << where(s.time, r.x);
    }
  else if (r.max_slope > c_.warn_slope)
    {
      r.status = MonitorStatus::warning;
      r.criterion = "surface slope";
      r.value = r.max_slope;
      r.x = r.x_max_slope;
      msg << "steep surface: |eta_x| = " << r.max_slope << " > " << c_.warn_slope << " " << where(s.time, r.x);
    }
  else if (std::max(r.sawtooth_eta, r.sawtooth_phi) > c_.sawtooth_warn)
    {
      r.status = MonitorStatus::warning;
      r.criterion = "sawtooth";
      r.value = std::max(r.sawtooth_eta, r.sawtooth_phi);
      msg << "2dx (sawtooth) content " << r.value << " > " << c_.sawtooth_warn << " at t = " << s.time << " s";
    }
  r.message = msg.str();
  // The first report that is not ok, warning or breaking (the run keeps the breaking one apart:
  // run.json "breaking").
  if (r.status != MonitorStatus::ok && first_warning_.status == MonitorStatus::ok) first_warning_ = r;
  return r;
}

namespace {
/// The scalars a checkpoint holds of the monitor, listed once for saving and restoring: the
/// largest amplitudes and the first warning's numbers (its status and texts apart).
template <class Report, class Value, class F>
void for_each_saved_scalar(Report &w, Value &peak_eta, Value &peak_phi, F &&f)
{
  f("monitor_peak_eta", peak_eta);
  f("monitor_peak_phi", peak_phi);
  f("monitor_first_time", w.time);
  f("monitor_first_x", w.x);
  f("monitor_first_value", w.value);
  f("monitor_first_crest_ratio", w.crest_ratio);
  f("monitor_first_x_crest", w.x_crest);
  f("monitor_first_crest_speed", w.crest_speed);
  f("monitor_first_max_slope", w.max_slope);
  f("monitor_first_x_max_slope", w.x_max_slope);
  f("monitor_first_sawtooth_eta", w.sawtooth_eta);
  f("monitor_first_sawtooth_phi", w.sawtooth_phi);
  f("monitor_first_min_jacobian", w.min_jacobian);
  f("monitor_first_x_min_jacobian", w.x_min_jacobian);
}
} // namespace

void BreakingMonitor::save(SavedState &s) const
{
  std::vector<double> last_x, seen, length, track_t, track_x;
  for (const Crest &c : crests_)
    {
      last_x.push_back(c.last_x);
      seen.push_back(c.seen ? 1.0 : 0.0);
      length.push_back(static_cast<double>(c.track.size()));
      for (const auto &[t, x] : c.track)
        {
          track_t.push_back(t);
          track_x.push_back(x);
        }
    }
  s.arrays.emplace_back("monitor_crest_last_x", last_x);
  s.arrays.emplace_back("monitor_crest_seen", seen);
  s.arrays.emplace_back("monitor_crest_track_length", length);
  s.arrays.emplace_back("monitor_track_t", track_t);
  s.arrays.emplace_back("monitor_track_x", track_x);
  for_each_saved_scalar(first_warning_, peak_eta_, peak_phi_,
                        [&](const char *name, double v) { s.scalars.emplace_back(name, v); });
  s.scalars.emplace_back("monitor_first_status", static_cast<double>(first_warning_.status));
  s.texts.emplace_back("monitor_first_criterion", first_warning_.criterion);
  s.texts.emplace_back("monitor_first_message", first_warning_.message);
}

void BreakingMonitor::restore(const SavedState &s)
{
  const auto &last_x = s.array("monitor_crest_last_x"), &seen = s.array("monitor_crest_seen"),
             &length = s.array("monitor_crest_track_length"), &track_t = s.array("monitor_track_t"),
             &track_x = s.array("monitor_track_x");
  if (seen.size() != last_x.size() || length.size() != last_x.size() || track_x.size() != track_t.size())
    throw std::invalid_argument("the checkpoint's crest tracks of the breaking monitor do not fit together");
  std::vector<Crest> crests(last_x.size());
  std::size_t at = 0;
  for (std::size_t k = 0; k < crests.size(); ++k)
    {
      crests[k].last_x = last_x[k];
      crests[k].seen = seen[k] != 0;
      for (double n = 0; n < length[k]; ++n, ++at)
        {
          if (at >= track_t.size())
            throw std::invalid_argument("the checkpoint's crest tracks of the breaking monitor are cut short");
          crests[k].track.emplace_back(track_t[at], track_x[at]);
        }
    }
  if (at != track_t.size())
    throw std::invalid_argument("the checkpoint's crest tracks of the breaking monitor have points left over");
  const double status = s.scalar("monitor_first_status");
  if (!(status == 0 || status == 1 || status == 2))
    throw std::invalid_argument("the checkpoint's monitor status is not 0, 1 or 2");
  MonitorReport w;
  double peak_eta = 0, peak_phi = 0;
  for_each_saved_scalar(w, peak_eta, peak_phi, [&](const char *name, double &v) { v = s.scalar(name); });
  w.status = static_cast<MonitorStatus>(static_cast<int>(status));
  w.criterion = s.text("monitor_first_criterion");
  w.message = s.text("monitor_first_message");
  crests_ = std::move(crests);
  peak_eta_ = peak_eta;
  peak_phi_ = peak_phi;
  first_warning_ = std::move(w);
}

} // namespace hyflume::fnpt
