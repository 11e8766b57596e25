// The case file's section readers (src/io/case_file.cpp): the rising speed of a tow and of a
// current share one reader, whose messages name each its own section, line and key; and the
// order the readers run in decides which of several errors a file is told about.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "io/case_file.hpp"

using namespace boomsph;

namespace {

// lines 1-11: a flume case without a boom
const std::string kFlume =
    "[resolution]\ndx = 0.1\n[[phases]]\nname = \"water\"\nrho0 = 1000.0\n[time]\nend = 1.0\n"
    "[flume]\nlength = 4.0\ndepth = 0.6\nwall_height = 1.0\n";
const std::string kBoom = "[boom]\nx0 = 3.0\nspeed = 0.3\n";  // lines 12-14 after kFlume
const std::string kCurrent = "[current]\nspeed = 0.5\n";       // lines 12-13 after kFlume

/// The message parse_case throws for `text`, or "" when it loads.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_case(text, "f.toml", sets);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CaseSections, RisingTowSpeedIsChecked) {
  EXPECT_EQ(error_of(kFlume + kBoom + "speed_max = 1.0\n"),
            "f.toml:15: key 'boom.speed_max': is the speed at which a rising tow ends: it needs boom.speed_ramp > 0");
  EXPECT_EQ(error_of(kFlume + kBoom + "speed_ramp = 0.01\nspeed_max = 0.2\n"),
            "f.toml:16: key 'boom.speed_max': must be at least boom.speed = 0.3 m/s (got 0.2)");
  EXPECT_EQ(error_of(kFlume + kBoom + "speed_ramp = 0.01\nspeed_max = 0.2\n", {"boom.speed_max=0.25"}),
            "f.toml (set on the command line): key 'boom.speed_max': must be at least boom.speed = 0.3 m/s (got 0.25)");
  EXPECT_EQ(error_of(kFlume + "[boom]\nx0 = 3.0\nspeed = -0.3\nspeed_ramp = 0.01\n"),
            "f.toml:15: key 'boom.speed_ramp': a rising tow goes toward -x: it needs boom.speed >= 0 (got -0.3)");
  const Case c = parse_case(kFlume + kBoom + "speed_ramp = 0.01\nspeed_max = 1.0\n", "f.toml");
  EXPECT_EQ(c.boom.speed_ramp, 0.01);
  EXPECT_EQ(c.boom.speed_max, 1.0);
  EXPECT_EQ(c.current.speed_ramp, 0.0);
  EXPECT_TRUE(std::isinf(c.current.speed_max));
}

TEST(CaseSections, RisingCurrentSpeedIsChecked) {
  EXPECT_EQ(error_of(kFlume + kCurrent + "speed_max = 1.0\n"),
            "f.toml:14: key 'current.speed_max': is the speed at which a rising current ends: it needs "
            "current.speed_ramp > 0");
  EXPECT_EQ(error_of(kFlume + kCurrent + "speed_ramp = 0.01\nspeed_max = 0.2\n"),
            "f.toml:15: key 'current.speed_max': must be at least current.speed = 0.5 m/s (got 0.2)");
  const Case c = parse_case(kFlume + kCurrent, "f.toml", {"current.speed_max=2", "current.speed_ramp=0.1"});
  EXPECT_EQ(c.current.speed_ramp, 0.1);
  EXPECT_EQ(c.current.speed_max, 2.0);
  EXPECT_EQ(c.boom.speed_ramp, 0.0);
  EXPECT_TRUE(std::isinf(c.boom.speed_max));
}

TEST(CaseSections, OneRisingSpeedAtATime) {
  EXPECT_EQ(error_of(kFlume + kBoom + "speed_ramp = 0.01\n" + kCurrent + "speed_ramp = 0.01\n"),
            "f.toml:18: key 'current.speed_ramp': a rising current with a rising tow (boom.speed_ramp): give one of them");
  EXPECT_EQ(error_of(kFlume + kBoom + "speed_ramp = 0.01\n" + kCurrent), "");
}

TEST(CaseSections, FirstErrorIsTold) {
  // a section's own checks against the sections read before it come before its unknown keys,
  // later sections' errors and unknown sections
  EXPECT_EQ(error_of(kFlume + kCurrent + "bogus = 1\n[wavemaker]\namplitude = 1\n[nosuch]\n"
                     "[[gauges]]\nname = \"g\"\ntype = \"nope\"\n"),
            "f.toml:12: section 'current': a current flume is periodic: it has no wave maker (remove [wavemaker])");
  // every section is read before an unknown one is reported, and that before a missing fluid
  EXPECT_EQ(error_of("[nosuch]\nx = 1\n[resolution]\ndx = 0.1\n[[phases]]\nname = \"water\"\nrho0 = 1000.0\n"
                     "[time]\nend = 1.0\n[[gauges]]\nname = \"g\"\ntype = \"nope\"\n"),
            "f.toml:12: key 'gauges[0].type': unknown gauge type 'nope' (pressure, velocity, elevation, front, discharge)");
  const std::string no_fluid = "[resolution]\ndx = 0.1\n[[phases]]\nname = \"water\"\nrho0 = 1000.0\n[time]\nend = 1.0\n";
  EXPECT_EQ(error_of(no_fluid + "[nosuch]\n"), "f.toml:8: unknown section [nosuch]");
  EXPECT_EQ(error_of(no_fluid), "f.toml: no fluid: add a [[fluid]] region or a [flume]");
}

TEST(CaseSections, OutputIntervalIsAtMostTheRun) {
  const Case c = parse_case("[resolution]\ndx = 0.1\n[[phases]]\nname = \"water\"\nrho0 = 1000.0\n[time]\nend = 1.0\n"
                            "output_interval = 5.0\n[[fluid]]\nphase = \"water\"\nmin = [0, 0]\nmax = [1, 1]\n",
                            "f.toml");
  EXPECT_EQ(c.output_interval, 1.0);
}
