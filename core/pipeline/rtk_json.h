#pragma once
// The clock-offset evidence and the RTK self-check as JSON: report.json writes them per
// session and the RTK cache keeps them, so both read and write them in one place.
#include <nlohmann/json.hpp>

#include "rtk/clock_search.h"

namespace umf::pipeline {

nlohmann::json clockEvidenceJson(const rtk::ClockEvidence& evidence);
nlohmann::json selfCheckJson(const rtk::RtkSelfCheck& check);
/// Throw nlohmann's exceptions on a malformed object (the cache treats that as a miss).
rtk::ClockEvidence clockEvidenceFromJson(const nlohmann::json& j);
rtk::RtkSelfCheck selfCheckFromJson(const nlohmann::json& j);

}  // namespace umf::pipeline
