#pragma once
// The initial state: the steady state of the configured boundaries with no leak open, exact
// for the discrete scheme (every reach loses kf·f(Q)·Q|Q|/Ca, as the characteristics do).

#include "friction_table.hpp"
#include "grid.hpp"
#include "leakd/plant/plant_config.hpp"

namespace leakd::plant::detail {

struct SteadyState {
    double q_m3s = 0.0;         ///< the same at every node
    double h_in_m = 0.0;        ///< head at node 0
    double reach_loss_m = 0.0;  ///< head lost over each reach
};

/// Throws PlantError when the boundaries admit no steady flow (e.g. heads that cannot meet).
SteadyState steady_state(const PlantConfig& config, const Grid& grid, const FrictionTable& friction,
                         double pump_speed);

}  // namespace leakd::plant::detail
