// The boom meets the oil (and the forgiven transient starts) when an oil particle first comes
// within failure.contact_distance in front of the float's face (docs/paper.md, "How failure is
// decided and named").
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "boomsph/case.hpp"
#include "boomsph/oil.hpp"
#include "boomsph/simulation.hpp"

using namespace boomsph;

namespace {

// A short flume with a slick on the water from x = 0.5 m to `slick_x1`, and a boom whose face
// is at x0 - float_width / 2 = 1.85 m.
std::string contact_case(double slick_x1, const std::string& failure_keys) {
  return fmt::format(R"toml(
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
[[slick]]
phase = "oil"
min = [0.5, 0.6]
max = [{}, 0.7]
[boom]
x0 = 2.0
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
[failure]
{}
)toml",
                     slick_x1, failure_keys);
}

// The tracker's contact time after one look at the initial state (-1: no contact).
double contact_at_start(double slick_x1, const std::string& failure_keys) {
  const Case c = parse_case(contact_case(slick_x1, failure_keys), "contact.toml");
  const Simulation sim(c);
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
  const Case slick = parse_case(contact_case(1.5, ""), "contact.toml");
  EXPECT_DOUBLE_EQ(OilTracker(Simulation(slick)).x_source_min(), 0.5);
  std::string with_inlet = contact_case(1.5, "");
  with_inlet += "[inlet]\nphase = \"oil\"\nx = 0.9\nwidth = 0.4\n";
  EXPECT_DOUBLE_EQ(OilTracker(Simulation(parse_case(with_inlet, "contact.toml"))).x_source_min(), 0.5);
  std::string inlet_only = contact_case(1.5, "");
  inlet_only.replace(inlet_only.find("[[slick]]"), inlet_only.find("[boom]") - inlet_only.find("[[slick]]"), "");
  inlet_only += "[inlet]\nphase = \"oil\"\nx = 1.0\nwidth = 0.4\n";
  EXPECT_DOUBLE_EQ(OilTracker(Simulation(parse_case(inlet_only, "contact.toml"))).x_source_min(), 0.8);
}
