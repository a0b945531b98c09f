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
 * or out.
 *
 * Errors: every function that can fail returns a pushgn_status; the message of the calling
 * thread's last failed call, prediction or planning alike, is pushgn_last_error() (a successful
 * call clears it).
 *
 * Threads: a pushgn_model is immutable and may be used by any number of threads at once
 * (creating predictors and planners from it included); a pushgn_predictor, pushgn_planner or
 * pushgn_plan is used by one thread at a time (different ones concurrently are fine).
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

/* How a predictor runs the model; zero-initialised means the fast fp32 path on all cores. */
typedef enum pushgn_isa {
  PUSHGN_ISA_AUTOMATIC = 0, /* $PUSHGN_ISA if set, else the best this CPU has */
  PUSHGN_ISA_SCALAR = 1,
  PUSHGN_ISA_AVX2 = 2,
  PUSHGN_ISA_AVX512 = 3,
  PUSHGN_ISA_AVX512BF16 = 4
} pushgn_isa;

typedef struct pushgn_predictor_options {
  int threads;    /* threads over graphs, the caller's included; 0: all cores */
  int isa;        /* a pushgn_isa value (kernel family); one this CPU lacks is an error */
  int bf16;       /* non-zero: process block in bf16 with fp32 sums (fast with AVX512_BF16) */
} pushgn_predictor_options;

typedef struct pushgn_model pushgn_model;         /* immutable loaded weights */
typedef struct pushgn_predictor pushgn_predictor; /* per-thread workspace */

/* Loads a .pgnw weight file into *out; on error *out is NULL. */
pushgn_status pushgn_model_load(const char* path, pushgn_model** out);
/* Frees a model (NULL is allowed); predictors created from it keep it alive. */
void pushgn_model_free(pushgn_model* model);
/* Creates a predictor (workspace) bound to a model. */
pushgn_status pushgn_predictor_create(const pushgn_model* model, pushgn_predictor** out);
/* Creates a predictor with options (NULL: the defaults); results are the same bytes for any threads. */
pushgn_status pushgn_predictor_create_with_options(const pushgn_model* model, const pushgn_predictor_options* options,
                                                   pushgn_predictor** out);
/* Frees a predictor (NULL is allowed). */
void pushgn_predictor_free(pushgn_predictor* predictor);
/* Predicts the scene after each push: out[p * n_objects + i] is object i after push p. */
pushgn_status pushgn_predict(pushgn_predictor* predictor, const pushgn_object* objects, size_t n_objects,
                             const pushgn_push* pushes, size_t n_pushes, pushgn_object* out);
/* The message of the last failed call on this thread, any family ("" after a success). */
const char* pushgn_last_error(void);

/* ---- Planner: pushes that reach a goal of spatial relations (docs/planner.md) ----
 *
 *     pushgn_planner* planner = NULL;
 *     pushgn_planner_create_from_model(model, &planner);  // or pushgn_planner_create(path, ...)
 *     const char* names[2] = {"brown_box", "orange_box"};
 *     pushgn_plan* plan = NULL;
 *     if (pushgn_plan_goal(planner, objects, names, 2, "right_of(brown_box, orange_box)", NULL, &plan) == PUSHGN_OK &&
 *         pushgn_plan_satisfied(plan)) {
 *       pushgn_push push;
 *       pushgn_plan_push(plan, 0, &push, NULL);  // execute push 0, then 1, ...
 *     }
 *     pushgn_plan_free(plan);
 *     pushgn_planner_free(planner);
 *
 * Planner errors are reported by pushgn_last_error(), like every other call's.
 */

typedef struct pushgn_planner pushgn_planner; /* model, pusher, obstacles, arms; one per thread */
typedef struct pushgn_plan pushgn_plan;       /* the result of one planning call */

typedef struct pushgn_plan_options {
  size_t candidates;       /* candidates per model batch (default 200) */
  size_t max_pushes;       /* 1..5 (default 3) */
  size_t refine_rounds;    /* cross-entropy rounds (default 2) */
  size_t extra_rounds;     /* up to this many more while no candidate robustly reaches the goal (default 4) */
  unsigned long long seed; /* same seed and inputs: same plan (default 1) */
  int stay_put;            /* nonzero: other objects must stay put (default 1) */
  double right[3];         /* viewer frame, horizontal (default 1,0,0) */
  double forward[3];       /* (default 0,1,0) */
} pushgn_plan_options;

/* Fills *options with the defaults. */
void pushgn_plan_options_default(pushgn_plan_options* options);
/* Loads a weight file and creates a planner with the default pusher, region and arms. */
pushgn_status pushgn_planner_create(const char* weights_path, pushgn_planner** out);
/* Creates a planner on a loaded model (shared, not copied; the model may be freed after). */
pushgn_status pushgn_planner_create_from_model(const pushgn_model* model, pushgn_planner** out);
/* Frees a planner (NULL is allowed). */
void pushgn_planner_free(pushgn_planner* planner);
/* Adds a static box obstacle (takes effect at the next plan call). */
pushgn_status pushgn_planner_add_box_obstacle(pushgn_planner* planner, const pushgn_object* box);
/* Adds a static obstacle from a Wavefront OBJ file (takes effect at the next plan call). */
pushgn_status pushgn_planner_add_mesh_obstacle(pushgn_planner* planner, const char* obj_path);
/* Sets the axis-aligned region (world x, y) where pushes must start and end. */
pushgn_status pushgn_planner_set_reachable(pushgn_planner* planner, double min_x, double min_y, double max_x,
                                           double max_y);
/* Plans pushes for `goal` ("right_of(a, b) and near(a, c)"); names may be NULL (objects by index). */
pushgn_status pushgn_plan_goal(pushgn_planner* planner, const pushgn_object* objects, const char* const* names,
                               size_t n_objects, const char* goal, const pushgn_plan_options* options,
                               pushgn_plan** out);
/* 1 if the plan's predicted final scene satisfies the goal, else 0. */
int pushgn_plan_satisfied(const pushgn_plan* plan);
/* Number of pushes in the plan. */
size_t pushgn_plan_push_count(const pushgn_plan* plan);
/* Push `index` and, if `predicted` is not NULL, the n_objects predicted after it. */
pushgn_status pushgn_plan_push(const pushgn_plan* plan, size_t index, pushgn_push* push, pushgn_object* predicted);
/* The plan as JSON (docs/planner.md); valid until the plan is freed. */
const char* pushgn_plan_json(const pushgn_plan* plan);
/* Frees a plan (NULL is allowed). */
void pushgn_plan_free(pushgn_plan* plan);
/* The same as pushgn_last_error() (kept for callers written against the planner's own channel). */
const char* pushgn_planner_last_error(void);

#ifdef __cplusplus
}
#endif

#endif /* PUSHGN_PUSHGN_H */
