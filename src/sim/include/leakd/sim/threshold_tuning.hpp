#pragma once
// `leaksim tune`: the threshold a from the spread of Φ in leak-free operation (tuning
// guideline 1 of the paper: |a| larger than the standard deviation of Φ), with a margin over
// the lowest Φ seen, printed as a YAML snippet for the configuration.

#include <cstddef>
#include <string>
#include <vector>

#include "leakd/core/estimate.hpp"

namespace leakd::sim {

struct TuningOptions {
    double sigmas = 6.0;  ///< |a| at least this many standard deviations of Φ
    double margin = 2.0;  ///< and at least this factor times the deepest excursion below 0
};

class ThresholdTuner {
  public:
    /// Φ of samples in MONITORING only (start-up and faults are left out).
    void add(const core::Estimate& e);

    [[nodiscard]] std::size_t samples() const { return phi_.size(); }
    [[nodiscard]] double mean() const;
    [[nodiscard]] double stddev() const;
    [[nodiscard]] double min() const;
    [[nodiscard]] double max() const;
    /// The recommended a (negative); NaN without samples.
    [[nodiscard]] double recommend(const TuningOptions& o) const;
    /// The YAML snippet with the statistics as comments. `source` names the data.
    [[nodiscard]] std::string snippet(const TuningOptions& o, const std::string& source,
                                      double current_threshold) const;

  private:
    std::vector<double> phi_;
};

}  // namespace leakd::sim
