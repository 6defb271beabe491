// Internal state of NumericalWaveTank (deal.II). Only fnpt/*.cc include this.
#pragma once

#include "fnpt/damping_zone.h"
#include "fnpt/flume_mesh.h"
#include "fnpt/laplace_solver.h"
#include "fnpt/wave_tank.h"
#include "fnpt/wavemaker.h"

#include <deal.II/lac/vector.h>

namespace hyflume::fnpt {

struct FieldFrame
{
  double time = 0;
  double tank_acceleration = 0;
  std::vector<double> eta, eta_t;
  dealii::Vector<double> phi, phi_t;
};

struct NumericalWaveTank::Impl
{
  Impl(const FnptConfig &c, std::shared_ptr<const waves::PaddleMotion> paddle);

  FnptConfig cfg;
  FlumeMesh mesh;
  LaplaceSolver laplace;
  Wavemaker wavemaker;
  DampingZone damping;
  std::vector<double> nu; // damping coefficient at the surface nodes
  struct RelaxationNodes
  {
    std::vector<std::size_t> node;  // surface nodes inside the zone
    std::vector<double> weight;     // w at those nodes
  };
  std::vector<RelaxationNodes> relaxation; // one per cfg.relaxation zone
  /// Blend eta, phis toward the relaxation targets at time `time` (after a step).
  void relax(double time);
  /// After a step to t_new: the clock, relaxation zones, the filter.
  void finish_step(double t_new);

  bool moving_paddle = false; // Wavemaker geometry `moving` (piston): columns follow the paddle
  double t = 0, dt = 0;
  std::size_t steps = 0;
  std::vector<double> eta, phis; // the state at t
  // ABM4: the rates at the three previous step starts, newest first.
  std::vector<std::vector<double>> history_eta, history_phis;

  // The last evaluation (geometry, factorisation, phi, rates). `evaluated` says it belongs to
  // the state at t; `phi_t_current` that phi_t was solved for it.
  bool evaluated = false, phi_t_current = false;
  double eval_time = 0, tank_acceleration = 0;
  dealii::Vector<double> f, phi, f_t, phi_t;
  std::vector<double> r, eta_t, eta_x, phis_x, u, w, rate_eta, rate_phis;
  std::vector<double> q_eta, q_eta_x, q_phis, q_phis_x, q_eta_t, q_dummy, q_f, load; // quadrature scratch
  double seconds_rhs = 0;

  /// Rates of (eta, phis) at time `time` into rate_eta, rate_phis (and everything above).
  void evaluate(double time, const std::vector<double> &eta_s, const std::vector<double> &phis_s);
  void ensure_evaluated();
  /// Drops the evaluation, the factorisation and the warm starts (checkpoint and restore: the
  /// next evaluation starts from nothing, as a new tank's does).
  void forget_evaluation();
  void ensure_phi_t();
  double tank_acceleration_at(double time) const;
  [[noreturn]] void fail(const std::string &what, double x) const;
  /// Samples n points of a state; collective on a distributed mesh (one reduction per call).
  void sample(const std::vector<double> &eta_s, const std::vector<double> &eta_t_s,
              const dealii::Vector<double> &phi_s, const dealii::Vector<double> &phi_t_s, double a_tank,
              const double *x, const double *z, std::size_t n, PointSample *out) const;
};

} // namespace hyflume::fnpt
