// The global planner's objective (the paper's path cost): private to the planner
// (global_planner.cc), in a header of its own so that tests can hold it to its formula.
#pragma once

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cmath>

#include "grid_nearest.h"

namespace dwa3d::internal {

// k_length * |s1 s2| + k_height * |z_goal - z(s2)| on a 3D RealVectorStateSpace: the height term
// enters each motion through its end state, so a path's cost is the objective summed over every
// waypoint after the start. |s1 s2| is the space's distance() without its virtual calls (RRT*
// asks for every near vertex, twice), the same double.
class LengthHeightObjective : public ompl::base::OptimizationObjective {
 public:
  LengthHeightObjective(const ompl::base::SpaceInformationPtr& si, double k_length, double k_height,
                        double z_goal)
      : ompl::base::OptimizationObjective(si),
        k_length_(k_length),
        k_height_(k_height),
        z_goal_(z_goal) {
    description_ = "k_length * length + k_height * sum |z_goal - z_i|";
  }
  ompl::base::Cost stateCost(const ompl::base::State* s) const override {
    return ompl::base::Cost(Height(s));
  }
  ompl::base::Cost motionCost(const ompl::base::State* s1,
                              const ompl::base::State* s2) const override {
    return ompl::base::Cost(k_length_ * Distance(s1, s2) + Height(s2));
  }
  // The height term belongs to the end state, so a motion costs differently each way.
  bool isSymmetric() const override { return false; }
  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1,
                                       const ompl::base::State* s2) const override {
    return ompl::base::Cost(k_length_ * Distance(s1, s2));  // admissible: height term >= 0
  }

 private:
  static const double* Values(const ompl::base::State* s) {
    return s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  }
  static double Distance(const ompl::base::State* s1, const ompl::base::State* s2) {
    return RealVectorDistance3(Values(s1), Values(s2));
  }
  double Height(const ompl::base::State* s) const {
    return k_height_ * std::abs(z_goal_ - Values(s)[2]);
  }

  double k_length_, k_height_, z_goal_;
};

}  // namespace dwa3d::internal
