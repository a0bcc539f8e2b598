// ParamErrors: a node refuses once, naming every bad parameter with what is wrong with it.
#include "asc_fish/core/util/param_errors.h"

#include <gtest/gtest.h>

using namespace asc_fish;

TEST(ParamErrors, NoneIsEmpty) {
  const ParamErrors e;
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(e.message(), "");
}

TEST(ParamErrors, OneProblemKeepsItsMessage) {
  ParamErrors e;
  e.add("rate", "parameter ~rate = -1 is out of range [0, 10]");
  EXPECT_FALSE(e.empty());
  EXPECT_EQ(e.message(), "parameter ~rate = -1 is out of range [0, 10]");
}

TEST(ParamErrors, SeveralAreAllNamedOnOneLineInTheOrderFound) {
  ParamErrors e;
  e.add("rate", "parameter ~rate = -1 is out of range [0, 10]");
  e.add("mode", "parameter ~mode = 'turbo' must be 'paced' or 'lockstep'");
  EXPECT_EQ(e.size(), 2u);
  EXPECT_EQ(e.names(), (std::vector<std::string>{"rate", "mode"}));
  EXPECT_EQ(e.message(),
            "2 bad parameters: parameter ~rate = -1 is out of range [0, 10]; "
            "parameter ~mode = 'turbo' must be 'paced' or 'lockstep'");
  EXPECT_EQ(e.message().find('\n'), std::string::npos);
}

TEST(ParamErrors, AParameterKeepsItsFirstProblem) {
  // A required file that is not set is then also unreadable: only the first is the reason.
  ParamErrors e;
  e.add("task", "parameter ~task is required but not set");
  e.add("task", "parameter ~task = '': no such file");
  EXPECT_EQ(e.size(), 1u);
  EXPECT_TRUE(e.has("task"));
  EXPECT_FALSE(e.has("mode"));
  EXPECT_EQ(e.message(), "parameter ~task is required but not set");
}
