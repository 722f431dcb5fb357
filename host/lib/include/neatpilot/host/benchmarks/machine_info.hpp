// What machine a benchmark ran on, so figures can be compared honestly.
#pragma once

#include <nlohmann/json.hpp>

namespace host {

/// CPU model, logical cores, compiler and build type.
nlohmann::json machineInfo();

}  // namespace host
