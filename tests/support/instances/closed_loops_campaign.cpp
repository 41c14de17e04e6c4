// SPDX-License-Identifier: MIT
// Definitions of the closed loops declared in campaign_loops.hpp: the campaign scenarios'
// controllers behind ActuatorErrors (slosh/campaign/scenarios.hpp).
#define SLOSH_INSTANCES_DEFINING
#include "instances/campaign_loops.hpp"

namespace si = slosh::instances;
SLOSH_INSTANTIATE_SIMULATE(, si::TwoMass, si::TwoMassCampaign)
SLOSH_INSTANTIATE_SIMULATE(, si::Pendulum, si::PendulumCampaign)
