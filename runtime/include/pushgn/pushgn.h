/* pushgn C API: predict how pushes move boxes on a table, for embedding in any language.
 *
 * Worked example (error handling shortened):
 *
 *     pushgn_model* model = NULL;
 *     if (pushgn_model_load("weights/pushgn-paper-v1.pgnw", &model) != PUSHGN_OK) {
 *       fprintf(stderr, "%s\n", pushgn_last_error());
 *       return 1;
 *     }
 *     pushgn_predictor* predictor = NULL;
 *     pushgn_predictor_create(model, &predictor);
 *
 *     pushgn_object box = {{0.5, 0.0, 0.05}, {1,0,0, 0,1,0, 0,0,1}, {0.1, 0.1, 0.1}};
 *     pushgn_push push = {{1.0, 0.0, 0.0}, {0.5, 0.0, 0.065}};  // direction, endpoint
 *     pushgn_object after;                                      // caller-owned output
 *     pushgn_predict(predictor, &box, 1, &push, 1, &after);
 *     printf("box ends at x = %.3f m\n", after.position[0]);
 *
 *     pushgn_predictor_free(predictor);
 *     pushgn_model_free(model);
 *
 * Conventions: metres, world frame z up with the table top at z = 0, rotations
 * world-from-object row-major, sizes full edge lengths. The caller owns every array passed in
 * or out. A model may be shared by threads; a predictor is one thread's workspace.
 */
#ifndef PUSHGN_PUSHGN_H
#define PUSHGN_PUSHGN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pushgn_status {
  PUSHGN_OK = 0,
  PUSHGN_ERROR_INVALID_ARGUMENT = 1, /* bad pointer, size, object or push */
  PUSHGN_ERROR_IO = 2,               /* a file could not be read */
  PUSHGN_ERROR_FORMAT = 3,           /* a file is malformed, corrupt or inconsistent */
  PUSHGN_ERROR_INTERNAL = 4          /* anything else, e.g. out of memory */
} pushgn_status;

typedef struct pushgn_object {
  double position[3]; /* box centre */
  double rotation[9]; /* world-from-object, row-major */
  double size[3];     /* full edge lengths */
} pushgn_object;

typedef struct pushgn_push {
  double direction[3]; /* horizontal, non-zero; normalised internally */
  double endpoint[3];  /* pusher centre where the push stops */
} pushgn_push;

typedef struct pushgn_model pushgn_model;         /* immutable loaded weights */
typedef struct pushgn_predictor pushgn_predictor; /* per-thread workspace */

/* Loads a .pgnw weight file into *out; on error *out is NULL. */
pushgn_status pushgn_model_load(const char* path, pushgn_model** out);
/* Frees a model (NULL is allowed); predictors created from it keep it alive. */
void pushgn_model_free(pushgn_model* model);
/* Creates a predictor (workspace) bound to a model. */
pushgn_status pushgn_predictor_create(const pushgn_model* model, pushgn_predictor** out);
/* Frees a predictor (NULL is allowed). */
void pushgn_predictor_free(pushgn_predictor* predictor);
/* Predicts the scene after each push: out[p * n_objects + i] is object i after push p. */
pushgn_status pushgn_predict(pushgn_predictor* predictor, const pushgn_object* objects, size_t n_objects,
                             const pushgn_push* pushes, size_t n_pushes, pushgn_object* out);
/* The message of the last failed call on this thread ("" if none). */
const char* pushgn_last_error(void);

#ifdef __cplusplus
}
#endif

#endif /* PUSHGN_PUSHGN_H */
