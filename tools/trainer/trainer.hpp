// The training loop of pushgn-train: data loading, the schedule, validation, checkpoints, export,
// over a TrainingBackend (training_backend.hpp).
// docs/training.md describes the procedure and every setting.
#pragma once

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pushgn/model.hpp"
#include "trainer/training_backend.hpp"

namespace pushgn::train {

// Architecture::paper() reading boxes in their canonical frames (docs/model.md).
inline Architecture canonical_paper() {
  Architecture a = Architecture::paper();
  a.box_frames = BoxFrames::canonical;
  return a;
}

// Every hyperparameter and setting of a run (pushgn-train's options).
struct TrainSettings {
  std::vector<std::string> data;          // .pgnd or .jsonl files; pushes split by scene 70/20/10
  std::string out;                        // .pgnw of the best model (lowest validation loss)
  std::string checkpoint_dir;             // checkpoints (empty: none)
  bool resume = false;                    // continue from checkpoint_dir/checkpoint.pt if it exists
  Architecture arch = canonical_paper();  // the paper's network on canonical box frames
  int epochs = 20;
  int batch = 256;                  // graphs per step
  double lr = 1e-3;                 // Adam learning rate
  std::string schedule = "cosine";  // constant | cosine (to lr_min over all epochs) | step
  std::int64_t schedule_steps = 0;  // cosine length in steps (0: all epochs); lr_min after it
  double lr_min = 1e-5;             // cosine floor
  double lr_decay = 0.5;            // step schedule: factor every lr_step_epochs
  int lr_step_epochs = 5;
  double clip_grad_norm = 0;   // rescale gradients whose global L2 norm exceeds this (0: never)
  std::uint64_t seed = 1;      // initialisation and shuffling
  int threads = 2;             // threads of the backend's products (and of validation)
  double time_budget_s = 0;    // stop cleanly after this many seconds of this run (0: none)
  std::int64_t max_steps = 0;  // stop cleanly once this many optimiser steps are taken in total (0: none)
  double checkpoint_every_s = 300;
  std::int64_t validate_every_steps = 0;  // extra validations inside an epoch (0: once per epoch)
  std::int64_t max_train_pushes = 0;      // use at most this many training pushes (0: all)
  std::int64_t max_validation_pushes = 20000;
  int min_objects = 1, max_objects = 1000;  // keep only pushes with this many objects
  // Floor on a feature's normalisation std (metres, rotation-matrix entries): solver jitter
  // (heights ~1e-5 m, tilts ~1e-4) must not be blown up to unit variance and dominate the loss.
  double min_std = 1e-3;
  // Train on each push and its mirror image (mirror_push_features), alternating by epoch: push p is
  // mirrored in epoch e when p + e is odd, so every two epochs see both versions once.
  bool mirror = false;
  bool keep_tipped = false;  // train on pushes with a box off its base face (rare outliers with our pusher)
  // With material inputs: the chance that a known value is hidden from the network, per (step, push,
  // object, quantity) (docs/model.md, "Material inputs"); validation is always told.
  double material_dropout = 0.3;
  double progress_every_s = 30;
};

// What a run achieved.
struct TrainResult {
  std::int64_t steps = 0;  // optimiser steps in total (resumed runs included)
  double first_loss = 0;   // mean training loss over this run's first 10 steps
  double last_loss = 0;    // mean training loss over this run's last 10 steps
  double best_validation_loss = 0;
  double best_position_error_cm = 0, best_orientation_error_deg = 0;  // validation, best model
  double samples_per_s = 0;                                           // training throughput of this run
  bool finished = false;  // all epochs done (false: stopped by the time budget or max_steps)
};

// Runs (or resumes) training with the backend `make_backend` makes and writes the best model to
// settings.out; progress goes to `log`. Throws Error on bad settings or data.
TrainResult train(const TrainSettings& settings, const BackendFactory& make_backend, std::FILE* log);

// The settings as recorded in the model metadata ("settings") and in native checkpoints.
nlohmann::json settings_json(const TrainSettings& settings, const std::string& backend);

}  // namespace pushgn::train
