// Initial particle layout: fluid blocks on a lattice and dummy-particle tank walls.
#pragma once

#include "sph/config.h"
#include "sph/equation_of_state.h"
#include "sph/neighbour_search.h"
#include "sph/particles.h"

namespace hyflume::sph {

/// Fills the fluid blocks (cut by the optional region formula) on a lattice of spacing ~dp, with
/// hydrostatic density below each column's highest particle if asked, and surrounds the tank
/// [0, L] x [0, H] with `layers` rows of dummy particles (top row only for a closed tank). Each wall
/// particle records the closest point of the tank surface, used to mirror velocities.
ParticleSet build_particles(const SphConfig &config, const TaitEquationOfState &eos);

/// The box of the neighbour grid: the tank with its wall layers and a margin of dp, for an open
/// tank with head room above the walls; for a moving tank the union over its motion. Particles
/// outside it sit in the edge cells (splash above an open tank, until it falls back); whether a
/// particle has escaped is judged in the tank's frame (Simulation::locate).
Box domain_box(const SphConfig &config);

} // namespace hyflume::sph
