/* The planner C API compiled as C: a planner on a loaded model, one goal. */
#include <stdio.h>
#include <string.h>

#include "pushgn/pushgn_planner.h"

int c_plan(const char* weights) {
  pushgn_model* model = NULL;
  if (pushgn_model_load(weights, &model) != PUSHGN_OK) {
    fprintf(stderr, "%s\n", pushgn_last_error());
    return 1;
  }
  pushgn_planner* planner = NULL;
  pushgn_plan* plan = NULL;
  pushgn_object boxes[2] = {{{0.45, 0.1, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                            {{0.45, -0.1, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}}};
  pushgn_status status = pushgn_planner_create_from_model(model, &planner);
  if (status == PUSHGN_OK) status = pushgn_plan_goal(planner, boxes, NULL, 2, "right_of(0, 1)", NULL, &plan);
  if (status != PUSHGN_OK) fprintf(stderr, "%s\n", pushgn_last_error());
  /* One error string for both libraries: a planner call's failure is pushgn_last_error()'s (shared
     builds: the runtime's string, which the planner writes through the one name it shares). */
  if (status == PUSHGN_OK && (pushgn_planner_set_reachable(NULL, 0, 0, 1, 1) == PUSHGN_OK ||
                              strstr(pushgn_last_error(), "pushgn_planner_set_reachable") == NULL)) {
    fprintf(stderr, "a planner error is not pushgn_last_error()'s\n");
    status = PUSHGN_ERROR_INTERNAL;
  }
  pushgn_plan_free(plan);
  pushgn_planner_free(planner);
  pushgn_model_free(model);
  return status == PUSHGN_OK ? 0 : 1;
}
