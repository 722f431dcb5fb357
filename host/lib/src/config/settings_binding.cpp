#include "neatpilot/host/config/settings_binding.hpp"

namespace host {

// each in the file that binds those settings
void appendSimBoundDefaults(std::vector<BoundDefault>& out);
void appendNeatBoundDefaults(std::vector<BoundDefault>& out);
void appendHoverBoundDefaults(std::vector<BoundDefault>& out);
void appendWaypointBoundDefaults(std::vector<BoundDefault>& out);
void appendTakeoffLandBoundDefaults(std::vector<BoundDefault>& out);

std::vector<BoundDefault> allBoundDefaults() {
  std::vector<BoundDefault> out;
  appendSimBoundDefaults(out);
  appendNeatBoundDefaults(out);
  appendHoverBoundDefaults(out);
  appendWaypointBoundDefaults(out);
  appendTakeoffLandBoundDefaults(out);
  return out;
}

}  // namespace host
