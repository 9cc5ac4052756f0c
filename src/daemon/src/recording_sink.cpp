#include "leakd/daemon/recording_sink.hpp"

#include <spdlog/spdlog.h>

namespace leakd::daemon {

RecordingSink::RecordingSink(Recorder& recorder, std::function<void(bool failing)> on_failure)
    : recorder_(recorder), on_failure_(std::move(on_failure)) {}

void RecordingSink::tick(double wall_s) {
    recorder_.tick(wall_s);
    if (recorder_.last_error() == reported_error_) return;
    const bool was_failing = !reported_error_.empty();
    reported_error_ = recorder_.last_error();
    const bool failing = !reported_error_.empty();
    if (failing)
        spdlog::error("{}", reported_error_);
    else
        spdlog::info("recording {}: rows are written again ({} rows lost so far)", recorder_.path(),
                     recorder_.rows_lost());
    // Detection goes on without the recording; the operator hears of it as of a signal.
    if (failing != was_failing) on_failure_(failing);
}

void RecordingSink::close() {
    recorder_.close();
    if (recorder_.enabled())
        spdlog::info("recording {} closed ({} rows)", recorder_.path(), recorder_.rows());
}

}  // namespace leakd::daemon
