#pragma once
// Shared set-ups of the plant tests: TSNet's reference case, the prototype, CSV traces.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "leakd/plant/plant.hpp"

namespace leakd::plant::test {

/// TSNet's setup (shared/reference/tsnet/README.md): reservoir 5 m → 85 m, D 0.0635 m,
/// b 360 m/s, constant f 0.021, g 9.8, 51 reaches, the steady flow 4.59998 L/s.
inline PlantConfig tsnet_config() {
    PlantConfig c;
    c.pipe.wave_speed_ms = 360.0;
    c.pipe.gravity_ms2 = 9.8;
    c.reaches = 51;
    c.friction.model = FrictionSpec::Model::constant;
    c.friction.f = 0.021;
    c.upstream.kind = UpstreamSpec::Kind::reservoir;
    c.upstream.head_m = 5.0;
    c.downstream.kind = DownstreamSpec::Kind::valve;
    c.downstream.flow_m3s = 4.59998e-3;
    c.downstream.downstream_head_m = 0.0;
    return c;
}

/// The prototype's plant with the three leak valves of config/prototype.yaml.
inline PlantConfig prototype_config() {
    PlantConfig c;
    c.valves = {
        {"V-1", 20.0, 30.0, 5.0e-5}, {"V-2", 42.0, 30.0, 5.0e-5}, {"V-3", 64.5, 30.0, 5.0e-5}};
    return c;
}

/// Instruments without noise, for tests of the physics through the sensors.
inline void silence(PlantConfig& c) {
    for (auto& s : c.sensors.channels)
        s.noise_std = s.slow_noise_std = 0.0;
}

inline double area(const PlantConfig& c) {
    return std::numbers::pi * c.pipe.diameter_m * c.pipe.diameter_m / 4.0;
}

struct TraceRow {
    double t_s, h_in_m, h_out_m, q_in_m3s, q_out_m3s;
};

/// A TSNet trace: t_s,h_in_m,h_out_m,q_in_m3s,q_out_m3s.
inline std::vector<TraceRow> load_trace(const std::string& name) {
    const std::string path = std::string(LEAKD_TSNET_DIR) + "/" + name;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::string line;
    std::getline(in, line);
    std::vector<TraceRow> rows;
    while (std::getline(in, line)) {
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream s(line);
        TraceRow r{};
        if (s >> r.t_s >> r.h_in_m >> r.h_out_m >> r.q_in_m3s >> r.q_out_m3s) rows.push_back(r);
    }
    return rows;
}

}  // namespace leakd::plant::test
