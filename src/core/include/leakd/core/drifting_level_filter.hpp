#pragma once
// A level that drifts slowly, learnt from leak-free data (docs/algorithm.md, "Learning: the
// level's drift"): the friction law's level (the mean of f/shape(Re) over batch_s of steady
// samples) and the meters' differential offset (of Qin − Qout) each have one. One measurement per
// batch, y_b = x(t_b) + v, var(v) = R; R is learnt from the mean square change of the
// measurements two batches apart (beyond the noise's correlation). Two families of models of x:
//   - a random walk, x(t_b) = x(t_{b−1}) + w, var(w) = q·(t_b − t_{b−1}), q = R/(T·M²) for a
//     grid of memories M = ∞ … 4 batches;
//   - with `trend`, a level with a slope that is itself a random walk (an integrated random
//     walk: the water warming or cooling over the day), slope noise q_s = R/(T³·M⁴), M = 64 … 8.
// Kalman filters for every model run side by side on the same measurements; each one's one-step
// predictions are scored by their log-likelihood over the learning time constant (a predictive
// score: a model pays for the slope it has to learn). The level in use is the average of the
// models weighted by their likelihoods (Bayesian model averaging), and so is its uncertainty,
// which includes the models' disagreement: when the data cannot tell a drift from noise the
// interval says so. After the data, the level is extrapolated along the slope and its
// variance grows as the models predict (variance_at()). Allocation-free.

#include <array>
#include <cstddef>
#include <limits>

namespace leakd::core {

struct LevelFilterParams {
    double batch_s = 60.0;            ///< steady time behind one measurement
    double time_constant_s = 3600.0;  ///< memory of the likelihoods and of R
    bool trend = false;               ///< the integrated-random-walk models too
};

/// The level's prediction dt seconds after its data: mean = level + slope·dt,
/// variance = c0 + c1·dt + c2·dt² + c3·dt³.
struct LevelForecast {
    double level = 0.0, slope = 0.0;
    double c0 = 0.0, c1 = 0.0, c2 = 0.0, c3 = 0.0;
    /// The variance of a straight line's slope fitted to the batches behind the level, R/S_tt
    /// (over the same forgotten window): the slopes these data cannot tell from none, whatever
    /// weight the models give the trend.
    double slope_resolution = 0.0;
    [[nodiscard]] double mean(double dt) const { return level + slope * dt; }
    [[nodiscard]] double variance(double dt) const { return c0 + dt * (c1 + dt * (c2 + dt * c3)); }
    /// The mean square error of `level` held unchanged: the variance and the slope's bias.
    [[nodiscard]] double frozen_variance(double dt) const {
        return variance(dt) + slope * slope * dt * dt;
    }
};

class DriftingLevelFilter {
  public:
    /// Memories of the random-walk models, in batches; 0 stands for ∞ (q = 0).
    static constexpr std::array<double, 7> memories{0.0, 128.0, 64.0, 32.0, 16.0, 8.0, 4.0};
    /// Memories of the trend models' slopes, in batches.
    static constexpr std::array<double, 4> trend_memories{64.0, 32.0, 16.0, 8.0};
    static constexpr std::size_t models = memories.size() + trend_memories.size();

    DriftingLevelFilter(const LevelFilterParams& p, double sample_period_s);

    /// One steady sample's normalised friction at time t_s, and a covariate of it (the log of
    /// its Reynolds number: the batches keep their mean, for the law's exponent).
    void add(double t_s, double value, double covariate = 0.0);
    /// A batch already formed (mean time, value and covariate): what `add` closes.
    void add_batch(double t_s, double value, double covariate);
    /// A sample that is not steady: the open batch is closed when at least half full, else
    /// dropped.
    void interrupt();
    void clear();

    [[nodiscard]] bool valid() const { return batches_ > 0; }
    /// The level at the last batch's time (NaN before the first batch).
    [[nodiscard]] double level() const { return forecast_.level; }
    /// The variance of the level extrapolated to t_s (it grows after the data).
    [[nodiscard]] double variance(double t_s) const;
    /// The prediction after the data, for a frozen copy (LearntState).
    [[nodiscard]] const LevelForecast& forecast() const { return forecast_; }
    /// The likeliest model: its random walk's drift q (per second; 0 for a trend model), its
    /// memory in batches (0: ∞; a trend model's slope memory, negative) and R.
    [[nodiscard]] double drift() const { return best_ < memories.size() ? q_of(best_) : 0.0; }
    [[nodiscard]] double memory_batches() const {
        return best_ < memories.size() ? memories[best_] : -trend_memories[best_ - memories.size()];
    }
    /// Weight of the trend models, 0–1.
    [[nodiscard]] double trend_weight() const { return trend_weight_; }
    [[nodiscard]] double noise() const { return r_; }
    [[nodiscard]] std::size_t batches() const { return batches_; }
    /// Time of the last batch's data.
    [[nodiscard]] double last_time() const { return t_last_; }

    /// A closed batch: its mean time, value and covariate.
    struct Batch {
        double t_s = 0.0, value = 0.0, covariate = 0.0;
    };
    /// The last `history_size` batches are kept (a ring), oldest first through batch(i).
    static constexpr std::size_t history_size = 256;
    [[nodiscard]] std::size_t history() const { return std::min(batches_, history_size); }
    [[nodiscard]] const Batch& batch(std::size_t i) const {
        return history_[(batches_ - history() + i) % history_size];
    }

  private:
    struct Candidate {
        double x = 0.0, s = 0.0;                 ///< level and slope (per second)
        double pxx = 0.0, pxs = 0.0, pss = 0.0;  ///< their covariance; pxx = ∞ before data
        double ll = 0.0;                         ///< mean log-likelihood (forgotten)
    };
    LevelFilterParams p_;
    std::size_t batch_samples_;
    double sum_ = 0.0, sum_t_ = 0.0, sum_x_ = 0.0;
    std::size_t n_ = 0;
    std::array<Batch, history_size> history_{};
    std::array<double, 3> ring_{};  ///< the last batch values, for the lag-2 change
    std::size_t batches_ = 0;
    double t_last_ = 0.0;
    double v2_ = 0.0;  ///< EW mean of (y_b − y_{b−2})²
    std::size_t n_v2_ = 0;
    double mean_ = 0.0, m2_ = 0.0;  ///< of the batch values (Welford), for R before v2
    double r_ = 0.0;
    std::array<Candidate, models> c_{};
    std::size_t best_ = 0;
    double y_first_ = 0.0;  ///< the first batch (a trend model's slope needs two)
    /// The batch times' forgotten weight, mean and sum of squared deviations (S_tt).
    double t_weight_ = 0.0, t_mean_ = 0.0, t_m2_ = 0.0;
    LevelForecast forecast_{std::numeric_limits<double>::quiet_NaN()};
    double trend_weight_ = 0.0;

    void close_batch();
    void close_batch(double t, double y, double covariate);
    void average();
    [[nodiscard]] std::size_t used_models() const { return p_.trend ? models : memories.size(); }
    [[nodiscard]] double q_of(std::size_t k) const;   ///< random walk k's q
    [[nodiscard]] double qs_of(std::size_t k) const;  ///< trend model k's slope noise
};

}  // namespace leakd::core
