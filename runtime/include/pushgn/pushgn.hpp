// pushgn C++ API: everything a robot program needs to predict pushes, in one include (the
// planner is pushgn/planner.hpp, library pushgn::planner).
//
//   pushgn::Predictor predictor(pushgn::Model::load("weights/pushgn-general-v3.pgnw"));
//   pushgn::Scene scene = pushgn::load_scene("examples/two_boxes.json");
//   std::vector<pushgn::Push> pushes = {{{1, 0, 0}, {0.45, 0.0, 0.065}}};
//   std::vector<pushgn::Scene> after;
//   predictor.predict(scene, pushes, after);  // after[0]: the scene once pushes[0] is done
#pragma once

#include "pushgn/geometry.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/io.hpp"
#include "pushgn/material_estimator.hpp"
#include "pushgn/model.hpp"
#include "pushgn/node_inputs.hpp"
#include "pushgn/shape.hpp"
#include "pushgn/types.hpp"
#include "pushgn/version.hpp"
