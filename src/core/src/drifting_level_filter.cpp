#include "leakd/core/drifting_level_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace leakd::core {

DriftingLevelFilter::DriftingLevelFilter(const LevelFilterParams& p, double sample_period_s)
    : p_(p),
      batch_samples_(std::max<std::size_t>(
          2, static_cast<std::size_t>(std::llround(p.batch_s / sample_period_s)))) {}

void DriftingLevelFilter::add(double t_s, double value, double covariate) {
    sum_ += value;
    sum_t_ += t_s;
    sum_x_ += covariate;
    if (++n_ >= batch_samples_) close_batch();
}

void DriftingLevelFilter::add_batch(double t_s, double value, double covariate) {
    close_batch(t_s, value, covariate);
}

void DriftingLevelFilter::interrupt() {
    if (2 * n_ >= batch_samples_) {
        close_batch();
    } else {
        sum_ = sum_t_ = sum_x_ = 0.0;
        n_ = 0;
    }
}

void DriftingLevelFilter::clear() {
    *this = DriftingLevelFilter(p_, p_.batch_s / static_cast<double>(batch_samples_));
}

double DriftingLevelFilter::q_of(std::size_t k) const {
    const double m = memories[k];
    return m > 0.0 ? r_ / (p_.batch_s * m * m) : 0.0;
}

double DriftingLevelFilter::qs_of(std::size_t k) const {
    const double m = trend_memories[k - memories.size()];
    return r_ / (p_.batch_s * p_.batch_s * p_.batch_s * m * m * m * m);
}

void DriftingLevelFilter::close_batch() {
    const double n = static_cast<double>(n_);
    const double y = sum_ / n, t = sum_t_ / n, covariate = sum_x_ / n;
    sum_ = sum_t_ = sum_x_ = 0.0;
    n_ = 0;
    close_batch(t, y, covariate);
}

void DriftingLevelFilter::close_batch(double t, double y, double covariate) {
    history_[batches_ % history_size] = {t, y, covariate};

    // R: half the mean square change two batches apart, once there are such changes; before,
    // the spread of the batch values so far.
    ++batches_;
    const double d = y - mean_;
    mean_ += d / static_cast<double>(batches_);
    m2_ += d * (y - mean_);
    if (batches_ > 2) {
        const double c = y - ring_[(batches_ - 3) % ring_.size()];
        ++n_v2_;
        const double w =
            std::max(p_.batch_s / p_.time_constant_s, 1.0 / static_cast<double>(n_v2_));
        v2_ += w * (c * c - v2_);
    }
    ring_[(batches_ - 1) % ring_.size()] = y;
    if (n_v2_ >= 2) {
        r_ = 0.5 * v2_;
    } else if (batches_ >= 2) {
        r_ = m2_ / static_cast<double>(batches_ - 1);
    }

    const double dt = batches_ == 1 ? 0.0 : std::max(0.0, t - t_last_);
    t_last_ = t;
    {
        // S_tt of the batch times, forgotten as the likelihoods are (weighted Welford).
        const double decay = std::exp(-dt / p_.time_constant_s);
        t_weight_ = t_weight_ * decay + 1.0;
        const double d_t = t - t_mean_;
        t_mean_ += d_t / t_weight_;
        t_m2_ = t_m2_ * decay + d_t * (t - t_mean_);
    }
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double r = std::max(r_, 1e-30);
    if (batches_ == 1) {
        // The first batch: its value, with a variance that the second batch replaces.
        y_first_ = y;
        for (Candidate& c : c_)
            c = {.x = y, .pxx = inf};
        average();
        return;
    }
    const double wl = std::max(p_.batch_s / p_.time_constant_s,
                               1.0 / static_cast<double>(std::max<std::size_t>(1, batches_ - 2)));
    for (std::size_t k = 0; k < used_models(); ++k) {
        Candidate& c = c_[k];
        const bool trend = k >= memories.size();
        if (!std::isfinite(c.pxx)) {
            // The second batch: a random walk starts from the two batches' mean, a trend from
            // the line through them (no prediction to score yet).
            if (trend && dt > 0.0) {
                c = {.x = y,
                     .s = (y - y_first_) / dt,
                     .pxx = 1.0,
                     .pxs = 1.0 / dt,
                     .pss = 2.0 / (dt * dt)};
            } else {
                c = {.x = 0.5 * (c.x + y), .pxx = 0.5};
            }
            continue;
        }
        // The prediction over dt (a trend's process noise is that of an integrated random
        // walk: q_s·[dt³/3, dt²/2; dt²/2, dt]). The covariances are in units of R (every
        // model's process noise is a multiple of R), so that they follow R as it is learnt:
        // built on the first batches' R alone, a model's slope variance kept that R's luck
        // (docs/algorithm.md, "Learning: the level's drift").
        double x = c.x, pxx = c.pxx, pxs = c.pxs, pss = c.pss;
        if (trend) {
            const double qs = qs_of(k) / r;
            x += c.s * dt;
            pxx += dt * (2.0 * pxs + dt * pss) + qs * dt * dt * dt / 3.0;
            pxs += dt * pss + qs * dt * dt / 2.0;
            pss += qs * dt;
        } else {
            pxx += q_of(k) / r * dt;
        }
        // Innovation and its log-likelihood, exponentially forgotten.
        const double sv = pxx + 1.0;
        const double nu = y - x;
        c.ll += wl * (-0.5 * (std::log(sv * r) + nu * nu / (sv * r)) - c.ll);
        const double kx = pxx / sv, ks = pxs / sv;
        c.x = x + kx * nu;
        c.s = trend ? c.s + ks * nu : 0.0;
        c.pxx = pxx - kx * pxx;
        c.pxs = trend ? pxs - kx * pxs : 0.0;
        c.pss = trend ? pss - ks * pxs : 0.0;
    }
    average();
}

