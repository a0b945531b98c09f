/* The prediction C API compiled as C: load a model, predict one push. */
#include <stdio.h>

#include "pushgn/pushgn.h"

int c_predict(const char* weights) {
  pushgn_model* model = NULL;
  pushgn_predictor* predictor = NULL;
  if (pushgn_model_load(weights, &model) != PUSHGN_OK) {
    fprintf(stderr, "%s\n", pushgn_last_error());
    return 1;
  }
  pushgn_status status = pushgn_predictor_create(model, &predictor);
  pushgn_object box = {{0.5, 0.0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}};
  pushgn_push push = {{1.0, 0.0, 0.0}, {0.5, 0.0, 0.065}};
  pushgn_object after;
  if (status == PUSHGN_OK) status = pushgn_predict(predictor, &box, 1, &push, 1, &after);
  if (status != PUSHGN_OK) fprintf(stderr, "%s\n", pushgn_last_error());
  pushgn_predictor_free(predictor);
  pushgn_model_free(model);
  return status == PUSHGN_OK ? 0 : 1;
}
