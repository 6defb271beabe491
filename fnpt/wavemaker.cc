#include "fnpt/wavemaker.h"

#include "waves/wavemaker.h"

namespace hyflume::fnpt {

Wavemaker::Wavemaker(const WavemakerConfig &c, std::shared_ptr<const waves::PaddleMotion> motion, double depth)
  : c_(c), motion_(std::move(motion)), depth_(depth)
{
}

double Wavemaker::position(double t) const { return active() ? motion_->position(t) : 0.0; }
double Wavemaker::velocity(double t) const { return active() ? motion_->velocity(t) : 0.0; }
double Wavemaker::acceleration(double t) const { return active() ? motion_->acceleration(t) : 0.0; }

double Wavemaker::profile(double z) const
{
  if (c_.type != WavemakerType::flap) return 1.0;
  // Flap hinged at z_h = -depth + hinge_above_bed; the displacement X is given at z = 0.
  const double zh = -depth_ + c_.hinge_above_bed;
  return z > zh ? (z - zh) / (0.0 - zh) : 0.0;
}

} // namespace hyflume::fnpt
