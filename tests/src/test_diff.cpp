// graze diff: conditions and the gate.
#include <gtest/gtest.h>

#include <sstream>

#include "campaign/diff.hpp"

namespace {

using graze::parse_conditions;
using nlohmann::json;

json summary(double mis, double p99) {
  return {{"schema", "graze.run/1"},
          {"routines", json::array({{{"routine", "sphere/mine/f64"}, {"misclassified", mis}, {"bits", {{"p99", p99}, {"mean", 1.0}, {"max", p99}}}}})}};
}

TEST(Diff, ParsesAbsoluteAndRelativeConditions) {
  auto c = parse_conditions("misclassified>0, bits.p99>+2,cracks>=1");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].path, "misclassified");
  EXPECT_EQ(c[0].op, ">");
  EXPECT_FALSE(c[0].relative);
  EXPECT_EQ(c[1].path, "bits.p99");
  EXPECT_TRUE(c[1].relative);
  EXPECT_EQ(c[1].value, 2.0);
  EXPECT_EQ(c[2].op, ">=");
}

TEST(Diff, RejectsBadConditions) {
  EXPECT_THROW(parse_conditions("misclassified"), std::invalid_argument);
  EXPECT_THROW(parse_conditions("bits.p99>two"), std::invalid_argument);
  EXPECT_THROW(parse_conditions(">3"), std::invalid_argument);
}

TEST(Diff, RelativeConditionComparesWithTheOldSummary) {
  std::ostringstream t;
  EXPECT_TRUE(graze::diff(summary(0, 10), summary(0, 11.5), parse_conditions("bits.p99>+2"), t).violations.empty());
  EXPECT_EQ(graze::diff(summary(0, 10), summary(0, 12.5), parse_conditions("bits.p99>+2"), t).violations.size(), 1u);
}

// A routine the baseline does not have: a relative condition has nothing to
// compare with and does not apply; an absolute one does, and says "new".
TEST(Diff, ARoutineWithoutABaselineIsNewNotComparedWithZero) {
  std::ostringstream t;
  const json none = {{"schema", "graze.run/1"}, {"routines", json::array()}};
  EXPECT_TRUE(graze::diff(none, summary(3, 10), parse_conditions("misclassified>+0"), t).violations.empty());
  const auto v = graze::diff(none, summary(3, 10), parse_conditions("misclassified>0"), t).violations;
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("(new: no baseline)"), std::string::npos) << v[0];
  EXPECT_NE(t.str().find("new"), std::string::npos);
}

TEST(Diff, AbsoluteConditionLooksAtTheNewSummary) {
  std::ostringstream t;
  EXPECT_EQ(graze::diff(summary(5, 1), summary(5, 1), parse_conditions("misclassified>0"), t).violations.size(), 1u);
  EXPECT_TRUE(graze::diff(summary(5, 1), summary(0, 1), parse_conditions("misclassified>0"), t).violations.empty());
}

TEST(Diff, MissingMetricsAreSkipped) {
  std::ostringstream t;
  EXPECT_TRUE(graze::diff(summary(0, 1), summary(0, 1), parse_conditions("cracks>0"), t).violations.empty());
}

}  // namespace
