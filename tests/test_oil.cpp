// The boom meets the oil (and the forgiven transient starts) when an oil particle first comes
// within failure.contact_distance in front of the float's face, or once the face has passed
// where the oil was put (docs/model.md §4.2).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/case_file.hpp"
#include "flume/oil.hpp"
#include "flume/simulation.hpp"

#include "test_util.hpp"

using namespace boomsph;

namespace {

// A short flume with the oil `sources` ([[slick]] and [inlet] tables) and a boom whose face is at
// x0 - float_width / 2 = 1.85 m.
Case contact_case(const std::string& sources, const std::string& failure_keys = "",
                  const std::vector<std::string>& extra = {}) {
  return parse_case(fmt::format(fmt::runtime(R"toml(
[case]
name = "contact"
[resolution]
dx = 0.05
)toml" + tu::kWaterAndLightOil + R"toml(
[time]
end = 1.0
[flume]
length = 3.0
depth = 0.6
wall_height = 1.0
[boom]
x0 = 2.0
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
[failure]
{}
{}
)toml"),
                                failure_keys, sources),
                    "contact.toml", extra);
}

// A slick on the water from x = 0.5 m to x1.
std::string slick_to(double x1) { return fmt::format("[[slick]]\nphase = \"oil\"\nmin = [0.5, 0.6]\nmax = [{}, 0.7]\n", x1); }

// An inlet zone of width w centred at x.
std::string inlet_at(double x, double w) { return fmt::format("[inlet]\nphase = \"oil\"\nx = {}\nwidth = {}\n", x, w); }

// The tracker's contact time after one look at the initial state (-1: no contact).
double contact_at_start(double slick_x1, const std::string& failure_keys) {
  const Simulation sim(contact_case(slick_to(slick_x1), failure_keys));
  OilTracker oil(sim);
  oil.update(sim);
  return oil.t_contact();
}

}  // namespace

TEST(OilContact, StartsWithinTheContactDistanceOfTheFace) {
  // the slick's last particles lie dx/2 inside its box: 0.375 m and 0.675 m from the face
  EXPECT_EQ(contact_at_start(1.5, ""), 0.0);                          // default 0.5 m
  EXPECT_LT(contact_at_start(1.5, "contact_distance = 0.3"), 0.0);    // 0.375 m is beyond 0.3 m
  EXPECT_EQ(contact_at_start(1.2, "contact_distance = 0.7"), 0.0);
  EXPECT_LT(contact_at_start(1.2, ""), 0.0);                          // 0.675 m is beyond 0.5 m
}

TEST(OilContact, RuleAndSourceEdge) {
  // within the distance, or under the float (x_oil > x_face)
  EXPECT_TRUE(boom_meets_oil(5.0, 4.6, 0.5, 1.0));
  EXPECT_TRUE(boom_meets_oil(5.0, 5.1, 0.5, 1.0));
  EXPECT_FALSE(boom_meets_oil(5.0, 4.4, 0.5, 1.0));
  // a slick pushed ahead without touching: met once the face has passed where the oil was put
  EXPECT_FALSE(boom_meets_oil(7.6, 6.0, 0.5, 7.5));
  EXPECT_TRUE(boom_meets_oil(7.5, 6.0, 0.5, 7.5));
  // the tracker takes that edge from the initial slick and from the inlet zone
  EXPECT_DOUBLE_EQ(OilTracker(Simulation(contact_case(slick_to(1.5)))).x_source_min(), 0.5);
  EXPECT_DOUBLE_EQ(OilTracker(Simulation(contact_case(slick_to(1.5) + inlet_at(0.9, 0.4)))).x_source_min(), 0.5);
  EXPECT_DOUBLE_EQ(OilTracker(Simulation(contact_case(inlet_at(1.0, 0.4)))).x_source_min(), 0.8);
}

