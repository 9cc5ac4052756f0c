#include "leakd/sim/threshold_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace leakd::sim {

void ThresholdTuner::add(const core::Estimate& e) {
    if (e.state == core::EngineState::monitoring && std::isfinite(e.phi)) phi_.push_back(e.phi);
}

double ThresholdTuner::mean() const {
    if (phi_.empty()) return NAN;
    double s = 0;
    for (double v : phi_)
        s += v;
    return s / static_cast<double>(phi_.size());
}

double ThresholdTuner::stddev() const {
    if (phi_.size() < 2) return NAN;
    const double m = mean();
    double s = 0;
    for (double v : phi_)
        s += (v - m) * (v - m);
    return std::sqrt(s / static_cast<double>(phi_.size() - 1));
}

double ThresholdTuner::min() const {
    return phi_.empty() ? NAN : *std::min_element(phi_.begin(), phi_.end());
}
double ThresholdTuner::max() const {
    return phi_.empty() ? NAN : *std::max_element(phi_.begin(), phi_.end());
}

double ThresholdTuner::recommend(const TuningOptions& o) const {
    if (phi_.size() < 2) return NAN;
    const double excursion = std::max(0.0, -min());
    return -std::max(o.sigmas * stddev(), o.margin * excursion);
}

std::string ThresholdTuner::snippet(const TuningOptions& o, const std::string& source,
                                    double current_threshold) const {
    std::ostringstream s;
    char line[256];
    s << "# leaksim tune: " << phi_.size() << " leak-free samples in MONITORING from " << source
      << "\n";
    std::snprintf(line, sizeof line, "# Phi (m3/s)^2: mean %.3e, std %.3e, min %.3e, max %.3e\n",
                  mean(), stddev(), min(), max());
    s << line;
    const double a = recommend(o);
    std::snprintf(line, sizeof line,
                  "# a = -max(%g x std, %g x deepest dip below 0) = %.3e (configured now: %.3e)\n",
                  o.sigmas, o.margin, a, current_threshold);
    s << line;
    std::snprintf(line, sizeof line, "detector:\n  correlation:\n    threshold: %.2e\n", a);
    s << line;
    return s.str();
}

}  // namespace leakd::sim
