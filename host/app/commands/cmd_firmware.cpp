#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_common.hpp"
#include "neatpilot/fwexport/firmware_tree.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/export_pilot.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/pilots/private_directory.hpp"

namespace cli {
namespace {

namespace fs = std::filesystem;

nlohmann::json sizesJson(const fwexport::ImageSizes& s) {
  return {
      {"text", s.text}, {"data", s.data}, {"bss", s.bss}, {"flash", s.flash()}, {"ram", s.ram()}};
}

// an image's flash and RAM, the unmodified build's beside it when there is one
void printSizes(const fwexport::TargetBuild& patched, const fwexport::TargetBuild* unmodified) {
  std::cout << "image      " << patched.elf << (patched.hex.empty() ? "" : "\n           ")
            << patched.hex << "\n"
            << "size       flash " << patched.sizes.flash() << " B, RAM " << patched.sizes.ram()
            << " B";
  if (unmodified) {
    std::cout << "; the pilot adds " << patched.sizes.flash() - unmodified->sizes.flash()
              << " B flash and " << patched.sizes.ram() - unmodified->sizes.ram()
              << " B RAM to the unmodified build (" << unmodified->sizes.flash() << " / "
              << unmodified->sizes.ram() << " B)";
  }
  std::cout << "\n";
}

struct FirmwareArgs {
  CommonOptions common;
  std::string action, tree, firmware_name, target, pilot, out;
  bool no_baseline = false, accept_edited = false;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  fwexport::Firmware firmware{};
};

FirmwareArgs parseFirmwareArgs(int argc, char** argv) {
  FirmwareArgs a;
  po::options_description desc("firmware options");
  addCommonOptions(desc, a.common);
  desc.add_options()("action", po::value(&a.action), "build, patch or revert (positional)")(
      "tree", po::value(&a.tree), "a git checkout of Betaflight (2025.12 on) or INAV 9.x")(
      "firmware", po::value(&a.firmware_name), "betaflight or inav")(
      "target", po::value(&a.target)->default_value("SITL"),
      "SITL, or a board target (Betaflight STM32F405, INAV MATEKF405, ...)")(
      "pilot", po::value(&a.pilot), "exported:DIR, a directory neatpilot export wrote")(
      "out", po::value(&a.out),
      "where build copies the images, the patch, the build log and sizes.json "
      "(default firmware_<firmware>_<target>)")(
      "no-baseline", po::bool_switch(&a.no_baseline),
      "skip the unmodified build that the sizes are compared with")(
      "jobs", po::value(&a.jobs), "parallel build jobs (default: the cores)")(
      "accept-edited-export", po::bool_switch(&a.accept_edited),
      "build in an exported:DIR whose C differs from what export wrote (you changed it on "
      "purpose)");
  po::positional_options_description pos;
  pos.add("action", 1);
  parse(argc, argv, desc, &pos);
  if (helpShown(
          a.common,
          "usage: neatpilot firmware build|patch|revert --tree PATH --firmware betaflight|inav\n"
          "                          [--target SITL|BOARD] [--pilot exported:DIR] [--out DIR]\n\n"
          "build: checks that the tree is clean and of a known version, builds it unmodified,\n"
          "copies the exported network and its glue into src/main/neatpilot/, applies the\n"
          "integration (three edits: the build's source list, rx/rx.c's include and its call\n"
          "at the end of rxInit; for the SITL of a Betaflight without master's scheduling\n"
          "fixes, such as 2025.12, those two as well), prints that patch, builds the target\n"
          "again and reports what the pilot adds to flash and RAM. The tree stays patched;\n"
          "revert restores it.\n"
          "patch: the integration and its patch alone. In flight the network takes the sticks\n"
          "while AUX2 is high (fly --pilot firmware raises it once the FC has armed).",
          desc))
    return a;
  if (a.jobs < 1 || a.jobs > kMaxThreads) throw host::UsageError("--jobs: must be 1 .. 1024");
  if (a.action != "build" && a.action != "patch" && a.action != "revert") {
    throw host::UsageError("give build, patch or revert (neatpilot firmware --help)");
  }
  if (a.tree.empty()) throw host::UsageError("give --tree PATH (a firmware checkout)");
  if (!fs::is_directory(a.tree)) {
    throw host::UsageError("--tree " + a.tree + " is not a directory (give a firmware checkout)");
  }
  const auto firmware = fwexport::firmwareFromName(a.firmware_name);
  if (!firmware) {
    throw host::UsageError("--firmware " + a.firmware_name + ": use betaflight or inav");
  }
  a.firmware = *firmware;
  return a;
}

int revertTree(const FirmwareArgs& a) {
  fwexport::inspectTree(a.tree, a.firmware, false);
  const auto done = fwexport::revertIntegration(a.tree, a.firmware);
  if (done.empty()) {
    std::cout << "nothing to revert: " << a.tree << " holds no neatpilot integration\n";
  }
  for (const auto& p : done) std::cout << "restored   " << p << "\n";
  return 0;
}

// the exported pilot's sources as export wrote them, checked and copied once into `checked`:
// the tree gets these bytes. Returns the export's directory.
std::string checkedExport(const FirmwareArgs& a, const host::PrivateDirectory& checked) {
  if (a.pilot.rfind("exported:", 0) != 0) {
    throw host::UsageError("give --pilot exported:DIR (neatpilot export writes DIR)");
  }
  const std::string export_dir = a.pilot.substr(9);
  const auto exported = host::readPilotFile((fs::path(export_dir) / "pilot.json").string());
  host::writeSources(
      checked.path(),
      host::readExportedSources(export_dir, exported,
                                fwexport::integrationSources(a.firmware, "np"), a.accept_edited));
  if (a.firmware == fwexport::Firmware::Betaflight && !exported.io.extras.empty()) {
    throw host::UsageError(
        "this pilot reads position inputs, and Betaflight gives it no GPS fix: build it into "
        "INAV (--firmware inav)");
  }
  return export_dir;
}

void printIntegration(const fwexport::Integration& integration, const std::string& out,
                      const std::string& undo) {
  std::cout << integration.edits_patch;
  for (const auto& added : integration.added) std::cout << "added      " << added << "\n";
  std::cout << "patched    " << integration.edited.size() << " files edited, "
            << integration.added.size() << " added (the whole patch: " << out
            << "/integration.patch; undo: " << undo << ")\n";
}

// the patched build, its images copied to --out and its sizes into the report
fwexport::TargetBuild buildPatched(const FirmwareArgs& a, const std::string& log,
                                   const std::string& undo, nlohmann::json& report) {
  const auto patched = [&] {
    try {
      return fwexport::buildTarget(a.tree, a.firmware, a.target, a.jobs, log);
    } catch (const fwexport::TreeError& e) {
      throw fwexport::TreeError(std::string(e.what()) + "\nthe tree still holds the integration; " +
                                undo + " restores it");
    }
  }();
  const std::string image = (fs::path(a.out) / (fs::path(patched.elf).filename())).string();
  fs::copy_file(patched.elf, image, fs::copy_options::overwrite_existing);
  const std::string hex =
      patched.hex.empty() ? "" : (fs::path(a.out) / fs::path(patched.hex).filename()).string();
  if (!hex.empty()) fs::copy_file(patched.hex, hex, fs::copy_options::overwrite_existing);
  report["patched"] = sizesJson(patched.sizes);
  report["elf"] = image;
  report["hex"] = hex;
  report["build_seconds"] = patched.seconds;
  return patched;
}

int buildOrPatch(FirmwareArgs& a) {
  const host::PrivateDirectory checked("neatpilot-firmware");
  const std::string export_dir = checkedExport(a, checked);
  const auto info = fwexport::inspectTree(a.tree, a.firmware);
  if (info.integrated) {
    throw host::UsageError(a.tree +
                           " already holds a neatpilot integration: neatpilot firmware "
                           "revert --tree " +
                           a.tree + " --firmware " + a.firmware_name + " first");
  }
  const bool text = !a.common.json;
  if (text) {
    std::cout << "tree       " << a.tree << ": " << a.firmware_name << " " << info.version << " at "
              << info.commit << "\n";
  }
  if (a.out.empty()) a.out = "firmware_" + a.firmware_name + "_" + a.target;
  fs::create_directories(a.out);
  const std::string log = (fs::path(a.out) / "build.log").string();
  std::ofstream(log, std::ios::trunc).close();
  nlohmann::json report{{"firmware", a.firmware_name},
                        {"version", info.version},
                        {"commit", info.commit},
                        {"target", a.target},
                        {"pilot", export_dir}};
  std::optional<fwexport::TargetBuild> unmodified;
  if (a.action == "build" && !a.no_baseline) {
    if (text) std::cout << "building   " << a.target << ", unmodified (log: " << log << ")\n";
    unmodified = fwexport::buildTarget(a.tree, a.firmware, a.target, a.jobs, log);
    report["unmodified"] = sizesJson(unmodified->sizes);
    fs::copy_file(unmodified->elf, fs::path(a.out) / ("unmodified_" + a.target + ".elf"),
                  fs::copy_options::overwrite_existing);
  }
  const auto integration =
      fwexport::integrate(a.tree, a.firmware, checked.path().string(), "np", a.target == "SITL");
  host::writeFileAtomically((fs::path(a.out) / "integration.patch").string(), integration.patch);
  const std::string undo =
      "neatpilot firmware revert --tree " + a.tree + " --firmware " + a.firmware_name;
  if (text) printIntegration(integration, a.out, undo);
  if (a.action == "patch") return 0;
  if (text) std::cout << "building   " << a.target << " with the pilot\n";
  const auto patched = buildPatched(a, log, undo, report);
  if (unmodified) {
    report["added_flash"] = patched.sizes.flash() - unmodified->sizes.flash();
    report["added_ram"] = patched.sizes.ram() - unmodified->sizes.ram();
  }
  host::writeFileAtomically((fs::path(a.out) / "sizes.json").string(), report.dump(2) + "\n");
  if (!text) {
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  printSizes(patched, unmodified ? &*unmodified : nullptr);
  if (a.target == "SITL") {
    // the image flies at once: neatpilot starts it, arms, and hands the sticks to the network
    const bool inav = a.firmware == fwexport::Firmware::Inav;
    std::cout << "fly it     neatpilot fly --fc " << (inav ? "inav-sitl" : "betaflight-sitl")
              << " --sitl-binary " << report["elf"].get<std::string>()
              << " --pilot firmware --profile " << (fs::path(export_dir) / "pilot.json").string()
              << "\n";
  }
  return 0;
}

}  // namespace

int runFirmware(int argc, char** argv) {
  auto a = parseFirmwareArgs(argc, argv);
  if (a.common.help) return 0;
  setUp(a.common);
  return a.action == "revert" ? revertTree(a) : buildOrPatch(a);
}

}  // namespace cli
