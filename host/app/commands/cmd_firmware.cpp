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

}  // namespace

int runFirmware(int argc, char** argv) {
  CommonOptions common;
  std::string action, tree, firmware_name, target, pilot, out;
  bool no_baseline = false, accept_edited = false;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  po::options_description desc("firmware options");
  addCommonOptions(desc, common);
  desc.add_options()("action", po::value(&action), "build, patch or revert (positional)")(
      "tree", po::value(&tree), "a git checkout of Betaflight (2025.12 on) or INAV 9.x")(
      "firmware", po::value(&firmware_name), "betaflight or inav")(
      "target", po::value(&target)->default_value("SITL"),
      "SITL, or a board target (Betaflight STM32F405, INAV MATEKF405, ...)")(
      "pilot", po::value(&pilot), "exported:DIR, a directory neatpilot export wrote")(
      "out", po::value(&out),
      "where build copies the images, the patch, the build log and sizes.json "
      "(default firmware_<firmware>_<target>)")(
      "no-baseline", po::bool_switch(&no_baseline),
      "skip the unmodified build that the sizes are compared with")(
      "jobs", po::value(&jobs), "parallel build jobs (default: the cores)")(
      "accept-edited-export", po::bool_switch(&accept_edited),
      "build in an exported:DIR whose C differs from what export wrote (you changed it on "
      "purpose)");
  po::positional_options_description pos;
  pos.add("action", 1);
  parse(argc, argv, desc, &pos);
  if (common.help) {
    printHelp(
        "usage: neatpilot firmware build|patch|revert --tree PATH --firmware betaflight|inav\n"
        "                          [--target SITL|BOARD] [--pilot exported:DIR] [--out DIR]\n\n"
        "build: checks that the tree is clean and of a known version, builds it unmodified,\n"
        "copies the exported network and its glue into src/main/neatpilot/, applies the\n"
        "integration (three edits: the build's source list, rx/rx.c's include and its call\n"
        "at the end of rxInit), prints that patch, builds the target again and reports what\n"
        "the pilot adds to flash and RAM. The tree stays patched; revert restores it.\n"
        "patch: the integration and its patch alone. In flight the network takes the sticks\n"
        "while AUX2 is high (fly --pilot firmware raises it once the FC has armed).",
        desc);
    return 0;
  }
  if (jobs < 1 || jobs > kMaxThreads) throw host::UsageError("--jobs: must be 1 .. 1024");
  if (action != "build" && action != "patch" && action != "revert") {
    throw host::UsageError("give build, patch or revert (neatpilot firmware --help)");
  }
  if (tree.empty()) throw host::UsageError("give --tree PATH (a firmware checkout)");
  if (!fs::is_directory(tree)) {
    throw host::UsageError("--tree " + tree + " is not a directory (give a firmware checkout)");
  }
  const auto firmware = fwexport::firmwareFromName(firmware_name);
  if (!firmware) throw host::UsageError("--firmware " + firmware_name + ": use betaflight or inav");
  setUp(common);
  if (action == "revert") {
    fwexport::inspectTree(tree, *firmware, false);
    const auto done = fwexport::revertIntegration(tree, *firmware);
    if (done.empty()) {
      std::cout << "nothing to revert: " << tree << " holds no neatpilot integration\n";
    }
    for (const auto& p : done) std::cout << "restored   " << p << "\n";
    return 0;
  }
  if (pilot.rfind("exported:", 0) != 0) {
    throw host::UsageError("give --pilot exported:DIR (neatpilot export writes DIR)");
  }
  const std::string export_dir = pilot.substr(9);
  const auto exported = host::readPilotFile((fs::path(export_dir) / "pilot.json").string());
  // what goes into the image is what export wrote, read once: the tree gets these bytes
  const host::PrivateDirectory checked("neatpilot-firmware");
  host::writeSources(
      checked.path(),
      host::readExportedSources(export_dir, exported, fwexport::integrationSources(*firmware, "np"),
                                accept_edited));
  if (*firmware == fwexport::Firmware::Betaflight && !exported.io.extras.empty()) {
    throw host::UsageError(
        "this pilot reads position inputs, and Betaflight gives it no GPS fix: build it into "
        "INAV (--firmware inav)");
  }
  const auto info = fwexport::inspectTree(tree, *firmware);
  if (info.integrated) {
    throw host::UsageError(tree +
                           " already holds a neatpilot integration: neatpilot firmware "
                           "revert --tree " +
                           tree + " --firmware " + firmware_name + " first");
  }
  if (!common.json) {
    std::cout << "tree       " << tree << ": " << firmware_name << " " << info.version << " at "
              << info.commit << "\n";
  }
  if (out.empty()) out = "firmware_" + firmware_name + "_" + target;
  fs::create_directories(out);
  const std::string log = (fs::path(out) / "build.log").string();
  std::ofstream(log, std::ios::trunc).close();
  nlohmann::json report{{"firmware", firmware_name},
                        {"version", info.version},
                        {"commit", info.commit},
                        {"target", target},
                        {"pilot", export_dir}};
  std::optional<fwexport::TargetBuild> unmodified;
  if (action == "build" && !no_baseline) {
    if (!common.json) std::cout << "building   " << target << ", unmodified (log: " << log << ")\n";
    unmodified = fwexport::buildTarget(tree, *firmware, target, jobs, log);
    report["unmodified"] = sizesJson(unmodified->sizes);
    fs::copy_file(unmodified->elf, fs::path(out) / ("unmodified_" + target + ".elf"),
                  fs::copy_options::overwrite_existing);
  }
  const auto integration = fwexport::integrate(tree, *firmware, checked.path().string(), "np");
  host::writeFileAtomically((fs::path(out) / "integration.patch").string(), integration.patch);
  const std::string undo =
      "neatpilot firmware revert --tree " + tree + " --firmware " + firmware_name;
  if (!common.json) {
    std::cout << integration.edits_patch;
    for (const auto& a : integration.added) std::cout << "added      " << a << "\n";
    std::cout << "patched    " << integration.edited.size() << " files edited, "
              << integration.added.size() << " added (the whole patch: " << out
              << "/integration.patch; undo: " << undo << ")\n";
  }
  if (action == "patch") return 0;
  if (!common.json) std::cout << "building   " << target << " with the pilot\n";
  const auto patched = [&] {
    try {
      return fwexport::buildTarget(tree, *firmware, target, jobs, log);
    } catch (const fwexport::TreeError& e) {
      throw fwexport::TreeError(std::string(e.what()) + "\nthe tree still holds the integration; " +
                                undo + " restores it");
    }
  }();
  const std::string image = (fs::path(out) / (fs::path(patched.elf).filename())).string();
  fs::copy_file(patched.elf, image, fs::copy_options::overwrite_existing);
  if (!patched.hex.empty()) {
    fs::copy_file(patched.hex, fs::path(out) / fs::path(patched.hex).filename(),
                  fs::copy_options::overwrite_existing);
  }
  report["patched"] = sizesJson(patched.sizes);
  report["elf"] = image;
  report["hex"] =
      patched.hex.empty() ? "" : (fs::path(out) / fs::path(patched.hex).filename()).string();
  report["build_seconds"] = patched.seconds;
  if (unmodified) {
    report["added_flash"] = patched.sizes.flash() - unmodified->sizes.flash();
    report["added_ram"] = patched.sizes.ram() - unmodified->sizes.ram();
  }
  host::writeFileAtomically((fs::path(out) / "sizes.json").string(), report.dump(2) + "\n");
  if (common.json) {
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  printSizes(patched, unmodified ? &*unmodified : nullptr);
  if (target == "SITL") {
    // the image flies at once: neatpilot starts it, arms, and hands the sticks to the network
    const bool inav = *firmware == fwexport::Firmware::Inav;
    std::cout << "fly it     neatpilot fly --fc " << (inav ? "inav-sitl" : "betaflight-sitl")
              << " --sitl-binary " << image << " --pilot firmware --profile "
              << (fs::path(export_dir) / "pilot.json").string() << "\n";
  }
  return 0;
}

}  // namespace cli
