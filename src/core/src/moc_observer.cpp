#include "leakd/core/moc_observer.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace leakd::core {

MocObserver::MocObserver(const DerivedPipe& pipe)
    : pipe_(pipe),
      n_(pipe.reaches),
      m_(std::max(1, pipe.substeps)),
      q_(static_cast<std::size_t>(pipe.reaches) + 1, 0.0),
      h_(static_cast<std::size_t>(pipe.reaches) + 1, 0.0),
      q_next_(q_.size(), 0.0),
      h_next_(h_.size(), 0.0),
      q_base_(q_.size(), 0.0),
      h_base_(h_.size(), 0.0) {
    if (n_ < 2) throw ParameterError("detector.reaches", "the observer needs at least 2 reaches");
}

double MocObserver::steady_flow(double h_in, double h_out, const FrictionLaw& law) const {
    // Darcy–Weisbach over the whole length: Hin − Hout = f·Z·Q|Q| / (2·g·D·A²).
    const double dh = h_in - h_out;
    const double k =
        2.0 * pipe_.gravity_ms2 * pipe_.diameter_m * pipe_.area_m2 * pipe_.area_m2 / pipe_.length_m;
    const double sign = dh < 0.0 ? -1.0 : 1.0;
    double f = law(0.0);
    if (law.kind == FrictionLaw::Kind::constant) return sign * std::sqrt(k * std::abs(dh) / f);
    // f depends weakly on Q: a fixed point converges in a few iterations.
    double q = 0.0;
    f = law.f > 0.0 ? law.f : 0.02;
    for (int i = 0; i < 100; ++i) {
        const double next = std::sqrt(k * std::abs(dh) / f);
        const bool done = std::abs(next - q) <= 1e-15 * std::abs(next);
        q = next;
        if (done) break;
        f = law(q);
    }
    return sign * q;
}

void MocObserver::initialise_steady(double h_in, double h_out, const FrictionLaw& law) {
    const double q = steady_flow(h_in, h_out, law);
    for (int d = 0; d <= n_; ++d) {
        const double x = static_cast<double>(d) / n_;
        q_[d] = q;
        h_[d] = h_in + (h_out - h_in) * x;
    }
}

FrictionRegressors MocObserver::regressors(double h_in, double h_out) const {
    // (21) from (6) at d = 0 and (22) from (5) at d = N.
    const double ca = pipe_.ca;
    const double kt = pipe_.friction_term_s_per_m3;
    const double q1 = q_[1];
    const double qn1 = q_[n_ - 1];
    FrictionRegressors r;
    r.alpha_in = q1 + ca * (h_in - h_[1]);
    r.beta_in = kt * q1 * std::abs(q1);
    r.alpha_out = qn1 + ca * (h_[n_ - 1] - h_out);
    r.beta_out = kt * qn1 * std::abs(qn1);
    return r;
}

template <class FrictionAt>
void MocObserver::advance(double h_in, double h_out, const FrictionAt& friction_at) {
    const double ca = pipe_.ca;
    const double kt = pipe_.friction_term_s_per_m3;
    // RΔt·Q|Q| at a node, at time k−1; q_next_ is free scratch until it is written below, but
    // each loss is needed by both neighbours, so compute them on the fly from the old state.
    auto loss = [&](int d) {
        const double q = q_[d];
        return friction_at(q) * kt * q * std::abs(q);
    };

    // Inlet, (6) with H_0(k) = Hin(k).
    double loss_prev = loss(0);
    double loss_here = loss(1);
    h_next_[0] = h_in;
    q_next_[0] = q_[1] - ca * (h_[1] - h_in) - loss_here;

    // Interior nodes: both characteristics (docs/algorithm.md "Discretisation").
    for (int d = 1; d < n_; ++d) {
        const double loss_next = loss(d + 1);
        h_next_[d] =
            (q_[d - 1] - q_[d + 1] + ca * (h_[d - 1] + h_[d + 1]) - (loss_prev - loss_next)) /
            (2.0 * ca);
        q_next_[d] =
            (q_[d - 1] + q_[d + 1] + ca * (h_[d - 1] - h_[d + 1]) - (loss_prev + loss_next)) / 2.0;
        loss_prev = loss_here;
        loss_here = loss_next;
    }

    // Outlet, (5) with H_N(k) = Hout(k); loss_prev now holds node N−1.
    h_next_[n_] = h_out;
    q_next_[n_] = q_[n_ - 1] + ca * (h_[n_ - 1] - h_out) - loss_prev;

    std::swap(q_, q_next_);
    std::swap(h_, h_next_);
}

