#pragma once
// Reading shared by the trace and keyframe files (sim/trace.cc, sim/trace_synth.cc).

#include <optional>

#include "tools/base/yaml_input.h"

namespace asmv::sim::internal {

/// A task's `finger_opening` (metres between the finger pads). Throws asmv::Error naming the
/// file, line and column when it is not a number, not finite, negative, or wider than
/// `max_opening_m` (when given).
double ReadFingerOpening(const YamlFile& file, const YAML::Node& node,
                         std::optional<double> max_opening_m);

}  // namespace asmv::sim::internal
