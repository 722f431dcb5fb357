#include "neatpilot/host/episode/flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "neatpilot/host/config/sim_config.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

std::string temporaryOf(const std::string& path) {
  return path + ".tmp";
}

void removeQuietly(const std::string& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

}  // namespace

hil::blackbox::RecorderSpec blackboxSpecFor(const Config& config, const hil::FcBackend& backend) {
  hil::blackbox::RecorderSpec spec;
  spec.firmware_from = &backend;  // its identity once it has started
  auto& h = spec.header;
  h.firmware_revision = "unknown (" + backend.describe() + ")";
  h.board_information = backend.describe();
  h.craft_name = config.getString("airframe.name");
  h.looptime_us = static_cast<int>(std::lround(backend.periodS() * 1e6));
  h.vbat_ref = config.getInt("airframe.battery_cells") * 420;  // full, 4.2 V a cell
  // cell voltages (centivolts): the tools count the cells from the battery's voltage with them
  h.settings.emplace_back("vbatcellvoltage", "330,350,430");  // Betaflight's defaults
  h.settings.emplace_back("neatpilot",
                          "simulated flight: simPosition, simVelocity, simWind are "
                          "the simulator's truth (cm, cm/s, world ENU)");
  spec.rate_denom = config.getInt("blackbox.rate_denom");
  // an I-frame about every 32 ms, as Betaflight keeps them
  spec.i_interval_loops = std::max(1, static_cast<int>(std::lround(0.032 / backend.periodS())));
  spec.mincheck_us = fcConfigFrom(config).mincheck_us;
  return spec;
}

BlackboxFiles::BlackboxFiles(const std::string& log_path, const std::string& csv_path,
                             hil::blackbox::RecorderSpec spec)
    : log_path_(log_path), csv_path_(csv_path) {
  log_.open(temporaryOf(log_path_), std::ios::binary | std::ios::trunc);
  if (!log_) throw std::runtime_error("cannot create " + log_path_);
  if (!csv_path_.empty()) {
    csv_.open(temporaryOf(csv_path_), std::ios::trunc);
    if (!csv_) {
      log_.close();
      removeQuietly(temporaryOf(log_path_));
      throw std::runtime_error("cannot create " + csv_path_);
    }
  }
  recorder_ = std::make_unique<hil::blackbox::BlackboxRecorder>(
      log_, csv_path_.empty() ? nullptr : &csv_, std::move(spec));
}

BlackboxFiles::~BlackboxFiles() {
  if (finished_) return;
  // a flight that threw before finish(): its rows so far are still worth a look
  try {
    finish();
  } catch (const std::exception&) {
  }
}

void BlackboxFiles::finish() {
  if (finished_) return;
  finished_ = true;
  recorder_->finish();
  const bool log_ok = static_cast<bool>(log_);
  const bool csv_ok = csv_path_.empty() || static_cast<bool>(csv_);
  log_.close();
  if (!csv_path_.empty()) csv_.close();
  if (!log_ok || !csv_ok) {
    removeQuietly(temporaryOf(log_path_));
    if (!csv_path_.empty()) removeQuietly(temporaryOf(csv_path_));
    throw std::runtime_error("writing " + (log_ok ? csv_path_ : log_path_) +
                             " failed (disk full?)");
  }
  fs::rename(temporaryOf(log_path_), log_path_);
  if (!csv_path_.empty()) fs::rename(temporaryOf(csv_path_), csv_path_);
}

}  // namespace host
