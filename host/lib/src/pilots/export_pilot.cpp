#include "neatpilot/host/pilots/export_pilot.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "neatpilot/fwexport/codegen.hpp"
#include "neatpilot/fwexport/firmware_glue.hpp"
#include "neatpilot/fwexport/firmware_tree.hpp"
#include "neatpilot/fwexport/source_digest.hpp"
#include "neatpilot/fwexport/target_files.hpp"
#include "neatpilot/fwexport/text_file.hpp"
#include "neatpilot/fwexport/verify.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"
#include "neatpilot/host/pilots/private_directory.hpp"
#include "neatpilot/host/tasks/task_spec.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;
constexpr const char* kPrefix = "np";

// the host pilot, recording what a firmware port would be given at each of its steps
class RecordingPilot final : public hil::Pilot {
 public:
  RecordingPilot(GenomePilot& inner, const PilotIo& io, std::vector<fwexport::RawInputs>& record)
      : inner_(inner), io_(io), record_(record) {}
  void reset() override {
    inner_.reset();
    integral_.setZero();
    last_time_s_ = -1;
  }
  hil::Sticks act(const hil::PilotInput& in) override {
    fwexport::RawInputs raw;
    const auto acc = hil::inavAccMilliG(in.imu->specific_force_mps2);
    const auto gyro = hil::inavGyroDpsX16(in.imu->gyro_radps);
    raw.insert(raw.end(), acc.begin(), acc.end());
    raw.insert(raw.end(), gyro.begin(), gyro.end());
    const auto& s = *in.truth;
    std::array<std::int16_t, kMaxPilotInputs> extras{};
    // the integral advances as the host pilot's does: by the time since its last step
    const double dt = last_time_s_ < 0 ? 0.0 : std::clamp(in.time_s - last_time_s_, 0.0, 0.1);
    last_time_s_ = in.time_s;
    const auto n = hil::assembleFirmwareExtras(
        io_.extras, {s.attitude, s.position_m, s.velocity_mps, in.target_m}, dt, integral_,
        extras.data());
    raw.insert(raw.end(), extras.begin(), extras.begin() + static_cast<std::ptrdiff_t>(n));
    record_.push_back(std::move(raw));
    return inner_.act(in);
  }

 private:
  GenomePilot& inner_;
  const PilotIo& io_;
  std::vector<fwexport::RawInputs>& record_;
  sim::Vec3 integral_ = sim::Vec3::Zero();
  double last_time_s_ = -1;
};

std::vector<fwexport::RawInputs> recordFlight(const Config& config, const PilotFile& p) {
  const auto conditions = episodeConditionsFrom(config);
  auto conn = openFc(parseFcAddress("loopback"), config, false);
  EpisodeFlier flier(conditions, *conn);
  GenomePilot genome_pilot(p.genome, p.io);
  std::vector<fwexport::RawInputs> record;
  RecordingPilot pilot(genome_pilot, p.io, record);
  flier.fly(pilot, p.episode_seed, nullptr, nullptr, nullptr);
  return record;
}

int estimateFlash(const fwexport::GeneratedCode& g) {
  // Thumb-2 at -Os: a load, a literal and a multiply-accumulate per connection, about 40 bytes
  // per node (narrowing, activation call, store), the tables, and the activation functions
  return g.table_bytes + 10 * g.multiply_accumulates + 40 * g.activations + 12 * g.inputs + 300;
}

}  // namespace

