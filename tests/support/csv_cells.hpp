#pragma once
// The cells of one line of a recording (docs/recording.md: comma separated, no quoting), an
// empty last cell included: shared by the tests that read recordings back by column.

#include <sstream>
#include <string>
#include <vector>

namespace leakd::test {

inline std::vector<std::string> csv_cells(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
        out.push_back(cell);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

}  // namespace leakd::test
