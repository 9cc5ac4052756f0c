#pragma once
// What the `daq:` section knows of the DAQ drivers: each registered driver's name, its board's
// default size and the reader of its own keys (hal/<driver>/ provides them; hal/ registers them,
// hal/include/leakd/hal/driver_registry.hpp). The section's common keys (board, spans, inputs,
// NAMUR, outputs, failures) are read here; the rest belongs to the drivers.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "leakd/config/daq_config.hpp"
#include "leakd/config/yaml_reader.hpp"
#include "leakd/plant/plant_config.hpp"

namespace leakd::common {

/// What a driver's reader may need beyond the section: paths are resolved against the file.
struct DaqReadContext {
    double sample_period_s = 0.0;
    std::string config_file;
};

/// A `plant:` section the plant's model refuses: the dotted key ("plant.upstream.head_m") and why.
struct PlantCheckFailure {
    std::string key;
    std::string message;
};

struct DaqDriverReader {
    std::string name;  ///< the value of `daq.driver`
    /// The board's size when `daq.board` does not give it.
    BoardConfig default_board;
    /// Reads the driver's keys of `daq:` (each reader only its own) into daq.driver_settings.
    /// Every registered reader runs, whichever driver is selected, so that a file may carry
    /// the settings of several (leaksim runs a board's file on another driver).
    std::function<void(YamlMap& daq, DaqConfig& out, const DaqReadContext& context)> read;
    /// A driver that simulates the plant checks the `plant:` section with the plant's model
    /// (plant::validate): the first failure, nullopt when sound. Empty for the others; a program
    /// without such a driver reads the section but does not link the model to check it.
    std::function<std::optional<PlantCheckFailure>(const plant::PlantConfig&)> check_plant;
};

/// Makes a driver's keys known to the loader; one of the same name is replaced. The order of
/// registration is the order of the names in messages. Call before any configuration is
/// loaded (registration is not synchronised).
void register_daq_driver(DaqDriverReader reader);
/// The registered readers, in registration order.
[[nodiscard]] const std::vector<DaqDriverReader>& daq_driver_readers();

/// A path in the file, taken relative to the configuration's own directory (empty stays empty).
[[nodiscard]] std::string resolve_config_path(const std::string& config_file,
                                              const std::string& path);

}  // namespace leakd::common
