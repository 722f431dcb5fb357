// An exported network built into a Betaflight or INAV checkout the user supplies: the checks
// that the tree is one neatpilot knows and is clean, the integration (the network and its glue
// copied into src/main/neatpilot/, three small edits that hook the glue into the receiver and
// the build, and for an older Betaflight's SITL two scheduling fixes), its revert, and the
// target's build with the tree's own make or CMake.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fwexport {

enum class Firmware { Betaflight, Inav };
std::optional<Firmware> firmwareFromName(std::string_view name);  // "betaflight", "inav"
const char* firmwareName(Firmware f);

/// A tree neatpilot will not touch, or a build that failed; the message says why.
class TreeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TreeInfo {
  std::string version;      // Betaflight's FC_VERSION_STRING parts, INAV's project VERSION
  std::string commit;       // HEAD, abbreviated
  bool integrated = false;  // holds neatpilot's integration (and nothing else changed)
};

/// Throws TreeError for a path that is not a git work tree of that firmware or whose version
/// neatpilot does not know (Betaflight 2025.12 and later, INAV 9). With `require_clean`, also
/// for a tree with any change git sees (tracked or untracked), unless the changes are exactly
/// neatpilot's integration (then `integrated` is set).
TreeInfo inspectTree(const std::string& tree, Firmware firmware, bool require_clean = true);

struct Integration {
  std::vector<std::string> edited;  // tree-relative paths
  std::vector<std::string> added;
  std::string edits_patch;  // unified diff of the edited files
  std::string patch;        // the same with the new files
};

/// The exported files an integration copies into the tree: the network and the firmware's glue.
std::vector<std::string> integrationSources(Firmware firmware, const std::string& prefix);

/// Copies `export_dir`'s network (`prefix`_net.c/.h) and glue into src/main/neatpilot/ and
/// applies the edits. For a `sitl` build of a Betaflight tree without master's SITL scheduling
/// fixes (2025.12), also those two (the virtual gyro at 1 kHz, a task's measured time capped at
/// 100 us for the scheduler's estimate), without which its SITL starves MSP on a host that
/// preempts it. The tree must be clean (inspectTree). Throws TreeError, with the tree untouched,
/// when a file or an edit's anchor is missing (a version the edits do not know).
Integration integrate(const std::string& tree, Firmware firmware, const std::string& export_dir,
                      const std::string& prefix, bool sitl);

/// Restores the edited files from HEAD and removes src/main/neatpilot/. Returns the paths it
/// restored or removed (empty when the tree held no integration).
std::vector<std::string> revertIntegration(const std::string& tree, Firmware firmware);

struct ImageSizes {
  long text = 0, data = 0, bss = 0;
  long flash() const { return text + data; }
  long ram() const { return data + bss; }
};

struct TargetBuild {
  std::string elf;  // absolute paths in the tree's build output
  std::string hex;  // empty for SITL
  ImageSizes sizes;
  double seconds = 0;
};

/// Builds `target` ("SITL" or a board target) with the tree's own build: Betaflight's make
/// (with GCC_REQUIRED_VERSION set to the arm-none-eabi-gcc found, when it differs from the
/// pinned one), INAV's CMake (build_SITL/ or build/, the directories its .gitignore names).
/// The tools' output is appended to `log_path`. Throws TreeError when the build fails.
TargetBuild buildTarget(const std::string& tree, Firmware firmware, const std::string& target,
                        int jobs, const std::string& log_path);

}  // namespace fwexport
