// `neatpilot export`: an evolved pilot as fixed-point C, checked against the float network on
// test vectors and on a recorded flight, with firmware glue, a report, and (when the ARM
// toolchain and QEMU are installed) a Cortex-M4 build run under QEMU.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "neatpilot/fwexport/export_spec.hpp"
#include "neatpilot/fwexport/host_build.hpp"
#include "neatpilot/hil/pilots/onboard_pilot.hpp"
#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"

namespace host {

/// Raw-input layout and scaling of a pilot: the IMU in MSP_SIMULATOR units, extra inputs in
/// centimetres (target offset, altitude) and centimetres per second (velocity).
fwexport::ExportSpec exportSpecFor(const PilotIo& io);

/// Writes DIR: <p>_net.c/.h, pilot.json (the pilot file), test vectors and program, firmware
/// glue, report.json and report.txt; returns the report.
nlohmann::json exportPilot(const PilotFile& pilot, const Config& config, const std::string& dir,
                           bool cortex_m);

/// An exported network compiled for this machine, run on board the virtual FC.
class ExportedOnboardPilot final : public hil::OnboardPilot {
 public:
  ExportedOnboardPilot(fwexport::HostBuild build, std::vector<hil::ExtraInput> extras,
                       const sim::Vec3& target_m)
      : build_(std::move(build)), extras_(std::move(extras)), target_m_(target_m) {}
  void reset() override { build_.reset(); }
  void step(const std::int16_t* in, std::int16_t* rc_us) override;
  std::span<const hil::ExtraInput> extras() const override { return extras_; }
  sim::Vec3 target_m() const override { return target_m_; }

 private:
  fwexport::HostBuild build_;
  std::vector<hil::ExtraInput> extras_;
  sim::Vec3 target_m_;
};

/// An export's files, each read once: unless `accept_edited`, each must match the SHA-256 that
/// export recorded in its pilot.json (UsageError naming the file otherwise). Build from these
/// bytes (writeSources into a PrivateDirectory), never from the directory again.
std::map<std::string, std::string> readExportedSources(const std::string& dir, const PilotFile& p,
                                                       const std::vector<std::string>& files,
                                                       bool accept_edited);
void writeSources(const std::filesystem::path& dir,
                  const std::map<std::string, std::string>& sources);

/// Loads DIR/pilot.json and compiles a checked copy of DIR's C for this machine. Extra inputs are
/// computed on board from the GPS fix and the FC's attitude, with `target_m` as the hover target.
/// The sources must match the SHA-256 that export recorded in pilot.json (UsageError naming the
/// file otherwise), unless `accept_edited` says the user changed them on purpose.
std::unique_ptr<ExportedOnboardPilot> loadExportedPilot(const std::string& dir,
                                                        const sim::Vec3& target_m,
                                                        bool accept_edited = false);

}  // namespace host
