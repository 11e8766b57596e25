#pragma once
// The verdict as a run's summary.json records it (docs/model.md §4.6).
#include <nlohmann/json.hpp>
#include <optional>

#include "flume/verdict.hpp"

namespace boomsph {

/// The verdict that a run's summary.json records: its `verdict` key (for a summary written before
/// that key: `failed`, and `transient_end` for whether the oil reached the boom), the failure's
/// time and modes, the escaped fractions and the tow. A summary whose status is not "finished"
/// gives no verdict (NoVerdictReason::NotFinished). `threshold` is the case's failure.threshold and
/// `boom_x_end` its boom.x_end (for the words about the tow). nullopt for a summary that is not a
/// JSON object or has no oil account (a case without a boom).
std::optional<Verdict> read_verdict(const nlohmann::json& summary, double threshold,
                                    double boom_x_end = Verdict::kUnknown);

}  // namespace boomsph
