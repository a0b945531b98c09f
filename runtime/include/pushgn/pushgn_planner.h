/* pushgn C API, planner: pushes that reach a goal of spatial relations (docs/planner.md), on a
 * model loaded with pushgn.h. Link pushgn_planner (pkg-config pushgn-planner, CMake
 * pushgn::planner).
 *
 * Worked example (error handling shortened):
 *
 *     pushgn_model* model = NULL;
 *     if (pushgn_model_load("weights/pushgn-general-v3.pgnw", &model) != PUSHGN_OK) return 1;
 *     pushgn_planner* planner = NULL;
 *     pushgn_planner_create_from_model(model, &planner);  // or pushgn_planner_create(path, ...)
 *     pushgn_object boxes[2] = {{{0.45, 0.10, 0.05}, {1,0,0, 0,1,0, 0,0,1}, {0.1, 0.1, 0.1}},
 *                               {{0.45, -0.10, 0.05}, {1,0,0, 0,1,0, 0,0,1}, {0.1, 0.1, 0.1}}};
 *     const char* names[2] = {"brown_box", "orange_box"};
 *     pushgn_plan* plan = NULL;
 *     if (pushgn_plan_goal(planner, boxes, names, 2, "right_of(brown_box, orange_box)", NULL, &plan) != PUSHGN_OK) {
 *       fprintf(stderr, "%s\n", pushgn_last_error());
 *       return 1;
 *     }
 *     for (size_t i = 0; pushgn_plan_satisfied(plan) && i < pushgn_plan_push_count(plan); ++i) {
 *       pushgn_push push;
 *       pushgn_plan_push(plan, i, &push, NULL);  // execute push i, then i + 1, ...
 *     }
 *     pushgn_plan_free(plan);
 *     pushgn_planner_free(planner);
 *     pushgn_model_free(model);
 *
 * Errors are reported by pushgn_last_error(), like every other call's. Threads: as in pushgn.h.
 */
#ifndef PUSHGN_PUSHGN_PLANNER_H
#define PUSHGN_PUSHGN_PLANNER_H

#include "pushgn/pushgn.h"

#ifdef __cplusplus
extern "C" {
#endif
/* Opaque handles, declared before the export region: their definitions are private and hidden
   (a declaration inside it would give them default visibility, which clang then refuses to change). */
typedef struct pushgn_planner pushgn_planner;                       /* model, pusher, obstacles, arms; one per thread */
typedef struct pushgn_plan pushgn_plan;                             /* the result of one planning call */
typedef struct pushgn_observation_filter pushgn_observation_filter; /* fuses noisy observations */
#if defined(__GNUC__)
#pragma GCC visibility push(default) /* the public ABI (docs/architecture.md, "Exports") */
#endif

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
/* The same, its predictor run with `options` (NULL: the defaults; pushgn.h), e.g. threads, precision or
   allow_untrained_object_counts = 1 to plan on scenes outside the model's trained object counts. */
pushgn_status pushgn_planner_create_with_options(const pushgn_model* model, const pushgn_predictor_options* options,
                                                 pushgn_planner** out);
/* Frees a planner (NULL is allowed). */
void pushgn_planner_free(pushgn_planner* planner);
/* Adds a static box obstacle (takes effect at the next plan call). */
pushgn_status pushgn_planner_add_box_obstacle(pushgn_planner* planner, const pushgn_object* box);
/* Adds a static obstacle from a Wavefront OBJ file (takes effect at the next plan call). */
pushgn_status pushgn_planner_add_mesh_obstacle(pushgn_planner* planner, const char* obj_path);
/* Sets the axis-aligned region (world x, y) where pushes must start and end. */
pushgn_status pushgn_planner_set_reachable(pushgn_planner* planner, double min_x, double min_y, double max_x,
                                           double max_y);
/* Sets the perception error of the scenes given to later plans, one standard deviation per box
   (metres on x and y, degrees about the vertical; 0, 0: exact): each candidate must then succeed
   from `samples` (0..64; 4 is a good start) noisy copies of the scene too, at 1 + samples times
   the model work (docs/planner.md, "Pose noise"). */
pushgn_status pushgn_planner_set_pose_noise(pushgn_planner* planner, double metres, double degrees, size_t samples);
/* Plans pushes for `goal` ("right_of(a, b) and near(a, c)"); names may be NULL (objects by index). */
pushgn_status pushgn_plan_goal(pushgn_planner* planner, const pushgn_object* objects, const char* const* names,
                               size_t n_objects, const char* goal, const pushgn_plan_options* options,
                               pushgn_plan** out);
/* Replans after earlier pushes: as pushgn_plan_goal, with stay-put judged against `origin` (the
   n_objects of the scene the task started from; NULL: `objects`), and `pushed` (n_objects flags,
   nonzero: an earlier push was aimed at the object, exempting it; NULL: none). */
pushgn_status pushgn_replan_goal(pushgn_planner* planner, const pushgn_object* objects, const char* const* names,
                                 size_t n_objects, const char* goal, const pushgn_plan_options* options,
                                 const pushgn_object* origin, const int* pushed, pushgn_plan** out);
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
/* Creates a filter of noisy observations of one task's scene (standard error: metres on x and y,
   degrees about the vertical): it averages a box's observations while they agree and no push was
   predicted to move it, for the scene to plan on and the stay-put origin (docs/planner.md,
   "Observation filter"). */
pushgn_status pushgn_observation_filter_create(double metres, double degrees, pushgn_observation_filter** out);
/* Frees a filter (NULL is allowed). */
void pushgn_observation_filter_free(pushgn_observation_filter* filter);
/* Adds an observation of n_objects (the first fixes the count). */
pushgn_status pushgn_observation_filter_observe(pushgn_observation_filter* filter, const pushgn_object* objects,
                                                size_t n_objects);
/* The scene a push about to be executed is predicted to end in (from pushgn_plan_push). */
pushgn_status pushgn_observation_filter_expect(pushgn_observation_filter* filter, const pushgn_object* predicted,
                                               size_t n_objects);
/* Copies the fused scene to plan on and, if `origin` is not NULL, the fused origin (n_objects each). */
pushgn_status pushgn_observation_filter_get(const pushgn_observation_filter* filter, pushgn_object* scene,
                                            pushgn_object* origin, size_t n_objects);
/* The same as pushgn_last_error() (kept for callers written against the planner's own channel). */
const char* pushgn_planner_last_error(void);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif

#endif /* PUSHGN_PUSHGN_PLANNER_H */
