// The plant: fine-grid method of characteristics (docs/algorithm.md (5)–(6) on N reaches, friction
// per reach from its own flow), boundaries, leaks, valves and instruments. docs/plant.md.

#include "leakd/plant/plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "boundary_solvers.hpp"
#include "friction_table.hpp"
#include "grid.hpp"
#include "instrument.hpp"
#include "steady_state.hpp"

namespace leakd::plant {
namespace {

using detail::FrictionTable;
using detail::Grid;
using detail::Instrument;

std::string indexed(const char* list, std::size_t i, const char* key) {
    return std::string(list) + "[" + std::to_string(i) + "]." + key;
}

}  // namespace

namespace detail {

/// An orifice on the pipe: a scenario's own leak or a leak valve.
struct LeakPoint {
    std::size_t node = 0;
    std::size_t slot = 0;  ///< index of its node in State::leak_nodes
    double coeff = 0.0;    ///< C at full opening, m^2.5/s
    double opening = 0.0;  ///< 0..1
    double flow = 0.0;     ///< now
};

/// A scenario leak: its own orifice (point) opened on a ramp, or a valve it commands.
struct LeakRun {
    LeakEvent event;
    std::size_t point = 0;
    int valve = -1;
};

struct ValveRun {
    std::size_t point = 0;
    double setpoint = 0.0;  ///< 0..1
    double max_move = 0.0;  ///< per fine step
};

}  // namespace detail

using detail::LeakPoint;
using detail::LeakRun;
using detail::ValveRun;

struct Plant::State {
    PlantConfig cfg;
    Grid g;
    FrictionTable friction;
    std::vector<SpeedSetPoint> pump;

    std::vector<double> h, ql, qr;  ///< heads; flows on the upstream and downstream side
    std::vector<double> cp_out;     ///< Q + Ca·H − RΔt·Q|Q| leaving node i along C+
    std::vector<double> cn_out;     ///< Q − Ca·H − RΔt·Q|Q| leaving node i along C−

    std::vector<LeakPoint> points;
    std::vector<std::size_t> leak_nodes;  ///< distinct nodes with an orifice
    std::vector<double> node_coeff;       ///< per leak node: Σ C·opening now
    std::vector<LeakRun> leaks;
    std::vector<ValveRun> valves;

    std::vector<Instrument> instruments;  ///< the four channels, then the temperature ones
    /// Index in `instruments` of t_in, t_out; −1 when the plant has none.
    std::array<int, temperature_count> temperature_slot{-1, -1};
    Truth truth;

    /// The water's temperature: the scenario's profile (empty: constant), the segment it is in,
    /// the temperature now and the one the viscosity was last set for.
    std::vector<TemperaturePoint> temperature_profile;
    std::size_t temperature_segment = 0;
    double temperature_c = 20.0;
    double viscosity_temperature_c = std::numeric_limits<double>::quiet_NaN();
    double viscosity_m2s = 0.0;

    std::int64_t k = 0;     ///< fine steps done
    double target_s = 0.0;  ///< requested time (whole steps are taken up to it)
    std::size_t next_pump = 0;
    double speed = 0.0;
    double speed_target = 0.0;
    double speed_step = 0.0;  ///< largest speed change per fine step
    double valve_cv = 0.0;    ///< downstream valve coefficient, from the initial state
    bool has_pump = false;
    /// Flow-weighted mean f over the reaches (each at its upstream-end flow), of the state
    /// the last step started from.
    double mean_friction = 0.0;

    State(const PlantConfig& c, const Scenario& sc)
        : cfg(c),
          g((validate(c), detail::make_grid(c))),
          friction(c.friction, g, c.numerics),
          pump(sc.pump),
          temperature_profile(sc.temperature) {}

