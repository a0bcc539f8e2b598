// The YAML helpers every config reader uses: a file that cannot be read names itself and what it
// was to hold, in the reader's own error type; an unknown key is named with its path.
#include "asc_fish/core/util/yaml_file.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/task.h"

using namespace asc_fish;

TEST(YamlFile, AFileThatCannotBeReadIsNamedInTheReadersErrorType) {
  try {
    loadTaskSpec("/nonexistent/task.yaml");
    ADD_FAILURE() << "a missing task file was read";
  } catch (const TaskError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/task.yaml: cannot read task"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadCpgParams("/nonexistent/gait.yaml"), CpgParamError);
}

TEST(YamlFile, AnUnknownKeyIsNamedWithItsPrefix) {
  const YAML::Node n = YAML::Load("{x: 1, speeed: 2}");
  try {
    refuseUnknownKeys<std::invalid_argument>(n, {"x", "speed"}, "f.yaml", "start.");
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "f.yaml: unknown key 'start.speeed'");
  }
  EXPECT_NO_THROW(refuseUnknownKeys<std::invalid_argument>(n, {"x", "speeed"}, "f.yaml"));
}