std::map<std::string, std::string> readExportedSources(const std::string& dir, const PilotFile& p,
                                                       const std::vector<std::string>& files,
                                                       bool accept_edited) {
  constexpr const char* kAccept =
      "; use it anyway with --accept-edited-export if you changed it "
      "on purpose, or export the pilot again";
  if (!accept_edited && p.sources_sha256.empty()) {
    throw UsageError(dir + "/pilot.json records no SHA-256 of the generated sources" + kAccept);
  }
  std::map<std::string, std::string> sources;
  for (const auto& file : files) {
    const auto path = (fs::path(dir) / file).string();
    std::string text;
    try {
      text = readFileText(path, kMaxPilotBytes);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string(e.what()) + " (an exported directory holds " + file + ")");
    }
    if (!accept_edited) {
      const auto recorded = p.sources_sha256.find(file);
      if (recorded == p.sources_sha256.end()) {
        throw UsageError(dir + "/pilot.json records no SHA-256 of " + file + kAccept);
      }
      const auto actual = fwexport::sha256Hex(text);
      if (actual != recorded->second) {
        throw UsageError(dir + "/" + file + " differs from what export wrote (SHA-256 " +
                         actual.substr(0, 12) + "..., recorded " + recorded->second.substr(0, 12) +
                         "...)" + kAccept);
      }
    }
    sources.emplace(file, std::move(text));
  }
  return sources;
}

void writeSources(const std::filesystem::path& dir,
                  const std::map<std::string, std::string>& sources) {
  for (const auto& [file, text] : sources) fwexport::writeTextFile((dir / file).string(), text);
}

fwexport::ExportSpec exportSpecFor(const PilotIo& io) {
  fwexport::ExportSpec s;
  s.prefix = kPrefix;
  s.inputs = fwexport::imuInputs(io.acc_scale, io.gyro_scale);
  const auto names = io.inputNames();
  std::size_t i = 6;
  for (const auto e : io.extras) {
    for (int v = 0; v < hil::extraInputValues(e); ++v) {
      s.inputs.push_back(
          {names[i++], hil::extraInputFirmwareUnit(e), hil::extraInputSiPerFirmwareUnit(e), 1.0});
    }
  }
  s.rc_min_us = io.rc_min_us;
  s.rc_max_us = io.rc_max_us;
  s.yaw_centred = io.yaw_centred;
  return s;
}