void MocObserver::step(double h_in, double h_out, const FrictionLaw& law) {
    advance(h_in, h_out, law);
}

void MocObserver::step(double h_in, double h_out, double friction) {
    advance(h_in, h_out, [friction](double) { return friction; });
}

template <class FrictionAt>
void MocObserver::advance_substeps(double h_in, double h_out, const FrictionAt& friction_at) {
    // The end heads between two samples: linear from the last boundary values (the state's
    // ends) to the new sample's.
    const double h_in0 = h_.front(), h_out0 = h_.back();
    for (int j = 1; j < m_; ++j) {
        const double w = static_cast<double>(j) / m_;
        advance(h_in0 + w * (h_in - h_in0), h_out0 + w * (h_out - h_out0), friction_at);
    }
}

void MocObserver::prepare(double h_in, double h_out, const FrictionLaw& law) {
    if (m_ > 1) advance_substeps(h_in, h_out, law);
}

void MocObserver::prepare(double h_in, double h_out, double friction) {
    if (m_ > 1) advance_substeps(h_in, h_out, [friction](double) { return friction; });
}

FrictionRegressors MocObserver::prepare_sample(double h_in, double h_out, double friction) {
    if (m_ == 1) return regressors(h_in, h_out);
    const std::size_t n = q_.size();
    std::copy(q_.begin(), q_.end(), q_base_.begin());
    std::copy(h_.begin(), h_.end(), h_base_.begin());
    f_a_ = friction;
    f_b_ = friction * (1.0 + 1e-3) + 1e-12;
    const auto run = [&](double f) {
        const auto at = [f](double) { return f; };
        advance_substeps(h_in, h_out, at);
        advance(h_in, h_out, at);
    };
    // Run B from the state at k−1, then swap it into the base arrays and run A from k−1 again.
    run(f_b_);
    for (std::size_t i = 0; i < n; ++i) {
        std::swap(q_[i], q_base_[i]);
        std::swap(h_[i], h_base_[i]);
    }
    run(f_a_);
    // Now q_, h_: run A (f); q_base_, h_base_: run B (f_b).
    const double df = f_b_ - f_a_;
    FrictionRegressors r;
    r.beta_in = -(q_base_.front() - q_.front()) / df;
    r.alpha_in = q_.front() + f_a_ * r.beta_in;
    r.beta_out = -(q_base_.back() - q_.back()) / df;
    r.alpha_out = q_.back() + f_a_ * r.beta_out;
    return r;
}

void MocObserver::finish_sample(double h_in, double h_out, double friction) {
    if (m_ == 1) {
        step(h_in, h_out, friction);
        return;
    }
    const double w = (friction - f_a_) / (f_b_ - f_a_);
    for (std::size_t i = 0; i < q_.size(); ++i) {
        q_[i] += w * (q_base_[i] - q_[i]);
        h_[i] += w * (h_base_[i] - h_[i]);
    }
}

void MocObserver::set_state(std::span<const double> flows, std::span<const double> heads) {
    assert(flows.size() == q_.size() && heads.size() == h_.size());
    for (std::size_t i = 0; i < q_.size(); ++i) {
        q_[i] = flows[i];
        h_[i] = heads[i];
    }
}

}  // namespace leakd::core
