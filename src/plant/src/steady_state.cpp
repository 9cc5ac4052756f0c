#include "steady_state.hpp"

#include <cmath>

#include "leakd/plant/plant.hpp"

namespace leakd::plant::detail {
namespace {

/// Head at node 0 delivered at flow q.
double upstream_head(const UpstreamSpec& up, double q, double speed) {
    if (up.kind == UpstreamSpec::Kind::reservoir) return up.head_m;
    const PumpSpec& p = up.pump;
    return p.suction_head_m + speed * speed * p.shutoff_head_m + speed * p.linear_coeff * q -
           p.quadratic_coeff * q * std::abs(q);
}

}  // namespace

SteadyState steady_state(const PlantConfig& c, const Grid& g, const FrictionTable& friction,
                         double speed) {
    const double n = static_cast<double>(g.reaches);
    auto reach_loss = [&](double q) { return g.kf * friction.term(q) / g.ca; };

    SteadyState s;
    const DownstreamSpec& down = c.downstream;
    if (down.kind == DownstreamSpec::Kind::demand || down.kind == DownstreamSpec::Kind::valve) {
        s.q_m3s = down.flow_m3s;
    } else {
        // Outlet: the flow at which the heads meet, by bisection (the balance falls with q).
        auto balance = [&](double q) {
            return upstream_head(c.upstream, q, speed) - n * reach_loss(q) -
                   (down.tank_head_m + down.loss_coeff * q * std::abs(q));
        };
        double lo = -100.0 * g.area_m2;  // ±100 m/s: far beyond any plant
        double hi = -lo;
        if (!(balance(lo) > 0.0 && balance(hi) < 0.0))
            throw PlantError("plant.downstream",
                             "the boundaries admit no steady flow below 100 m/s");
        for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
            const double mid = 0.5 * (lo + hi);
            if (mid == lo || mid == hi) break;
            (balance(mid) > 0.0 ? lo : hi) = mid;
        }
        s.q_m3s = 0.5 * (lo + hi);
    }
    s.h_in_m = upstream_head(c.upstream, s.q_m3s, speed);
    s.reach_loss_m = reach_loss(s.q_m3s);
    return s;
}

}  // namespace leakd::plant::detail