nlohmann::json exportPilot(const PilotFile& pilot, const Config& config, const std::string& dir,
                           bool cortex_m) {
  const auto spec = exportSpecFor(pilot.io);
  neat::Network net(pilot.genome, pilot.io.network);
  const auto code = fwexport::generateC(net, spec);
  fs::create_directories(dir);
  const std::string header_name = std::string(kPrefix) + "_net.h";
  const std::string source_name = std::string(kPrefix) + "_net.c";
  writeFileAtomically((fs::path(dir) / header_name).string(), code.header);
  writeFileAtomically((fs::path(dir) / source_name).string(), code.source);

  auto build = fwexport::HostBuild::compile(dir, kPrefix);
  const auto vectors = fwexport::generateVectors(spec, 2000, pilot.episode_seed);
  const auto on_vectors = fwexport::compare(net, spec, build, vectors);
  const auto flight = recordFlight(config, pilot);
  const auto on_flight = fwexport::compare(net, spec, build, flight);
  // the vectors a port is checked with: the recorded flight's first 500 steps, then the
  // generated ones (hover, manoeuvres, extremes)
  std::vector<fwexport::RawInputs> test(flight.begin(),
                                        flight.begin() + std::min<std::size_t>(500, flight.size()));
  test.insert(test.end(), vectors.begin(), vectors.begin() + 500);
  fwexport::writeTestProgram(dir, kPrefix, build, test);
  fwexport::GlueSpec glue;
  glue.prefix = kPrefix;
  for (const auto e : pilot.io.extras) glue.extras.emplace_back(hil::extraInputName(e));
  const auto target = firstTarget(taskSpecFrom(config));
  glue.target_m = {target.x(), target.y(), target.z()};
  glue.start_m = {0, 0, config.getDouble("scenario.start_z_m")};
  glue.pilot_hz = sessionSpecFrom(config).pilot_hz;
  glue.integral_limit_m_s = hil::kTargetIntegralLimit;
  fwexport::writeFirmwareGlue(dir, glue);
  PilotFile recorded = pilot;
  // the flight this export was made and checked for (the glue's target and start come from it)
  recorded.profile = profileOf(config);
  // what goes into neatpilot (the network) and into firmware (the network and the glue)
  recorded.sources_sha256 = {{header_name, fwexport::sha256Hex(code.header)},
                             {source_name, fwexport::sha256Hex(code.source)}};
  for (const auto firmware : {fwexport::Firmware::Betaflight, fwexport::Firmware::Inav}) {
    for (const auto& file : fwexport::integrationSources(firmware, kPrefix)) {
      if (!recorded.sources_sha256.count(file)) {
        recorded.sources_sha256[file] = fwexport::fileSha256Hex((fs::path(dir) / file).string());
      }
    }
  }
  writePilotFile((fs::path(dir) / "pilot.json").string(), recorded);

  nlohmann::json report{{"genome_id", pilot.genome.id},
                        {"generation", pilot.generation},
                        {"inputs", code.inputs},
                        {"hidden_nodes", pilot.genome.hiddenCount()},
                        {"connections", code.connections},
                        {"recurrent", code.recurrent},
                        {"multiply_accumulates_per_step", code.multiply_accumulates},
                        {"activations_per_step", code.activations},
                        {"table_bytes", code.table_bytes},
                        {"state_bytes", code.state_bytes},
                        {"flash_bytes_host_estimate", estimateFlash(code)},
                        {"ram_bytes_host_estimate", code.state_bytes},
                        {"worst_error_us_vectors", on_vectors.worst_us},
                        {"mean_error_us_vectors", on_vectors.mean_us},
                        {"vector_steps", on_vectors.steps},
                        {"worst_error_us_flight", on_flight.worst_us},
                        {"mean_error_us_flight", on_flight.mean_us},
                        {"flight_steps", on_flight.steps}};
  if (cortex_m) {
    const auto m4 = fwexport::checkCortexM4(dir, kPrefix);
    report["cortex_m4_ran"] = m4.ran;
    if (!m4.ran) {
      report["cortex_m4_skipped"] = m4.skipped_why;
    } else {
      report["cortex_m4_flash_bytes"] = m4.flash_bytes;
      report["cortex_m4_ram_bytes"] = m4.ram_bytes;
      report["cortex_m4_bit_identical"] = m4.bit_identical;
      report["cortex_m4_instructions_per_step"] = m4.instructions_per_step;
      writeFileAtomically((fs::path(dir) / "cortex-m4" / "build.log").string(), m4.log);
    }
  }
  writeFileAtomically((fs::path(dir) / "report.json").string(), report.dump(2) + "\n");
  return report;
}

void ExportedOnboardPilot::step(const std::int16_t* in, std::int16_t* rc_us) {
  build_.step(std::span<const std::int16_t>(in, static_cast<std::size_t>(build_.inputs())),
              std::span<std::int16_t>(rc_us, 4));
}

std::unique_ptr<ExportedOnboardPilot> loadExportedPilot(const std::string& dir,
                                                        const sim::Vec3& target_m,
                                                        bool accept_edited) {
  const auto p = readPilotFile((fs::path(dir) / "pilot.json").string());
  // the bytes that were checked are the bytes compiled: a copy of this process's own, so that
  // nothing swapped in the directory between the check and the compiler's read gets in
  const std::string prefix = kPrefix;
  const auto sources =
      readExportedSources(dir, p, {prefix + "_net.h", prefix + "_net.c"}, accept_edited);
  std::vector<hil::ExtraInput> extras(p.io.extras.begin(), p.io.extras.end());
  const PrivateDirectory build_dir("neatpilot-export");
  writeSources(build_dir.path(), sources);
  auto build = fwexport::HostBuild::compile(build_dir.path().string(), kPrefix);
  if (build.inputs() != p.io.inputCount()) {
    throw UsageError(dir + ": the exported network's inputs do not match its pilot.json");
  }
  return std::make_unique<ExportedOnboardPilot>(std::move(build), std::move(extras), target_m);
}

}  // namespace host
