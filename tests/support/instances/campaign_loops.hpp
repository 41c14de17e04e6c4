// SPDX-License-Identifier: MIT
// Explicit-instantiation declarations of the campaign scenarios' closed loops
// (slosh/campaign/scenarios.hpp), defined once in closed_loops_campaign.cpp (slosh_instances).
// Include it before slosh/campaign/scenarios.hpp in every unit that builds those scenarios.
#pragma once

#include "instances/closed_loops.hpp"
#include "slosh/control/actuator_errors.hpp"
#include "slosh/control/limited.hpp"

namespace slosh::instances {
/// The two-mass scenario's loop: the limited Lyapunov law through ExactInversion, actuator errors.
using TwoMassCampaign = ActuatorErrors<TwoMassActuated>;
/// The pendulum scenario's loop: the LQR through Limited, actuator errors.
using PendulumCampaign = ActuatorErrors<Limited<LqrPolicy>>;
}  // namespace slosh::instances

#define SLOSH_SIMULATE_CAMPAIGN_INSTANCES(X)                          \
  X(::slosh::instances::TwoMass, ::slosh::instances::TwoMassCampaign) \
  X(::slosh::instances::Pendulum, ::slosh::instances::PendulumCampaign)

#if !defined(SLOSH_INSTANCES_DEFINING)
SLOSH_SIMULATE_CAMPAIGN_INSTANCES(SLOSH_EXTERN_SIMULATE)
#endif