void DriftingLevelFilter::average() {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (batches_ == 0) {
        forecast_ = {nan};
        return;
    }
    if (batches_ == 1) {
        forecast_ = {.level = c_[0].x,
                     .c0 = r_ > 0.0 ? r_ : std::numeric_limits<double>::infinity(),
                     .slope_resolution = std::numeric_limits<double>::infinity()};
        best_ = 0;
        trend_weight_ = 0.0;
        return;
    }
    // Weights ∝ exp(Σ log-likelihoods): the mean log-likelihood times the innovations behind
    // it (at most the time constant's worth). Equal weights before the first innovation.
    const std::size_t m = used_models();
    const double innovations =
        batches_ > 2 ? std::min(static_cast<double>(batches_ - 2), p_.time_constant_s / p_.batch_s)
                     : 0.0;
    best_ = 0;
    for (std::size_t k = 1; k < m; ++k)
        if (c_[k].ll > c_[best_].ll) best_ = k;
    std::array<double, models> w{};
    double total = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
        w[k] = std::exp(innovations * (c_[k].ll - c_[best_].ll));
        total += w[k];
    }
    LevelForecast f{};
    trend_weight_ = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
        w[k] /= total;
        f.level += w[k] * c_[k].x;
        f.slope += w[k] * c_[k].s;
        if (k >= memories.size()) trend_weight_ += w[k];
    }
    for (std::size_t k = 0; k < m; ++k) {
        const Candidate& c = c_[k];
        const bool trend = k >= memories.size();
        const double dx = c.x - f.level, ds = c.s - f.slope;
        f.c0 += w[k] * (r_ * c.pxx + dx * dx);
        f.c1 += w[k] * (r_ * 2.0 * c.pxs + (trend ? 0.0 : q_of(k)) + 2.0 * dx * ds);
        f.c2 += w[k] * (r_ * c.pss + ds * ds);
        f.c3 += w[k] * (trend ? qs_of(k) / 3.0 : 0.0);
    }
    f.slope_resolution = t_m2_ > 0.0 ? r_ / t_m2_ : std::numeric_limits<double>::infinity();
    forecast_ = f;
}

double DriftingLevelFilter::variance(double t_s) const {
    if (batches_ == 0) return std::numeric_limits<double>::infinity();
    return forecast_.variance(std::max(0.0, t_s - t_last_));
}

}  // namespace leakd::core
