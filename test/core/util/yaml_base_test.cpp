// loadYamlWithBase: a file over its base (maps merged key by key, lists and scalars replaced), chains,
// and the refusals that name the file: a missing base, a cycle, a base that names no file.
#include "asc_fish/core/util/yaml_base.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

class YamlBase : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / "yaml_base_test";
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "sub");
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // The message of the refusal of `path`; fails the test if it loads.
  static std::string refusal(const std::string& path) {
    try {
      loadYamlWithBase(path, "test file");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded";
    return "";
  }
  fs::path dir_;
};

TEST_F(YamlBase, AChildOverridesItsBaseAndMergesNestedMapsKeyByKey) {
  write("base.yaml", "rounds: 3\nseed: 1\nes: {sigma: 0.03, population: 16}\nhidden: [32, 32]\n");
  const YAML::Node n = loadYamlWithBase(write("child.yaml", "base: base.yaml\nseed: 7\nes: {sigma: 0.1}\nhidden: [8]\n"),
                                        "test file");
  EXPECT_FALSE(n["base"]);
  EXPECT_EQ(n["rounds"].as<int>(), 3);        // inherited
  EXPECT_EQ(n["seed"].as<int>(), 7);          // overridden
  EXPECT_EQ(n["es"]["sigma"].as<double>(), 0.1);
  EXPECT_EQ(n["es"]["population"].as<int>(), 16);  // the nested map merged, not replaced
  ASSERT_EQ(n["hidden"].size(), 1u);          // a list replaced whole
  EXPECT_EQ(n["hidden"][0].as<int>(), 8);
}

TEST_F(YamlBase, AFileWithoutBaseIsReadAsItIs) {
  const YAML::Node n = loadYamlWithBase(write("plain.yaml", "a: 1\nb: {c: 2}\n"), "test file");
  EXPECT_EQ(n["a"].as<int>(), 1);
  EXPECT_EQ(n["b"]["c"].as<int>(), 2);
}

TEST_F(YamlBase, AChainMergesFromTheFirstBaseOnAndBasesAreRelativeToTheirOwnFolder) {
  write("root.yaml", "a: 1\nb: 1\nc: 1\nm: {x: 1, y: 1, z: 1}\n");
  write("sub/middle.yaml", "base: ../root.yaml\nb: 2\nm: {y: 2}\n");
  const YAML::Node n = loadYamlWithBase(write("sub/leaf.yaml", "base: middle.yaml\nc: 3\nm: {z: 3}\n"), "test file");
  EXPECT_EQ(n["a"].as<int>(), 1);
  EXPECT_EQ(n["b"].as<int>(), 2);
  EXPECT_EQ(n["c"].as<int>(), 3);
  EXPECT_EQ(n["m"]["x"].as<int>(), 1);
  EXPECT_EQ(n["m"]["y"].as<int>(), 2);
  EXPECT_EQ(n["m"]["z"].as<int>(), 3);
}

TEST_F(YamlBase, APathKeyFromABaseStillNamesTheSameFile) {
  write("data.yaml", "x: 1\n");
  write("base.yaml", "file: data.yaml\n");
  const std::string leaf = write("sub/leaf.yaml", "base: ../base.yaml\n");
  const YAML::Node n = loadYamlWithBase(leaf, "test file", {}, {"file"});
  EXPECT_EQ(n["file"].as<std::string>(), "../data.yaml");  // relative to sub/, as the child's own would be
  EXPECT_TRUE(fs::exists(dir_ / "sub" / n["file"].as<std::string>()));
  // The child's own value is left as it wrote it.
  EXPECT_EQ(loadYamlWithBase(write("sub/own.yaml", "base: ../base.yaml\nfile: mine.yaml\n"), "test file", {}, {"file"})["file"]
                .as<std::string>(),
            "mine.yaml");
}

TEST_F(YamlBase, AMissingBaseIsRefusedNamingItAndTheFileThatNamesIt) {
  const std::string child = write("child.yaml", "base: nowhere.yaml\na: 1\n");
  const std::string why = refusal(child);
  EXPECT_NE(why.find("child.yaml"), std::string::npos) << why;
  EXPECT_NE(why.find("nowhere.yaml"), std::string::npos) << why;
  EXPECT_NE(why.find("does not exist"), std::string::npos) << why;
}

TEST_F(YamlBase, ACycleIsRefusedWithTheChain) {
  write("a.yaml", "base: b.yaml\n");
  write("b.yaml", "base: sub/../a.yaml\n");
  const std::string why = refusal((dir_ / "a.yaml").string());
  EXPECT_NE(why.find("cycle"), std::string::npos) << why;
  EXPECT_NE(why.find("b.yaml"), std::string::npos) << why;
  EXPECT_NE(refusal(write("self.yaml", "base: self.yaml\n")).find("cycle"), std::string::npos);
}

TEST_F(YamlBase, ABaseThatNamesNoFileIsRefused) {
  EXPECT_NE(refusal(write("list.yaml", "base: [a.yaml]\n")).find("'base' must name a file"), std::string::npos);
  EXPECT_NE(refusal(write("empty.yaml", "base: ''\n")).find("'base' must name a file"), std::string::npos);
}

TEST_F(YamlBase, TheCheckSeesEveryFileOfTheChainByItsOwnName) {
  write("base.yaml", "known: 1\nbad_key: 2\n");
  const std::string child = write("child.yaml", "base: base.yaml\nknown: 3\n");
  try {
    loadYamlWithBase(child, "test file", [](const YAML::Node& node, const std::string& file) {
      if (node["bad_key"]) throw std::invalid_argument(file + ": unknown key 'bad_key'");
    });
    ADD_FAILURE() << "the base's unknown key passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("base.yaml: unknown key 'bad_key'"), std::string::npos) << e.what();
  }
}

}  // namespace
