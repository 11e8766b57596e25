// The boom meets the oil (and the forgiven transient starts) when an oil particle first comes
// within failure.contact_distance in front of the float's face, or once the face has passed
// where the oil was put (docs/model.md §4.2).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/case_file.hpp"
#include "flume/oil.hpp"
#include "flume/simulation.hpp"

using namespace boomsph;

namespace {

// A short flume with the oil `sources` ([[slick]] and [inlet] tables) and a boom whose face is at
// x0 - float_width / 2 = 1.85 m.
Case contact_case(const std::string& sources, const std::string& failure_keys = "") {
  return parse_case(fmt::format(R"toml(
[case]
name = "contact"
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[[phases]]
name = "oil"
rho0 = 850.0
nu = 3.32e-6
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
)toml",
                                failure_keys, sources),
                    "contact.toml");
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
// The verdict line of a finished run, after one look at the initial state.
std::string outcome_at_start(const std::string& sources) {
  const Simulation sim(contact_case(sources));
  OilTracker oil(sim);
  oil.update(sim);
  return oil.outcome(oil.account(sim));
}
}  // namespace

TEST(OilOutcome, SaysHeldFailedOrNoVerdict) {
  // oil 0.375 m in front of the face, none behind the boom: held
  EXPECT_EQ(outcome_at_start(slick_to(1.5)),
            "the boom held the oil: 0.0% of the released oil escaped (it fails beyond 5% after the initial transient)");
  // oil 0.675 m away and the face not past it: the boom has not met it
  EXPECT_EQ(outcome_at_start(slick_to(1.2)).rfind("no verdict: the oil never reached the boom", 0), 0u);
  // every oil particle behind the trailing edge, above the float's bottom (y = 0.5 m): all of it
  // crossed at once, over the float
  EXPECT_EQ(outcome_at_start("[[slick]]\nphase = \"oil\"\nmin = [2.4, 0.6]\nmax = [2.8, 0.7]\n"),
            "the boom failed at t = 0.00 s (splash over); 100.0% of the released oil escaped");
}
