#include "io/summary.hpp"

#include <cmath>

namespace boomsph {

namespace {

double number(const nlohmann::json& j, const char* k) {
  return j.contains(k) && j[k].is_number() ? j[k].get<double>() : Verdict::kUnknown;
}

}  // namespace

std::optional<Verdict> read_verdict(const nlohmann::json& s, double threshold, double boom_x_end) {
  if (!s.is_object() || !(s.contains("failed") || s.contains("oil_escaped_fraction") || s.contains("verdict")))
    return std::nullopt;
  Verdict v;
  v.threshold = threshold;
  v.escaped_fraction = number(s, "oil_escaped_fraction");
  const double released = number(s, "oil_released"), early = number(s, "oil_escaped_in_transient");
  if (released > 0 && std::isfinite(early)) v.escaped_in_transient = early / released;
  v.transient_end = number(s, "transient_end");
  // a summary from before transient_end was written: the oil is taken to have reached the boom
  v.oil_reached_boom = !s.contains("transient_end") || !s["transient_end"].is_null();
  v.failure_time = number(s, "failure_time");
  // a summary from before the loss-rate rule was judged by the escaped fraction
  v.rule = s.contains("failure_rule") && s["failure_rule"].is_string() ? s["failure_rule"].get<std::string>()
                                                                       : std::string("escaped_fraction");
  if (const double r = number(s, "first_loss_rate"); std::isfinite(r)) v.first_loss_rate = r;
  if (const double r = number(s, "gross_loss_rate"); std::isfinite(r)) v.gross_loss_rate = r;
  if (const double w = number(s, "failure_window"); std::isfinite(w)) v.window = w;
  v.gross_loss_time = number(s, "gross_loss_time");
  v.max_loss_rate = number(s, "oil_loss_rate_max");
  if (s.contains("failure_mode")) {
    const auto& m = s["failure_mode"];
    if (m.is_string()) v.modes.push_back(m.get<std::string>());
    else if (m.is_array())
      for (const auto& e : m)
        if (e.is_string()) v.modes.push_back(e.get<std::string>());
  }
  v.boom_lost = s.contains("boom_lost") && s["boom_lost"].is_boolean() && s["boom_lost"].get<bool>();
  if (s.contains("tow_complete") && s["tow_complete"].is_boolean()) v.tow_complete = s["tow_complete"].get<bool>() ? 1 : 0;
  v.boom_x = number(s, "boom_x");
  if (v.tow_complete >= 0) v.boom_x_end = boom_x_end;
  VerdictKind k = VerdictKind::NoVerdict;
  if (!(s.contains("verdict") && s["verdict"].is_string() && verdict_kind_of_key(s["verdict"].get<std::string>(), k))) {
    const bool failed = s.contains("failed") && s["failed"].is_boolean() && s["failed"].get<bool>();
    k = failed ? VerdictKind::Failed : v.oil_reached_boom ? VerdictKind::Held : VerdictKind::NoVerdict;
  }
  v.kind = k;
  v.reason = NoVerdictReason::NoContact;
  if (!v.failed()) v.failure_time = Verdict::kUnknown, v.modes.clear();
  const std::string status = s.contains("status") && s["status"].is_string() ? s["status"].get<std::string>() : "finished";
  if (status != "finished") v.mark_unfinished(status);
  return v;
}

}  // namespace boomsph
