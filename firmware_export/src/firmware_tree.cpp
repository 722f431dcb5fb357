#include "neatpilot/fwexport/firmware_tree.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "neatpilot/fwexport/run_program.hpp"
#include "neatpilot/fwexport/text_file.hpp"

namespace fwexport {
namespace {

namespace fs = std::filesystem;

constexpr const char* kIntegrationDir = "src/main/neatpilot";

enum class Place { Before, After, Instead };

// One edit: `text` goes right before or after the first occurrence of `anchor` in `file`, or
// takes its place. An edit with `present` is skipped when the file already holds that text; an
// `optional` one when the file or its anchor is missing (a version that does not need it).
struct Edit {
  const char* file;
  const char* anchor;
  const char* text;
  Place place;
  const char* present = nullptr;
  bool optional = false;
};

// Betaflight master (2025.12 on): the sources in COMMON_SRC, the glue's header in rx/rx.c and
// its init once rxInit() has set up the receiver, before RSSI and the channel count
constexpr Edit kBetaflightEdits[] = {
    {"mk/source.mk", "            rx/rx.c \\\n",
     "            neatpilot/np_net.c \\\n            neatpilot/betaflight_rx_neatpilot.c \\\n",
     Place::After},
    {"src/main/rx/rx.c", "#include \"rx/rx.h\"\n",
     "#include \"neatpilot/betaflight_rx_neatpilot.h\"\n", Place::After},
    {"src/main/rx/rx.c", "#if defined(USE_ADC)\n    if (featureIsEnabled(FEATURE_RSSI_ADC)) {",
     "    neatpilotRxInit(&rxRuntimeState); /* neatpilot: the network over the receiver */\n\n",
     Place::Before},
};

// INAV 9: the sources in COMMON_SRC, the header, and the init before the channel count
constexpr Edit kInavEdits[] = {
    {"src/main/CMakeLists.txt", "    rx/rx.c\n",
     "    neatpilot/np_net.c\n    neatpilot/inav_rx_neatpilot.c\n", Place::After},
    {"src/main/rx/rx.c", "#include \"rx/rx.h\"\n", "#include \"neatpilot/inav_rx_neatpilot.h\"\n",
     Place::After},
    {"src/main/rx/rx.c",
     "    rxChannelCount = MIN(MAX_SUPPORTED_RC_CHANNEL_COUNT, rxRuntimeConfig.channelCount);\n}",
     "    neatpilotRxInit(&rxRuntimeConfig); /* neatpilot: the network over the receiver */\n\n",
     Place::Before},
};

// Betaflight's SITL before master's scheduling fixes (2025.12): it samples the virtual gyro at
// 8 kHz and holds each task's longest measured time as its estimate, so on a host that preempts
// its threads the scheduler starves MSP and the system task to a few hertz (MSP replies late by
// 100 ms to 1 s, gyro calibration does not end). A SITL build gets master's two fixes: the
// virtual gyro at 1 kHz and a task's measured time capped at 100 us for its estimate.
constexpr Edit kBetaflightSitlEdits[] = {
    {"src/main/scheduler/scheduler.c",
     "            if (taskExecutionTimeUs > (selectedTask->anticipatedExecutionTime >> "
     "TASK_EXEC_TIME_SHIFT)) {\n"
     "                selectedTask->anticipatedExecutionTime = taskExecutionTimeUs << "
     "TASK_EXEC_TIME_SHIFT;\n",
     "            /* neatpilot (SITL): a preempted task's time caps at 100 us for its estimate */\n"
     "            const timeUs_t taskExecutionEstimateUs = MIN(taskExecutionTimeUs, "
     "(timeUs_t)100);\n"
     "            if (taskExecutionEstimateUs > (selectedTask->anticipatedExecutionTime >> "
     "TASK_EXEC_TIME_SHIFT)) {\n"
     "                selectedTask->anticipatedExecutionTime = taskExecutionEstimateUs << "
     "TASK_EXEC_TIME_SHIFT;\n",
     Place::Instead, "TASK_EXEC_TIME_CLAMP_US"},
    {"src/main/sensors/gyro_init.c",
     "    gyroSensor->gyroDev.gyroSampleRateHz = gyroSetSampleRate(&gyroSensor->gyroDev);\n",
     "#ifdef USE_VIRTUAL_GYRO\n"
     "    /* neatpilot (SITL): the simulator's gyro sampled at 1 kHz, not a real sensor's 8 */\n"
     "    if (gyroSensor->gyroDev.gyroHardware == GYRO_VIRTUAL) {\n"
     "        gyroSensor->gyroDev.gyroSampleRateHz = 1000;\n"
     "        gyroSensor->gyroDev.accSampleRateHz = 1000;\n"
     "        gyroSensor->gyroDev.gyroRateKHz = GYRO_RATE_1_kHz;\n"
     "    } else\n"
     "#endif\n"
     "    {\n"
     "        gyroSensor->gyroDev.gyroSampleRateHz = gyroSetSampleRate(&gyroSensor->gyroDev);\n"
     "    }\n",
     Place::Instead, "VIRTUAL_GYRO_SAMPLE_RATE_HZ"},
    // 2025.12's SITL installs its receiver's functions when the first RC packet comes, over
    // the glue's: the glue wraps them again then (master sets its receiver up in rxInit)
    {"src/platform/SIMULATOR/sitl.c",
     "                rxRuntimeState.rcFrameStatusFn = rxRCFrameStatus;\n",
     "                { /* neatpilot: the network over the receiver SITL has just set up */\n"
     "                    extern void neatpilotRxInit(rxRuntimeState_t *state);\n"
     "                    neatpilotRxInit(&rxRuntimeState);\n"
     "                }\n",
     Place::After, nullptr, true},
};

std::vector<Edit> editsFor(Firmware f, bool sitl) {
  if (f == Firmware::Inav) return {std::begin(kInavEdits), std::end(kInavEdits)};
  std::vector<Edit> edits(std::begin(kBetaflightEdits), std::end(kBetaflightEdits));
  if (sitl)
    edits.insert(edits.end(), std::begin(kBetaflightSitlEdits), std::end(kBetaflightSitlEdits));
  return edits;
}

// every file an integration of either kind may have edited: what revert restores
std::set<std::string> editableFiles(Firmware f) {
  std::set<std::string> files;
  for (const auto& e : editsFor(f, true)) files.insert(e.file);
  return files;
}

std::string glueName(Firmware f) {
  return f == Firmware::Betaflight ? "betaflight_rx_neatpilot" : "inav_rx_neatpilot";
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw TreeError("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// git as the tree cannot steer it: a checkout's own configuration may name programs to run
// (core.fsmonitor on every status, hooks, external diff drivers and text conversions)
std::vector<std::string> gitIn(const std::string& tree) {
  return {
      "git", "-c", "core.fsmonitor=false", "-c", "core.hooksPath=/dev/null", "-c", "diff.external=",
      "-C",  tree};
}

// git in the tree, from an argument vector; throws with git's own words on failure
std::string git(const std::string& tree, std::vector<std::string> args, bool may_fail = false) {
  std::vector<std::string> argv = gitIn(tree);
  argv.insert(argv.end(), args.begin(), args.end());
  std::string log;
  const int rc = runProgram(argv, log, 120);
  if (rc != 0 && !may_fail) {
    throw TreeError("git " + args.front() + " in " + tree + " failed: " + log);
  }
  return log;
}

// a path neatpilot writes or removes in the tree, through no symbolic link on the way: a
// tracked link would send the writes (or the removal) outside the tree
void refuseLinks(const fs::path& root, const std::string& relative) {
  fs::path at = root;
  for (const auto& part : fs::path(relative)) {
    at /= part;
    if (fs::is_symlink(fs::symlink_status(at))) {
      throw TreeError(at.string() +
                      " is a symbolic link; neatpilot writes only inside the tree "
                      "and will not follow it");
    }
  }
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

std::string versionOf(const fs::path& tree, Firmware f) {
  if (f == Firmware::Betaflight) {
    const fs::path v = tree / "src/main/build/version.h";
    if (!fs::exists(v))
      throw TreeError(tree.string() + " has no src/main/build/version.h: not a Betaflight tree");
    const std::string text = readFile(v);
    if (text.find("#define FC_FIRMWARE_NAME            \"Betaflight\"") == std::string::npos &&
        text.find("\"Betaflight\"") == std::string::npos) {
      throw TreeError(v.string() + " does not name Betaflight");
    }
    auto number = [&](const std::string& key) {
      const auto at = text.find("#define " + key);
      if (at == std::string::npos) throw TreeError(v.string() + " lacks " + key);
      return std::stoi(text.substr(at + 8 + key.size()));
    };
    const int year = number("FC_VERSION_YEAR"), month = number("FC_VERSION_MONTH");
    const int patch = number("FC_VERSION_PATCH_LEVEL");
    const std::string version =
        std::to_string(year) + "." + std::to_string(month) + "." + std::to_string(patch);
    if (year * 100 + month < 202512) {
      throw TreeError("Betaflight " + version +
                      " is older than the versions neatpilot's integration knows (2025.12 and "
                      "later: its receiver and build layout changed before that)");
    }
    return version;
  }
  const fs::path c = tree / "CMakeLists.txt";
  if (!fs::exists(c)) throw TreeError(tree.string() + " has no CMakeLists.txt: not an INAV tree");
  const std::string text = readFile(c);
  const auto at = text.find("project(INAV VERSION ");
  if (at == std::string::npos) throw TreeError(c.string() + " does not declare project(INAV ...)");
  const auto start = at + 21;
  const std::string version = text.substr(start, text.find(')', start) - start);
  if (version.rfind("9.", 0) != 0) {
    throw TreeError("INAV " + version + ": neatpilot's integration knows INAV 9.x only");
  }
  return version;
}

// what git reports as changed, tracked or not (ignored files, such as build output, excluded)
std::vector<std::string> changedPaths(const std::string& tree) {
  std::vector<std::string> out;
  for (const auto& l : lines(git(tree, {"status", "--porcelain", "--untracked-files=all"}))) {
    if (l.size() > 3) out.push_back(l.substr(3));
  }
  return out;
}

void runLogged(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s,
               const std::string& what) {
  std::string log;
  const int rc = runProgram(argv, log, timeout_s);
  std::ofstream out(log_path, std::ios::app);
  out << "$";
  for (const auto& a : argv) out << " " << a;
  out << "\n" << log << "\n";
  if (rc != 0) {
    // the end of the log says why; the whole of it is in the file
    const std::size_t tail = std::min<std::size_t>(log.size(), 3000);
    throw TreeError(what + " failed (exit " + std::to_string(rc) + "); the last lines:\n" +
                    log.substr(log.size() - tail) + "\nthe whole log: " + log_path);
  }
}

ImageSizes sizesOf(const std::string& elf, bool arm) {
  std::string log;
  const std::string tool = arm ? "arm-none-eabi-size" : "size";
  if (runProgram({tool, elf}, log, 60) != 0) throw TreeError(tool + " " + elf + " failed: " + log);
  std::istringstream in(log);
  std::string header;
  std::getline(in, header);
  ImageSizes s;
  if (!(in >> s.text >> s.data >> s.bss))
    throw TreeError("cannot read " + tool + "'s output: " + log);
  return s;
}

std::string newest(const fs::path& dir, const std::string& prefix, const std::string& suffix) {
  std::string best;
  fs::file_time_type best_time{};
  if (!fs::is_directory(dir)) return best;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || name.size() < suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    if (best.empty() || e.last_write_time() > best_time) {
      best = e.path().string();
      best_time = e.last_write_time();
    }
  }
  return best;
}

}  // namespace

std::optional<Firmware> firmwareFromName(std::string_view name) {
  if (name == "betaflight") return Firmware::Betaflight;
  if (name == "inav") return Firmware::Inav;
  return std::nullopt;
}

const char* firmwareName(Firmware f) {
  return f == Firmware::Betaflight ? "betaflight" : "inav";
}

TreeInfo inspectTree(const std::string& tree, Firmware firmware, bool require_clean) {
  if (!fs::is_directory(tree)) throw TreeError(tree + " is not a directory");
  std::string log;
  auto top = gitIn(tree);
  top.insert(top.end(), {"rev-parse", "--show-toplevel"});
  if (runProgram(top, log, 60) != 0) {
    throw TreeError(tree +
                    " is not a git checkout (neatpilot needs git to see that the tree is "
                    "clean and to revert its edits)");
  }
  // git status paths are the top directory's: a subdirectory would not match the edits
  log.erase(log.find_last_not_of(" \n\r\t") + 1);
  std::error_code ec;
  if (!fs::equivalent(fs::path(log), fs::path(tree), ec)) {
    throw TreeError(tree + " is inside the checkout " + log + ": give its top directory");
  }
  TreeInfo info;
  info.version = versionOf(tree, firmware);
  const auto head = lines(git(tree, {"rev-parse", "--short=10", "HEAD"}));
  info.commit = head.empty() ? "" : head.front();
  if (!require_clean) return info;
  const auto changed = changedPaths(tree);
  const auto ours = editableFiles(firmware);
  bool only_ours = !changed.empty();
  for (const auto& p : changed) {
    if (!ours.count(p) && p.rfind(std::string(kIntegrationDir) + "/", 0) != 0) only_ours = false;
  }
  if (only_ours && fs::is_directory(fs::path(tree) / kIntegrationDir)) {
    info.integrated = true;
    return info;
  }
  if (!changed.empty()) {
    std::string list;
    for (std::size_t i = 0; i < changed.size() && i < 5; ++i) list += "\n  " + changed[i];
    if (changed.size() > 5) list += "\n  ...";
    throw TreeError(tree + " has changes git sees (" + std::to_string(changed.size()) +
                    " paths):" + list +
                    "\nneatpilot patches only a clean checkout, so its revert can restore it: "
                    "commit or stash them first");
  }
  return info;
}

std::vector<std::string> integrationSources(Firmware firmware, const std::string& prefix) {
  const std::string glue = glueName(firmware);
  return {prefix + "_net.c", prefix + "_net.h", glue + ".c", glue + ".h"};
}

Integration integrate(const std::string& tree, Firmware firmware, const std::string& export_dir,
                      const std::string& prefix, bool sitl) {
  const fs::path root(tree);
  const auto sources = integrationSources(firmware, prefix);
  for (const auto& s : sources) {
    if (!fs::exists(fs::path(export_dir) / s)) {
      throw TreeError(export_dir + " lacks " + s + " (export the pilot again with this neatpilot)");
    }
  }
  Integration result;
  // edits first, in memory: a missing anchor leaves the tree untouched
  std::vector<std::pair<std::string, std::string>> edited;
  for (const auto& e : editsFor(firmware, sitl)) {
    if (e.optional && (!fs::exists(root / e.file) ||
                       readFile(root / e.file).find(e.anchor) == std::string::npos)) {
      continue;
    }
    if (!fs::exists(root / e.file)) {
      throw TreeError(std::string("this ") + firmwareName(firmware) + " tree has no " + e.file +
                      ": a version its integration does not know");
    }
    if (e.present && readFile(root / e.file).find(e.present) != std::string::npos) continue;
    auto it = std::find_if(edited.begin(), edited.end(),
                           [&](const auto& f) { return f.first == e.file; });
    if (it == edited.end()) {
      edited.emplace_back(e.file, readFile(root / e.file));
      it = edited.end() - 1;
    }
    std::string& text = it->second;
    const auto at = text.find(e.anchor);
    if (at == std::string::npos) {
      throw TreeError(std::string("this ") + firmwareName(firmware) + " tree's " + e.file +
                      " lacks the line neatpilot hooks into (\"" +
                      std::string(e.anchor).substr(0, std::string(e.anchor).find('\n')) +
                      "\"): a version its integration does not know");
    }
    const std::size_t anchor_size = std::string_view(e.anchor).size();
    if (e.place == Place::Instead) {
      text.replace(at, anchor_size, e.text);
    } else {
      text.insert(e.place == Place::After ? at + anchor_size : at, e.text);
    }
  }
  refuseLinks(root, kIntegrationDir);
  for (const auto& [file, text] : edited) refuseLinks(root, file);
  const fs::path dir = root / kIntegrationDir;
  fs::create_directories(dir);
  for (const auto& s : sources) {
    fs::copy_file(fs::path(export_dir) / s, dir / s, fs::copy_options::overwrite_existing);
    result.added.push_back(std::string(kIntegrationDir) + "/" + s);
  }
  for (const auto& [file, text] : edited) {
    writeTextFile((root / file).string(), text);
    result.edited.push_back(file);
  }
  std::vector<std::string> diff{"diff", "--no-ext-diff", "--no-textconv", "--"};
  diff.insert(diff.end(), result.edited.begin(), result.edited.end());
  result.edits_patch = git(tree, diff);
  result.patch = result.edits_patch;
  for (const auto& a : result.added) {
    // --no-index exits 1 when the files differ, which a new file always does
    result.patch += git(
        tree, {"diff", "--no-ext-diff", "--no-textconv", "--no-index", "--", "/dev/null", a}, true);
  }
  return result;
}

std::vector<std::string> revertIntegration(const std::string& tree, Firmware firmware) {
  std::vector<std::string> done;
  const auto changed = changedPaths(tree);
  std::set<std::string> restore;
  for (const auto& file : editableFiles(firmware)) {
    if (std::find(changed.begin(), changed.end(), file) != changed.end()) restore.insert(file);
  }
  if (!restore.empty()) {
    std::vector<std::string> args{"checkout", "HEAD", "--"};
    args.insert(args.end(), restore.begin(), restore.end());
    git(tree, args);
    done.insert(done.end(), restore.begin(), restore.end());
  }
  refuseLinks(fs::path(tree), kIntegrationDir);
  const fs::path dir = fs::path(tree) / kIntegrationDir;
  if (fs::exists(dir)) {
    fs::remove_all(dir);
    done.emplace_back(std::string(kIntegrationDir) + "/");
  }
  return done;
}

TargetBuild buildTarget(const std::string& tree, Firmware firmware, const std::string& target,
                        int jobs, const std::string& log_path) {
  const auto start = std::chrono::steady_clock::now();
  const bool sitl = target == "SITL";
  const fs::path root = fs::absolute(tree);
  const std::string j = "-j" + std::to_string(std::max(1, jobs));
  TargetBuild b;
  constexpr double kTimeout = 3600;
  if (!sitl && !onPath("arm-none-eabi-gcc")) {
    throw TreeError(
        "arm-none-eabi-gcc is not on PATH (Debian: apt install gcc-arm-none-eabi "
        "libnewlib-arm-none-eabi)");
  }
  if (firmware == Firmware::Betaflight) {
    std::vector<std::string> argv{"make", "-C", root.string(), target, j};
    const bool own_toolchain = !newest(root / "tools", "arm-gnu-toolchain-", "").empty();
    if (!own_toolchain && (!sitl || onPath("arm-none-eabi-gcc"))) {
      // Betaflight pins the toolchain it downloads (make arm_sdk_install); without it the
      // arm-none-eabi-gcc on PATH builds, with the pin set to its version, if it is new
      // enough for the line's C: 2025.12 builds with GCC 12, master (2026 on) uses C23 enums
      // with a fixed type, which need GCC 13. 2025.12's make checks the pin even for SITL.
      std::string version;
      runProgram({"arm-none-eabi-gcc", "-dumpversion"}, version, 30);
      version.erase(version.find_last_not_of(" \n\r\t") + 1);
      const std::string line = versionOf(root, firmware);
      const int needed = std::atoi(line.c_str()) >= 2026 ? 13 : 12;
      if (!sitl && std::atoi(version.c_str()) < needed) {
        throw TreeError(
            "Betaflight " + line + "'s board targets need GCC " + std::to_string(needed) +
            " or later" +
            (needed == 13 ? " (its sources use C23 enums with a fixed type)" : std::string()) +
            "; the arm-none-eabi-gcc on PATH is " + version +
            ". Run `make arm_sdk_install` in the tree for the toolchain Betaflight "
            "pins, then build again (Betaflight 2025.12, the maintenance line, builds with "
            "GCC 12)");
      }
      argv.push_back("GCC_REQUIRED_VERSION=" + version);
    }
    runLogged(argv, log_path, kTimeout, "make " + target);
    b.elf = (root / "obj/main" / ("betaflight_" + target + ".elf")).string();
    if (!sitl) b.hex = newest(root / "obj", "betaflight_", "_" + target + ".hex");
  } else {
    if (!onPath("ruby")) {
      throw TreeError("INAV's build runs ruby for its settings (Debian: apt install ruby)");
    }
    const fs::path build = root / (sitl ? "build_SITL" : "build");
    if (!sitl) {
      // INAV's settings generator preprocesses C++ with arm-none-eabi-g++ for board targets
      fs::create_directories(build);
      const fs::path probe = build / "neatpilot_cxx_probe.cpp";
      std::ofstream(probe) << "#include <cstddef>\n";
      std::string out;
      const int rc =
          runProgram({"arm-none-eabi-g++", "-E", probe.string(), "-o", "/dev/null"}, out, 60);
      fs::remove(probe);
      if (rc != 0) {
        throw TreeError(
            "INAV's board build needs arm-none-eabi-g++ with its C++ headers "
            "(Debian: apt install libstdc++-arm-none-eabi-newlib): " +
            out);
      }
    }
    std::vector<std::string> configure{"cmake", "-S",           root.string(),
                                       "-B",    build.string(), "-DCOMPILER_VERSION_CHECK=OFF"};
    if (sitl) configure.push_back("-DSITL=ON");
    runLogged(configure, log_path, kTimeout, "cmake (configure)");
    const std::string cmake_target = sitl ? "SITL.elf" : target;
    runLogged({"cmake", "--build", build.string(), "--target", cmake_target, "--", j}, log_path,
              kTimeout, "cmake --build --target " + cmake_target);
    b.elf = (build / "bin" / (target + ".elf")).string();
    if (!sitl) b.hex = newest(build, "inav_", "_" + target + ".hex");
  }
  if (!fs::exists(b.elf)) throw TreeError("the build left no " + b.elf);
  if (!sitl && b.hex.empty()) throw TreeError("the build of " + target + " left no .hex");
  b.sizes = sizesOf(b.elf, !sitl);
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return b;
}

}  // namespace fwexport
