#include "ik/ik_options.h"

#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::ik {
namespace {

IkOptions FromYaml(const std::string& yaml) {
  const Config config = Config::FromString("test.yaml", yaml);
  return ReadIkOptions(config.Section("ik"));
}

TEST(ReadIkOptions, DefaultsPass) {
  const IkOptions o = ReadIkOptions(ConfigNode::Detached("code", "ik"));
  EXPECT_EQ(o.method, "ceres");
  EXPECT_EQ(o.max_iterations, 10);
}

TEST(ReadIkOptions, ReadsKeys) {
  const IkOptions o = FromYaml(
      "ik:\n  method: analytic\n  loss: huber\n  loss_scale: 0.05\n"
      "  max_iterations: 4\n  twist_weight: 0.5\n");
  EXPECT_EQ(o.method, "analytic");
  EXPECT_EQ(o.loss, "huber");
  EXPECT_DOUBLE_EQ(o.loss_scale, 0.05);
  EXPECT_EQ(o.max_iterations, 4);
  EXPECT_DOUBLE_EQ(o.twist_weight, 0.5);
}

TEST(ReadIkOptions, RejectsUnknownKey) {
  try {
    FromYaml("ik:\n  max_iteration: 3\n");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_iteration"), std::string::npos)
        << e.what();
  }
}

TEST(ReadIkOptions, RejectsEachRule) {
  for (const char* bad : {"method: lbfgs",
                          "position_weight: 0",
                          "rotation_smoothness_weight: -1",
                          "root_smoothness_weight: -1",
                          "twist_weight: 0",
                          "loss: l1",
                          "loss_scale: 0",
                          "max_iterations: -1",
                          "function_tolerance: -1",
                          "gradient_tolerance: -1",
                          "parameter_tolerance: -1",
                          "linear_solver: dense_qr",
                          "foot_threshold: 0"}) {
    const std::string key =
        std::string(bad).substr(0, std::string(bad).find(':'));
    try {
      FromYaml(std::string("ik:\n  ") + bad + "\n");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "ik." + key) << e.what();
    }
  }
}

}  // namespace
}  // namespace comand::ik