namespace {
// The verdict of a finished run, after one look at the initial state.
Verdict verdict_at_start(const std::string& sources, const std::vector<std::string>& sets = {}) {
  const Simulation sim(contact_case(sources, "", sets));
  OilTracker oil(sim);
  oil.update(sim);
  return oil.verdict(sim);
}
}  // namespace

TEST(OilVerdict, HeldFailedOrNoVerdict) {
  // oil 0.375 m in front of the face, none behind the boom: held
  const Verdict held = verdict_at_start(slick_to(1.5));
  EXPECT_EQ(held.kind, VerdictKind::Held);
  EXPECT_TRUE(held.oil_reached_boom);
  EXPECT_DOUBLE_EQ(held.escaped_fraction, 0.0);
  EXPECT_DOUBLE_EQ(held.threshold, 0.05);
  EXPECT_EQ(held.tow_complete, 1);  // x0 = 2 m is already past the default boom.x_end = 3 m
  EXPECT_TRUE(tow_words(held).empty());
  EXPECT_EQ(verdict_at_start(slick_to(1.5), {"boom.speed=0"}).tow_complete, -1);  // a boom that is not towed
  // oil 0.675 m away and the face not past it: the boom has not met it
  const Verdict far = verdict_at_start(slick_to(1.2));
  EXPECT_EQ(far.kind, VerdictKind::NoVerdict);
  EXPECT_EQ(far.reason, NoVerdictReason::NoContact);
  EXPECT_FALSE(far.oil_reached_boom);
  EXPECT_EQ(verdict_words(far).rfind(kNoContactVerdict, 0), 0u) << verdict_words(far);
  // every oil particle behind the trailing edge, above the float's bottom (y = 0.5 m): by the
  // escaped fraction's rule, all of it crossed at once, over the float
  const std::string behind = "[[slick]]\nphase = \"oil\"\nmin = [2.4, 0.6]\nmax = [2.8, 0.7]\n";
  const Verdict lost = verdict_at_start(behind, {"failure.rule=\"escaped_fraction\""});
  EXPECT_EQ(lost.rule, "escaped_fraction");
  EXPECT_EQ(lost.kind, VerdictKind::Failed);
  EXPECT_DOUBLE_EQ(lost.failure_time, 0.0);
  EXPECT_EQ(lost.modes, std::vector<std::string>{"splash_over"});
  EXPECT_DOUBLE_EQ(lost.escaped_fraction, 1.0);
  // by the loss rate, nothing crossed the trailing plane: the boom never held that oil
  const Verdict never = verdict_at_start(behind);
  EXPECT_EQ(never.rule, "loss_rate");
  EXPECT_EQ(never.kind, VerdictKind::NoVerdict);
  EXPECT_FALSE(never.oil_reached_boom);
  // three different verdicts, three different sentences
  EXPECT_NE(verdict_words(held), verdict_words(far));
  EXPECT_NE(verdict_words(held), verdict_words(lost));
}

// A towed boom: the tow is complete once the boom has reached boom.x_end, and the verdict says so.
TEST(OilVerdict, TowCompleteOnceTheBoomReachesItsEnd) {
  const Verdict cut = verdict_at_start(slick_to(1.5), {"boom.speed=0.5", "boom.x_end=1.0"});
  EXPECT_EQ(cut.kind, VerdictKind::Held);
  EXPECT_EQ(cut.tow_complete, 0);  // at x0 = 2 m, not yet at 1 m
  EXPECT_DOUBLE_EQ(cut.boom_x, 2.0);
  EXPECT_DOUBLE_EQ(cut.boom_x_end, 1.0);
  EXPECT_NE(tow_words(cut), "");
  const Verdict whole = verdict_at_start(slick_to(1.5), {"boom.speed=0.5", "boom.x_end=2.0"});
  EXPECT_EQ(whole.tow_complete, 1);  // x_end = x0: already there
  EXPECT_EQ(tow_words(whole), "");
}
