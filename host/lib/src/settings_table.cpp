// The one table of settings: the INI loader, validation and dump-config all read it.
#include <array>

#include "neatpilot/host/config.hpp"

namespace host {
namespace {

using T = SettingType;

constexpr std::array kSettings{
    SettingSpec{"bench.msp_frames", T::Int, "2000000", 1000, 1e9, "frames",
                "frames encoded and decoded per MSP benchmark pass"},
    SettingSpec{"msp.retries", T::Int, "2", 0, 10, "",
                "extra attempts after a request got no reply"},
    SettingSpec{"msp.timeout_ms", T::Int, "250", 1, 10000, "ms",
                "how long to wait for each reply (a USB FC answers in 3..15 ms)"},
    SettingSpec{"msp.version", T::Int, "1", 1, 2, "",
                "MSP framing for commands below 255 (commands above always use v2)"},
    SettingSpec{"ports.probe_timeout_ms", T::Int, "300", 10, 5000, "ms",
                "how long `ports --probe` waits for each port to answer MSP_FC_VARIANT"},
    SettingSpec{"serial.baud", T::Int, "115200", 1200, 4000000, "baud",
                "serial line rate for serial: backends (USB VCP boards ignore it)"},
};

}  // namespace

std::span<const SettingSpec> settingsTable() {
  return kSettings;
}

}  // namespace host
