#include <gtest/gtest.h>

#include "rt/cell/faults/inject_spec.hpp"

using rac::cell::FaultKind;
using rac::cell::InjectSpecError;
using rac::cell::parse_inject_spec;

TEST(InjectSpec, ParsesEveryExampleOfTheGrammar) {
  auto s = parse_inject_spec("alter-stall@cycle=120:35ms");
  EXPECT_EQ(s.kind, FaultKind::kAlterStall);
  EXPECT_EQ(s.cycle, 120u);
  EXPECT_DOUBLE_EQ(*s.millis, 35.0);
  s = parse_inject_spec("alter-squeeze@cycle=300:20ms");
  EXPECT_EQ(s.kind, FaultKind::kAlterSqueeze);
  s = parse_inject_spec("frame-corrupt@cycle=50");
  EXPECT_EQ(s.kind, FaultKind::kFrameCorrupt);
  EXPECT_FALSE(s.millis);
  s = parse_inject_spec("line-break@insertion=2,step=10");
  EXPECT_EQ(s.insertion, 2u);
  EXPECT_EQ(s.step, 10u);
  s = parse_inject_spec("sensor-freeze@insertion=1,step=5:200ms");
  EXPECT_DOUBLE_EQ(*s.millis, 200.0);
  s = parse_inject_spec("saturate@insertion=1,step=8:fz");
  EXPECT_EQ(s.axis, 2);
  s = parse_inject_spec("drift@insertion=3:2lb");
  EXPECT_DOUBLE_EQ(*s.pounds, 2.0);
  s = parse_inject_spec("nnc-stall@insertion=2,step=4:100ms");
  EXPECT_EQ(s.kind, FaultKind::kNncStall);
  EXPECT_EQ(s.text, "nnc-stall@insertion=2,step=4:100ms");
}

TEST(InjectSpec, RejectsBadSpecsWithTheReason) {
  const std::pair<const char*, const char*> cases[] = {
      {"alter-stall", "missing '@'"},
      {"warp@cycle=1", "unknown fault kind 'warp'"},
      {"alter-stall@cycle=1", "needs an argument"},
      {"alter-stall@cycle=x:5ms", "whole number"},
      {"alter-stall@cycle=0:5ms", "counts from 1"},
      {"alter-stall@cycle=5:5s", "number in ms"},
      {"alter-stall@cycle=5:-5ms", "out of range"},
      {"alter-stall@insertion=1:5ms", "needs cycle=N"},
      {"frame-corrupt@cycle=5:3ms", "takes no argument"},
      {"saturate@insertion=1,step=2:fq", "not one of fx"},
      {"line-break@insertion=1", "needs step=N"},
      {"drift@insertion=1,step=2:1lb", "does not take step=N"},
      {"line-break@insertion=1,insertion=2,step=1", "given twice"},
      {"line-break@speed=3,step=1", "unknown key 'speed'"},
      {"alter-stall@", "nothing after '@'"},
  };
  for (const auto& [spec, why] : cases) {
    try {
      (void)parse_inject_spec(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const InjectSpecError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << spec << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(spec), std::string::npos);
    }
  }
}
