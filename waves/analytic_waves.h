// Analytic wave fields (WaveField): references for the solvers and inflow for the coupling layer.
// (Interface contract; implementation in analytic_waves.cc.)
//
// Common to all fields here (see WaveField): frame x along the flume, z up from the still-water
// level; pressure is relative to the atmosphere and includes the hydrostatic part, for water of
// density `density` (default 1000 kg/m^3, the SPH solver's rho0).
// Above the free surface (z > eta(x, t)): velocity and local acceleration are those at the surface
// point (x, eta) (constant extrapolation upward) and the pressure is 0. Between the still-water
// level and a crest (0 < z <= eta) the theory's formulas are evaluated at z itself (the linear and
// Stokes profiles continued above z = 0). Below the bed the formulas continue analytically (mirror
// image about the bed); no clamping is done there.
#pragma once

#include "waves/wave_field.h"

namespace hyflume::waves {

/// Linear (Airy) progressive wave eta = (H/2) cos(k x - omega t + phase), over constant depth.
class AiryWave : public WaveField
{
public:
  AiryWave(double height, double period, double depth, double phase = 0, double gravity = 9.81,
           double density = 1000.0);
  double elevation(double x, double t) const override;
  FieldSample sample(double x, double z, double t) const override;
  double depth(double) const override { return d_; }
  double wavenumber() const { return k_; }
  double omega() const { return omega_; }
  /// Velocity potential phi(x, z, t) [m^2/s] (u = phi_x, w = phi_z), the profile continued above z = 0.
  double potential(double x, double z, double t) const;
private:
  double H_, T_, d_, phase_, g_, rho_, omega_, k_;
};

/// Stokes second-order progressive wave (Dean & Dalrymple 1984), constant depth.
/// eta = (H/2) cos th + (k H^2/16) cosh kh (2 + cosh 2kh)/sinh^3 kh cos 2th, th = k x - omega t,
/// omega from the linear dispersion relation; zero mean Eulerian current.
class StokesSecondOrderWave : public WaveField
{
public:
  StokesSecondOrderWave(double height, double period, double depth, double gravity = 9.81,
                        double density = 1000.0);
  double elevation(double x, double t) const override;
  FieldSample sample(double x, double z, double t) const override;
  double depth(double) const override { return d_; }
  double wavenumber() const { return k_; }
  double omega() const { return omega_; }
  /// Velocity potential phi(x, z, t) [m^2/s] to second order,
  /// (a omega / k) cosh k(z+h)/sinh kh sin th + (3 H^2 omega / 32) cosh 2k(z+h)/sinh^4 kh sin 2th.
  double potential(double x, double z, double t) const;
private:
  double H_, T_, d_, g_, rho_, omega_, k_;
};

/// First-order (Boussinesq) solitary wave eta = H sech^2(K (x - x0 - c t)), K = sqrt(3H/(4 d^3)),
/// c = sqrt(g (d + H)), u = c eta / (d + eta) (seed thesis eqs. 4.3-4.4).
/// u is depth-uniform; w = -(z + d) du/dx from continuity; the pressure is hydrostatic from the
/// surface plus the vertical-acceleration (non-hydrostatic) correction of this velocity field.
class SolitaryWave : public WaveField
{
public:
  SolitaryWave(double height, double depth, double x0, double gravity = 9.81, double density = 1000.0);
  double elevation(double x, double t) const override;
  FieldSample sample(double x, double z, double t) const override;
  double depth(double) const override { return d_; }
  double celerity() const { return c_; }
private:
  double H_, d_, x0_, g_, rho_, K_, c_;
};

/// Linear standing wave of mode n in a closed tank of length L: eta = A cos(k x) cos(omega t),
/// k = n pi / L, omega^2 = g k tanh(k d), x measured from the left wall.
class LinearStandingWave : public WaveField
{
public:
  LinearStandingWave(double amplitude, int mode, double length, double depth, double gravity = 9.81,
                     double density = 1000.0);
  double elevation(double x, double t) const override;
  FieldSample sample(double x, double z, double t) const override;
  double depth(double) const override { return d_; }
  double omega() const { return omega_; }
private:
  double A_, L_, d_, g_, rho_, k_, omega_;
};

/// Linear sloshing in a rectangular tank of length L and depth d driven by a horizontal motion
/// x_T(t) = a sin(omega t) from rest (Faltinsen 1978; Wu, Eatock Taylor & Greaves 1998; seed
/// thesis eqs. 5.6-5.9): the free-surface elevation relative to the tank, with `modes` odd modes.
/// x is measured in the tank frame from the left wall.
/// The water is at rest until t = 0, when the tank starts with velocity a omega (an impulsive
/// start). Everything sample() returns is in the tank frame: u, w are velocities relative to the
/// tank (add tank_velocity(t) to u for the inertial-frame velocity), ut, wt their rates at a
/// point fixed in the tank, p the pressure (the same in both frames). Modes n = 1, 3, ..., 2 modes - 1
/// (the even modes are not excited). Exact at every excitation frequency, resonance included.
class LinearSloshingTank : public WaveField
{
public:
  LinearSloshingTank(double amplitude, double omega, double length, double depth, int modes = 50,
                     double gravity = 9.81, double density = 1000.0);
  double elevation(double x, double t) const override;
  FieldSample sample(double x, double z, double t) const override;
  double depth(double) const override { return d_; }
  /// Natural angular frequency of mode n (n = 1, 2, ...): omega_n^2 = g (n pi / L) tanh(n pi d / L).
  double natural_frequency(int n) const;
  /// The tank's motion x_T(t) = a sin(omega t) for t > 0 (0 before) and its derivatives.
  double tank_displacement(double t) const;
  double tank_velocity(double t) const;
  double tank_acceleration(double t) const;
private:
  struct ModeState { double eta, B, B_t; }; // elevation and potential amplitudes, dB/dt
  ModeState mode_state(int n, double t) const;
  double a_, omega_, L_, d_, g_, rho_;
  int modes_;
};

} // namespace hyflume::waves
