/* pushgn C API: predict how pushes move boxes on a table, for embedding in any language.
 *
 * Worked example (error handling shortened):
 *
 *     pushgn_model* model = NULL;
 *     if (pushgn_model_load("weights/pushgn-general-v3.pgnw", &model) != PUSHGN_OK) {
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
 * The planner (pushes that reach a goal of spatial relations) is pushgn/pushgn_planner.h, in its
 * own library: link pushgn (pkg-config pushgn, CMake pushgn::pushgn) to predict, pushgn_planner
 * (pushgn-planner, pushgn::planner) to plan too.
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
/* Opaque handles, declared before the export region: their definitions are private and hidden
   (a declaration inside it would give them default visibility, which clang then refuses to change). */
typedef struct pushgn_model pushgn_model;         /* immutable loaded weights */
typedef struct pushgn_predictor pushgn_predictor; /* per-thread workspace */
#if defined(__GNUC__)
#pragma GCC visibility push(default) /* the public ABI (docs/architecture.md, "Exports") */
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

/* The kinds of object pushgn_solid describes (docs/json-formats.md, "Shapes and material"). */
typedef enum pushgn_shape {
  PUSHGN_SHAPE_BOX = 0,
  PUSHGN_SHAPE_CYLINDER = 1, /* axis = the object's z (rotation column 2); size = (2r, 2r, h) */
} pushgn_shape;

/* An object of any shape, with what is known of its material (0.3; pushgn_object stays a box).
   Zero-initialised apart from the pose and size, it is a box of unknown material. */
typedef struct pushgn_solid {
  pushgn_object object; /* centre, rotation, size in the shape's own frame */
  int shape;            /* a pushgn_shape */
  double friction;      /* sliding friction coefficient in (0, 5]; 0 = unknown */
  double mass;          /* kg, in (0, 10000]; 0 = unknown */
} pushgn_solid;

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

/* Number format of the process block (core) layers; sums are always fp32. */
typedef enum pushgn_precision {
  PUSHGN_PRECISION_FP32 = 0,
  PUSHGN_PRECISION_BF16 = 1, /* bf16 products with fp32 sums: fast with AVX512_BF16 */
  PUSHGN_PRECISION_INT8 = 2  /* uint8 x int8 products with int32 sums: fast with AVX512_VNNI */
} pushgn_precision;

typedef struct pushgn_predictor_options {
  int threads; /* 0: the process-wide pool of all cores, shared; 1: the calling thread only; N: the shared pool of N */
  int isa;     /* a pushgn_isa value (kernel family); one this CPU lacks is an error */
  int precision;      /* a pushgn_precision value; another is an error */
  int max_objects;    /* most objects per scene, 1..256; 0: the default, 64 (more is an error naming it) */
  int mirror_average; /* 1: also predict each push's mirror image and average (more accurate, twice the cost); 0: off */
  /* 1: predict scenes whose object count lies outside the counts the model was trained on; 0: such a
     scene is an error naming its count and the trained range (docs/model.md, "Trained object counts") */
  int allow_untrained_object_counts;
} pushgn_predictor_options;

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
/* Sets the pusher later predictions are for: width across the push, depth along it, metres, each
   in [0.001, 1]; read by models with pusher inputs (default 0.08 x 0.03), ignored by others. */
pushgn_status pushgn_predictor_set_pusher(pushgn_predictor* predictor, double width, double depth);
/* Predicts the scene after each push: out[p * n_objects + i] is object i after push p. */
pushgn_status pushgn_predict(pushgn_predictor* predictor, const pushgn_object* objects, size_t n_objects,
                             const pushgn_push* pushes, size_t n_pushes, pushgn_object* out);
/* As pushgn_predict, for objects of any shape and known or unknown material (read by models with
   shape or material inputs; a box-only model refuses a cylinder). */
pushgn_status pushgn_predict_solids(pushgn_predictor* predictor, const pushgn_solid* objects, size_t n_objects,
                                    const pushgn_push* pushes, size_t n_pushes, pushgn_solid* out);
/* The message of the last failed call on this thread, any family ("" after a success). */
const char* pushgn_last_error(void);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif

#endif /* PUSHGN_PUSHGN_H */