    [[nodiscard]] double time_at(std::int64_t step) const {
        return static_cast<double>(step) * g.dt_s;
    }
    void step() noexcept;
    void apply_events(double t) noexcept;
    void update_truth(double t) noexcept;
    void update_temperature(double t) noexcept;
};

PlantError::PlantError(std::string key, const std::string& message)
    : std::invalid_argument(key + ": " + message), key_(std::move(key)), message_(message) {}

Plant::Plant(const PlantConfig& config, const Scenario& scenario)
    : s_(std::make_unique<State>(scenario.plant ? *scenario.plant : config, scenario)) {
    State& s = *s_;
    const PlantConfig& c = s.cfg;
    const Grid& g = s.g;
    const auto n = static_cast<std::size_t>(g.reaches);
    auto node_of = [&](double z) {
        const long i = std::lround(z / g.dz_m);
        return static_cast<std::size_t>(std::clamp<long>(i, 1, g.reaches - 1));
    };

    s.has_pump = c.upstream.kind == UpstreamSpec::Kind::pump;
    if (s.has_pump) {
        if (s.pump.empty()) throw PlantError("pump", "a pump needs at least one speed set point");
        for (std::size_t i = 0; i < s.pump.size(); ++i) {
            if (!(s.pump[i].speed >= 0.0) || !std::isfinite(s.pump[i].speed))
                throw PlantError(indexed("pump", i, "speed"), "must be a finite number >= 0");
            if (i > 0 && !(s.pump[i].t_s > s.pump[i - 1].t_s))
                throw PlantError(indexed("pump", i, "t_s"), "set point times must increase");
        }
        s.speed = s.speed_target = s.pump.front().speed;
        const double acc = c.upstream.pump.acceleration_time_s;
        s.speed_step = acc > 0.0 ? g.dt_s / acc : 1e300;
    }
    if (c.downstream.kind == DownstreamSpec::Kind::valve &&
        c.downstream.closure.law != ClosureSpec::Law::none &&
        !(c.downstream.closure.duration_s >= 0.0))
        throw PlantError("plant.downstream.closure.duration_s", "must be >= 0");

    // Valves first (each an orifice point), then the scenario's own leaks.
    for (std::size_t i = 0; i < c.valves.size(); ++i) {
        const ValveSpec& v = c.valves[i];
        if (!(v.position_m >= 0.0 && v.position_m <= g.length_m))
            throw PlantError(indexed("valves", i, "position_m"), "lies outside the pipe");
        if (!(v.emitter_coeff >= 0.0))
            throw PlantError("plant.valves." + v.name + ".emitter_coeff", "must be >= 0");
        s.points.push_back({node_of(v.position_m), 0, v.emitter_coeff, 0.0, 0.0});
        s.valves.push_back(
            {s.points.size() - 1, 0.0, v.stroke_time_s > 0.0 ? g.dt_s / v.stroke_time_s : 1e300});
    }
    for (std::size_t i = 0; i < scenario.leaks.size(); ++i) {
        const LeakEvent& e = scenario.leaks[i];
        LeakRun run{e, 0, -1};
        LeakTruth t;
        t.start_s = e.t_s;
        if (!e.valve.empty()) {
            const auto vi = valve_index(e.valve);
            if (!vi)
                throw PlantError(indexed("leaks", i, "valve"), "no valve named '" + e.valve + "'");
            if (!(e.open_percent >= 0.0 && e.open_percent <= 100.0))
                throw PlantError(indexed("leaks", i, "open_percent"), "must be in [0, 100]");
            run.valve = static_cast<int>(*vi);
            run.point = s.valves[*vi].point;
            t.requested_position_m = c.valves[*vi].position_m;
        } else {
            if (!e.position_m)
                throw PlantError(indexed("leaks", i, "position_m"),
                                 "a leak needs a position or a valve");
            if (!(*e.position_m >= 0.0 && *e.position_m <= g.length_m))
                throw PlantError(
                    indexed("leaks", i, "position_m"),
                    "lies outside the pipe (0 to " + std::to_string(g.length_m) + " m)");
            if (e.flow_m3s.has_value() == e.emitter_coeff.has_value())
                throw PlantError(indexed("leaks", i, "flow_m3s"),
                                 "give either flow_m3s or emitter_coeff");
            if (!(e.flow_m3s.value_or(0.0) >= 0.0) || !(e.emitter_coeff.value_or(0.0) >= 0.0))
                throw PlantError(indexed("leaks", i, "flow_m3s"), "must be >= 0");
            if (!(e.opening_s >= 0.0))
                throw PlantError(indexed("leaks", i, "opening_s"), "must be >= 0");
            s.points.push_back({node_of(*e.position_m), 0, 0.0, 0.0, 0.0});
            run.point = s.points.size() - 1;
            t.requested_position_m = *e.position_m;
        }
        t.valve = run.valve;
        t.node = s.points[run.point].node;
        t.position_m = static_cast<double>(t.node) * g.dz_m;
        s.leaks.push_back(run);
        s.truth.leaks.push_back(t);
    }
    for (LeakPoint& p : s.points) {
        auto it = std::find(s.leak_nodes.begin(), s.leak_nodes.end(), p.node);
        if (it == s.leak_nodes.end()) it = s.leak_nodes.insert(s.leak_nodes.end(), p.node);
        p.slot = static_cast<std::size_t>(it - s.leak_nodes.begin());
    }
    s.node_coeff.assign(s.leak_nodes.size(), 0.0);
    s.truth.friction_before_set_point.assign(s.has_pump ? s.pump.size() : 0,
                                             std::numeric_limits<double>::quiet_NaN());
    s.truth.valve_opening.assign(s.valves.size(), 0.0);
    s.truth.valve_flow_m3s.assign(s.valves.size(), 0.0);

    // The water's temperature and, with a profile, the viscosity of the initial state.
    for (std::size_t i = 0; i < s.temperature_profile.size(); ++i) {
        const TemperaturePoint& p = s.temperature_profile[i];
        if (!(p.t_s >= 0.0) || !std::isfinite(p.t_s))
            throw PlantError(indexed("temperature", i, "t_s"), "must be a finite number >= 0");
        if (i > 0 && !(p.t_s > s.temperature_profile[i - 1].t_s))
            throw PlantError(indexed("temperature", i, "t_s"), "the profile's times must increase");
        if (!(p.celsius >= min_water_temperature_c && p.celsius <= max_water_temperature_c))
            throw PlantError(indexed("temperature", i, "celsius"),
                             "must lie in [0, 100] °C (liquid water)");
    }
    s.temperature_c = c.fluid_temperature_c;
    s.viscosity_m2s = c.pipe.kinematic_viscosity_m2s;
    if (!s.temperature_profile.empty()) s.update_temperature(0.0);

    // The steady state of the first speed, leaks closed.
    const detail::SteadyState ss = detail::steady_state(c, g, s.friction, s.speed);
    s.h.resize(n + 1);
    s.ql.assign(n + 1, ss.q_m3s);
    s.qr.assign(n + 1, ss.q_m3s);
    s.cp_out.assign(n + 1, 0.0);
    s.cn_out.assign(n + 1, 0.0);
    for (std::size_t i = 0; i <= n; ++i)
        s.h[i] = ss.h_in_m - static_cast<double>(i) * ss.reach_loss_m;
    if (c.downstream.kind == DownstreamSpec::Kind::valve) {
        const double dh = s.h[n] - c.downstream.downstream_head_m;
        if (c.downstream.closure.law != ClosureSpec::Law::linear_flow) {
            if (!(dh > 0.0))
                throw PlantError("plant.downstream.downstream_head_m",
                                 "the valve needs a positive head difference in the initial state");
            s.valve_cv = ss.q_m3s / std::sqrt(dh);
        }
    }

    for (std::size_t ch = 0; ch < channel_count; ++ch)
        s.instruments.emplace_back(c.sensors.channels[ch], c.sensors, static_cast<Channel>(ch),
                                   scenario.faults, scenario.seed, g.dt_s);
    for (std::size_t i = 0; i < temperature_count; ++i) {
        if (!c.sensors.temperatures[i]) continue;
        s.temperature_slot[i] = static_cast<int>(s.instruments.size());
        s.instruments.push_back(Instrument::temperature(*c.sensors.temperatures[i], c.sensors, i,
                                                        scenario.seed, g.dt_s));
    }
    // As step() forms it, from the friction term, so that a steady state reports one value.
    s.mean_friction = ss.q_m3s != 0.0 ? std::abs(s.friction.term(ss.q_m3s) / (ss.q_m3s * ss.q_m3s))
                                      : s.friction.factor(0.0);
    s.update_truth(0.0);
    const double level_speed = s.has_pump ? s.speed : 1.0;
    s.instruments[0].start(s.truth.q_in_m3s, level_speed);
    s.instruments[1].start(s.truth.q_out_m3s, level_speed);
    s.instruments[2].start(s.truth.h_in_m, level_speed);
    s.instruments[3].start(s.truth.h_out_m, level_speed);
    for (const int slot : s.temperature_slot)
        if (slot >= 0)
            s.instruments[static_cast<std::size_t>(slot)].start(s.temperature_c, level_speed);
    for (std::size_t ch = 0; ch < channel_count; ++ch)
        s.truth.fault[ch] = s.instruments[ch].fault();
}

Plant::~Plant() = default;
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;

void Plant::State::update_temperature(double t) noexcept {
    // Piecewise linear between the profile's points, held beyond its ends.
    const auto& p = temperature_profile;
    while (temperature_segment + 1 < p.size() && p[temperature_segment + 1].t_s <= t)
        ++temperature_segment;
    const TemperaturePoint& a = p[temperature_segment];
    if (temperature_segment + 1 == p.size() || t <= a.t_s) {
        temperature_c = a.celsius;
    } else {
        const TemperaturePoint& b = p[temperature_segment + 1];
        temperature_c = a.celsius + (b.celsius - a.celsius) * (t - a.t_s) / (b.t_s - a.t_s);
    }
    // The law costs a pow: evaluated when the temperature has moved by more than 1e-5 °C
    // (ν then within 3e-7 relative of the law's, f within 1e-7).
    if (!(std::abs(temperature_c - viscosity_temperature_c) <= 1e-5)) {
        viscosity_temperature_c = temperature_c;
        viscosity_m2s = water_kinematic_viscosity_m2s(temperature_c);
        friction.set_viscosity(viscosity_m2s);
    }
}

void Plant::State::apply_events(double t) noexcept {
    const double eps = 1e-9 * g.dt_s;
    if (!temperature_profile.empty()) update_temperature(t);
    while (has_pump && next_pump < pump.size() && pump[next_pump].t_s <= t + eps) {
        truth.friction_before_set_point[next_pump] = mean_friction;
        speed_target = pump[next_pump++].speed;
    }
    for (std::size_t i = 0; i < leaks.size(); ++i) {
        LeakTruth& lt = truth.leaks[i];
        if (lt.started || leaks[i].event.t_s > t + eps) continue;
        const LeakRun& run = leaks[i];
        const double head = std::max(h[points[run.point].node], 0.0);  // just before it opens
        lt.started = true;
        lt.friction_before = mean_friction;
        if (run.valve >= 0) {
            auto& v = valves[static_cast<std::size_t>(run.valve)];
            v.setpoint = std::clamp(run.event.open_percent / 100.0, 0.0, 1.0);
            lt.coefficient = points[run.point].coeff * v.setpoint;
        } else {
            const double c = run.event.emitter_coeff
                                 ? *run.event.emitter_coeff
                                 : (head > 0.0 ? *run.event.flow_m3s / std::sqrt(head) : 0.0);
            points[run.point].coeff = c;
            lt.coefficient = c;
        }
        lt.nominal_flow_m3s = lt.coefficient * std::sqrt(head);
    }
    // Openings: leak ramps, valve actuators.
    for (std::size_t i = 0; i < leaks.size(); ++i) {
        const LeakRun& run = leaks[i];
        if (run.valve >= 0 || !truth.leaks[i].started) continue;
        const double ramp = run.event.opening_s;
        points[run.point].opening =
            ramp > 0.0 ? std::clamp((t - run.event.t_s) / ramp, 0.0, 1.0) : 1.0;
    }
    for (ValveRun& v : valves) {
        double& pos = points[v.point].opening;
        pos += std::clamp(v.setpoint - pos, -v.max_move, v.max_move);
    }
    if (has_pump) speed += std::clamp(speed_target - speed, -speed_step, speed_step);
}

void Plant::State::step() noexcept {
    const double t = time_at(k + 1);
    apply_events(t);

    const std::size_t n = static_cast<std::size_t>(g.reaches);
    const double ca = g.ca;
    const double kf = g.kf;
    double* hp = h.data();
    double* qlp = ql.data();
    double* qrp = qr.data();
    double* cpo = cp_out.data();
    double* cno = cn_out.data();

    // Characteristic invariants leaving every node, friction at the node's own flow (the foot
    // of each characteristic): (5) and (6) with all right-hand values at the previous step.
    // The flow-weighted mean friction of the truth comes along: f·|Q| = term/|Q|.
    // The table's scale for the viscosity (1 without a temperature profile) is folded into
    // the constants: one multiplication per step, not per reach.
    const double scale = friction.term_scale();
    const double kfs = kf * scale;
    double fq = 0.0;
    double qsum = 0.0;
    for (std::size_t i = 0; i <= n; ++i) {
        const double q = qrp[i];
        const double term = friction.term_unscaled(q);
        const double fr = kfs * term;
        cpo[i] = q + ca * hp[i] - fr;
        cno[i] = q - ca * hp[i] - fr;
        if (i < n && q != 0.0) {
            fq += std::abs(term / q);
            qsum += std::abs(q);
        }
    }
    mean_friction = qsum > 0.0 ? fq * scale / qsum : friction.factor(0.0);
    for (std::size_t j : leak_nodes)  // C− leaves a leak node on its upstream side
        cno[j] = qlp[j] - ca * hp[j] - kfs * friction.term_unscaled(qlp[j]);

    // Interior nodes: both characteristics.
    const double inv2ca = 0.5 / ca;
    for (std::size_t i = 1; i < n; ++i) {
        const double cp = cpo[i - 1];
        const double cn = cno[i + 1];
        hp[i] = (cp - cn) * inv2ca;
        qlp[i] = qrp[i] = 0.5 * (cp + cn);
    }
    // Leak nodes: the orifices' flows leave between the two sides.
    for (double& c : node_coeff)
        c = 0.0;
    for (const LeakPoint& p : points)
        node_coeff[p.slot] += p.coeff * p.opening;
    for (std::size_t slot = 0; slot < leak_nodes.size(); ++slot) {
        const std::size_t j = leak_nodes[slot];
        const double cp = cpo[j - 1];
        const double cn = cno[j + 1];
        const auto sol = detail::solve_leak_node(cp, cn, ca, node_coeff[slot]);
        hp[j] = sol.h;
        qlp[j] = cp - ca * sol.h;
        qrp[j] = cn + ca * sol.h;
    }
    for (LeakPoint& p : points)
        p.flow = p.coeff * p.opening * std::sqrt(std::max(hp[p.node], 0.0));

    // Upstream boundary, C− from node 1.
    const double cn1 = cno[1];
    if (has_pump) {
        const PumpSpec& pu = cfg.upstream.pump;
        const auto sol = detail::solve_pump(cn1, ca, pu.suction_head_m, pu.shutoff_head_m,
                                            pu.linear_coeff, pu.quadratic_coeff, speed);
        qlp[0] = qrp[0] = sol.q;
        hp[0] = sol.h;
    } else {
        hp[0] = cfg.upstream.head_m;
        qlp[0] = qrp[0] = cn1 + ca * hp[0];
    }

    // Downstream boundary, C+ from node N−1.
    const double cpn = cpo[n - 1];
    const DownstreamSpec& d = cfg.downstream;
    double qn = 0.0;
    switch (d.kind) {
        case DownstreamSpec::Kind::outlet:
            qn = detail::solve_outlet_flow(cpn, ca, d.tank_head_m, d.loss_coeff);
            break;
        case DownstreamSpec::Kind::demand:
            qn = d.flow_m3s;
            break;
        case DownstreamSpec::Kind::valve: {
            const ClosureSpec& cl = d.closure;
            const double x = cl.law == ClosureSpec::Law::none ? 0.0
                             : cl.duration_s > 0.0            ? (t - cl.t_s) / cl.duration_s
                                                   : (t + 1e-9 * g.dt_s >= cl.t_s ? 1.0 : 0.0);
            const double remaining = 1.0 - std::clamp(x, 0.0, 1.0);
            if (cl.law == ClosureSpec::Law::linear_flow) {
                qn = d.flow_m3s * remaining;
            } else {
                const double tau =
                    std::pow(remaining, cl.law == ClosureSpec::Law::orifice ? cl.exponent : 1.0);
                const double cv = valve_cv * tau;
                qn = cv > 0.0
                         ? detail::solve_outlet_flow(cpn, ca, d.downstream_head_m, 1.0 / (cv * cv))
                         : 0.0;
            }
            break;
        }
    }
    qlp[n] = qrp[n] = qn;
    hp[n] = (cpn - qn) / ca;

    ++k;
    update_truth(t);
    const double level_speed = has_pump ? speed : 1.0;
    instruments[0].step(t, truth.q_in_m3s, level_speed);
    instruments[1].step(t, truth.q_out_m3s, level_speed);
    instruments[2].step(t, truth.h_in_m, level_speed);
    instruments[3].step(t, truth.h_out_m, level_speed);
    for (const int slot : temperature_slot)
        if (slot >= 0)
            instruments[static_cast<std::size_t>(slot)].step(t, temperature_c, level_speed);
    for (std::size_t ch = 0; ch < channel_count; ++ch)
        truth.fault[ch] = instruments[ch].fault();
}

void Plant::State::update_truth(double t) noexcept {
    const std::size_t n = static_cast<std::size_t>(g.reaches);
    truth.t_s = t;
    truth.q_in_m3s = qr[0];
    truth.q_out_m3s = ql[n];
    truth.h_in_m = h[0];
    truth.h_out_m = h[n];
    truth.pump_speed = has_pump ? speed : 0.0;
    truth.mean_friction = mean_friction;
    truth.temperature_c = temperature_c;
    truth.kinematic_viscosity_m2s = viscosity_m2s;
    double total = 0.0;
    for (const LeakPoint& p : points)
        total += p.flow;
    truth.leak_flow_m3s = total;
    for (std::size_t i = 0; i < valves.size(); ++i) {
        truth.valve_opening[i] = points[valves[i].point].opening;
        truth.valve_flow_m3s[i] = points[valves[i].point].flow;
    }
    for (std::size_t i = 0; i < leaks.size(); ++i) {
        LeakTruth& lt = truth.leaks[i];
        const LeakPoint& p = points[leaks[i].point];
        lt.opening = p.opening;
        lt.flow_m3s = p.flow;
        lt.full_flow_m3s = lt.coefficient * std::sqrt(std::max(h[p.node], 0.0));
    }
}

void Plant::advance(double dt_s) noexcept {
    State& s = *s_;
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
    s.target_s += dt_s;
    // Whole steps up to the requested time; the tolerance absorbs the rounding of t/Δt.
    const auto last = static_cast<std::int64_t>(std::floor(s.target_s / s.g.dt_s + 1e-9));
    while (s.k < last)
        s.step();
}

void Plant::advance_to(double t_s) noexcept {
    State& s = *s_;
    if (!(t_s > s.target_s) || !std::isfinite(t_s)) return;
    s.target_s = t_s;
    const auto last = static_cast<std::int64_t>(std::floor(s.target_s / s.g.dt_s + 1e-9));
    while (s.k < last)
        s.step();
}

double Plant::time_s() const noexcept {
    return s_->time_at(s_->k);
}

SensorFrame Plant::sensors() const noexcept {
    SensorFrame f;
    f.t_s = time_s();
    for (std::size_t ch = 0; ch < channel_count; ++ch) {
        const auto& in = s_->instruments[ch];
        const detail::EncodedValue e = in.encode();
        f.measured[ch] = in.measured();
        f.current_ma[ch] = e.current_ma;
        f.volts[ch] = e.volts;
        f.counts[ch] = e.counts;
    }
    // The temperature transmitters; NaN where the plant has none.
    for (std::size_t i = 0; i < temperature_count; ++i) {
        const int slot = s_->temperature_slot[i];
        if (slot < 0) {
            f.temperature_measured_c[i] = f.temperature_current_ma[i] =
                std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        const auto& in = s_->instruments[static_cast<std::size_t>(slot)];
        f.temperatures = true;
        f.temperature_measured_c[i] = in.measured();
        f.temperature_current_ma[i] = in.encode().current_ma;
    }
    return f;
}

const Truth& Plant::truth() const noexcept {
    return s_->truth;
}

void Plant::command_valve(std::size_t valve, double open_percent) noexcept {
    if (valve >= s_->valves.size() || std::isnan(open_percent)) return;
    s_->valves[valve].setpoint = std::clamp(open_percent / 100.0, 0.0, 1.0);
}

std::optional<std::size_t> Plant::valve_index(std::string_view name) const {
    const auto& v = s_->cfg.valves;
    for (std::size_t i = 0; i < v.size(); ++i)
        if (v[i].name == name) return i;
    return std::nullopt;
}

std::size_t Plant::valve_count() const noexcept {
    return s_->valves.size();
}
int Plant::reaches() const noexcept {
    return s_->g.reaches;
}
double Plant::step_s() const noexcept {
    return s_->g.dt_s;
}
double Plant::reach_length_m() const noexcept {
    return s_->g.dz_m;
}
double Plant::wave_speed_ms() const noexcept {
    return s_->g.wave_speed_ms;
}
std::span<const double> Plant::heads() const noexcept {
    return s_->h;
}
std::span<const double> Plant::flows() const noexcept {
    return s_->ql;
}
double Plant::friction_factor(double q_m3s) const noexcept {
    return s_->friction.factor(q_m3s);
}
double Plant::friction_term(double q_m3s) const noexcept {
    return s_->friction.term(q_m3s);
}
const PlantConfig& Plant::config() const noexcept {
    return s_->cfg;
}

}  // namespace leakd::plant
