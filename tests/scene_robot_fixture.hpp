// A gtest fixture with the full scene (models/scene.xml), one mjData and its Robot, for tests
// that work on the arms directly.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "planner/robot/robot.hpp"
#include "sim/world.hpp"

namespace testutil {

class SceneRobotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tangle::sim::installMujocoHandlers();
    model_ = tangle::sim::loadModel(tangle::sim::sourcePath("models/scene.xml"));
    data_ = tangle::sim::makeData(model_.get());
    robot_ = std::make_unique<tangle::planner::Robot>(model_.get(), "models/scene.xml");
  }
  tangle::sim::ModelPtr model_;
  tangle::sim::DataPtr data_;
  std::unique_ptr<tangle::planner::Robot> robot_;
};

}  // namespace testutil
