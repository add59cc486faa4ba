#pragma once
// The JSON of one LoopMargins, shared by margins.json (loop_report.cpp) and tune.json
// (attitude_tune.cpp): every finite margin under its key, the others named in `absent`, since no
// output holds null or a non-finite number (reliability.md).
#include <nlohmann/json.hpp>

#include "swan/analysis/lti.hpp"

namespace swan::analysis_internal {

nlohmann::json MarginsJson(const LoopMargins& m);

}  // namespace swan::analysis_internal
