// pushgn-train: trains the paper's model on .pgnd / .jsonl push data and exports a .pgnw file.
#ifdef PUSHGN_HAVE_TORCH
#include <ATen/Parallel.h>
#include <ATen/Version.h>

#include "trainer/torch_backend.hpp"
#endif

#include <cstdio>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/types.hpp"
#include "trainer/native/native_backend.hpp"
#include "trainer/trainer.hpp"

namespace {

#ifdef PUSHGN_HAVE_TORCH
#define DEFAULT_BACKEND "torch"
#else
#define DEFAULT_BACKEND "native"
#endif

const char* const kUsage =
    "usage: pushgn-train --data D[,D2...] --out W.pgnw [options]\n"
    "\n"
    "Trains the encode-process-decode graph network (docs/model.md) on push data, split by scene\n"
    "70/20/10 (the test split is never read), and writes the model with the lowest validation loss.\n"
    "  --data FILES            .pgnd datasets or .jsonl push records, comma-separated\n"
    "  --backend B             native (pushgn's kernels, checkpoint.pgnc) | torch (LibTorch,\n"
    "                          checkpoint.pt; only in builds with LibTorch). Default: " DEFAULT_BACKEND
    "\n"
    "  --out W                 weight file of the best model (written at every improvement)\n"
    "  --checkpoint-dir DIR    checkpoints (model, optimizer, epoch/step) every --checkpoint-every s\n"
    "  --resume                continue from the backend's checkpoint in DIR if it exists\n"
    "  --epochs N              passes over the training split (default 20)\n"
    "  --batch N               graphs per step (default 256)\n"
    "  --lr X                  Adam learning rate (default 1e-3)\n"
    "  --schedule S            constant | cosine (to --lr-min over all epochs, default) | step\n"
    "  --lr-min X              cosine floor (default 1e-5)\n"
    "  --schedule-steps N      cosine length in steps instead of all epochs (then --lr-min)\n"
    "  --clip-grad X           rescale gradients whose global L2 norm exceeds X (default 0: off)\n"
    "  --min-std X             floor on each feature's normalisation std, metres and rotation entries\n"
    "                          (default 1e-3: solver jitter is not blown up to unit variance)\n"
    "  --mirror on|off         also train on each push's mirror image across the push line,\n"
    "                          alternating by epoch (default off)\n"
    "  --lr-decay X            step schedule factor (default 0.5) every --lr-step-epochs N (default 5)\n"
    "  --seed N                initialisation and shuffling (default 1)\n"
    "  --threads N             threads of the products and of validation (default 2)\n"
    "  --time-budget S         stop cleanly after S seconds, validate and export (default: none)\n"
    "  --max-steps N           stop cleanly once N optimiser steps are taken in total (default: none)\n"
    "  --checkpoint-every S    seconds between checkpoints (default 300)\n"
    "  --validate-every N      also validate every N steps (default: once per epoch)\n"
    "  --max-train N           use at most N training pushes (default: all)\n"
    "  --max-validation N      validate on at most N pushes (default 20000)\n"
    "  --objects MIN-MAX       keep only pushes with MIN..MAX objects (Table IV: 2-3)\n"
    "  --keep-tipped           also train on pushes with a tipped box, one off its base face before or\n"
    "                          after the push (default: left out)\n"
    "  --process-steps N       core applications (default 10)\n"
    "  --aggregation A         sum (default, the paper's) | mean (each pooled sum divided by its\n"
    "                          count) | graph-mean (a node's incoming edges summed, the graph's\n"
    "                          nodes and edges averaged: with --edge-radius, every latent keeps its\n"
    "                          scale at any object count; docs/model.md, \"Aggregation\")\n"
    "  --output MODE           delta (default) | absolute\n"
    "  --box-frames F          canonical (default: each box in its canonical frame, docs/model.md)\n"
    "                          | given (rotations and sizes as recorded, the v1 models)\n"
    "  --pusher-inputs         the model also reads the pusher's width and depth (each push's, from\n"
    "                          its record's \"pusher\" or the data's generator settings; docs/model.md,\n"
    "                          \"Pusher inputs\")\n"
    "  --shape-inputs          the model reads cylinders too, told each object's shape (docs/model.md,\n"
    "                          \"Shape inputs\"); without it a cylinder in the data is an error\n"
    "  --material-inputs       the model is told each object's friction and mass where the data knows\n"
    "                          them (docs/model.md, \"Material inputs\")\n"
    "  --material-dropout P    with --material-inputs: hide each known value from the network with\n"
    "                          probability P per step, push and object (default 0.3), so that the\n"
    "                          model also predicts for objects whose material is unknown\n"
    "  --edge-radius R         graphs join only objects whose footprints are within R m of each\n"
    "                          other or that the pusher drives (the edge rule, docs/model.md,\n"
    "                          \"Interaction graph\"; 0.2 is the measured choice); default 0: complete\n"
    "                          graphs, as the paper's\n"
    "  --progress-every S      seconds between progress lines (default 30)\n";

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Options {
  pushgn::train::TrainSettings settings;
  std::string backend = DEFAULT_BACKEND;
};

Options parse(const std::vector<std::string>& argv) {
  using pushgn::cli::UsageError;
  const pushgn::cli::Args a(argv, {{"data", true},
                                   {"out", true},
                                   {"checkpoint-dir", true},
                                   {"resume", false},
                                   {"keep-tipped", false},
                                   {"epochs", true},
                                   {"batch", true},
                                   {"lr", true},
                                   {"schedule", true},
                                   {"lr-min", true},
                                   {"clip-grad", true},
                                   {"min-std", true},
                                   {"mirror", true},
                                   {"schedule-steps", true},
                                   {"lr-decay", true},
                                   {"lr-step-epochs", true},
                                   {"seed", true},
                                   {"threads", true},
                                   {"time-budget", true},
                                   {"checkpoint-every", true},
                                   {"validate-every", true},
                                   {"max-train", true},
                                   {"max-validation", true},
                                   {"objects", true},
                                   {"process-steps", true},
                                   {"output", true},
                                   {"box-frames", true},
                                   {"progress-every", true},
                                   {"backend", true},
                                   {"max-steps", true},
                                   {"pusher-inputs", false},
                                   {"aggregation", true},
                                   {"shape-inputs", false},
                                   {"material-inputs", false},
                                   {"material-dropout", true},
                                   {"edge-radius", true}});
  if (!a.positional().empty()) throw UsageError{"unexpected argument '" + a.positional()[0] + "'"};
  Options o;
  o.backend = a.get("backend", o.backend);
  if (o.backend != "native" && o.backend != "torch")
    throw UsageError{"--backend expects native or torch, got '" + o.backend + "'"};
#ifndef PUSHGN_HAVE_TORCH
  if (o.backend == "torch") throw UsageError{"--backend torch: this build has no LibTorch (use --backend native)"};
#endif
  pushgn::train::TrainSettings& s = o.settings;
  s.data = split_list(a.required("data"));
  s.out = a.required("out");
  s.checkpoint_dir = a.get("checkpoint-dir", "");
  s.resume = a.has("resume");
  s.keep_tipped = a.has("keep-tipped");
  s.epochs = static_cast<int>(a.integer("epochs", s.epochs));
  s.batch = static_cast<int>(a.integer("batch", s.batch));
  s.lr = a.number("lr", s.lr);
  s.schedule = a.get("schedule", s.schedule);
  s.lr_min = a.number("lr-min", s.lr_min);
  s.clip_grad_norm = a.number("clip-grad", s.clip_grad_norm);
  s.min_std = a.number("min-std", s.min_std);
  const std::string mirror = a.get("mirror", s.mirror ? "on" : "off");
  if (mirror != "on" && mirror != "off") throw UsageError{"--mirror expects on or off, got '" + mirror + "'"};
  s.mirror = mirror == "on";
  s.schedule_steps = a.integer("schedule-steps", s.schedule_steps);
  s.lr_decay = a.number("lr-decay", s.lr_decay);
  s.lr_step_epochs = static_cast<int>(a.integer("lr-step-epochs", s.lr_step_epochs));
  s.seed = static_cast<std::uint64_t>(a.integer("seed", static_cast<long long>(s.seed)));
  s.threads = static_cast<int>(a.integer("threads", s.threads));
  s.time_budget_s = a.number("time-budget", s.time_budget_s);
  s.max_steps = a.integer("max-steps", s.max_steps);
  s.checkpoint_every_s = a.number("checkpoint-every", s.checkpoint_every_s);
  s.validate_every_steps = a.integer("validate-every", s.validate_every_steps);
  s.max_train_pushes = a.integer("max-train", s.max_train_pushes);
  s.max_validation_pushes = a.integer("max-validation", s.max_validation_pushes);
  s.progress_every_s = a.number("progress-every", s.progress_every_s);
  if (a.has("objects")) {
    const std::string o = a.get("objects", "");
    int lo = 0, hi = 0;
    char dash = 0, rest = 0;
    if (std::sscanf(o.c_str(), "%d%c%d%c", &lo, &dash, &hi, &rest) != 3 || dash != '-' || lo < 1 || hi < lo) {
      throw UsageError{"--objects expects MIN-MAX, e.g. 2-3, got '" + o + "'"};
    }
    s.min_objects = lo;
    s.max_objects = hi;
  }
  s.arch.steps = static_cast<int>(a.integer("process-steps", s.arch.steps));
  const std::string output = a.get("output", "delta");
  if (output != "delta" && output != "absolute") throw UsageError{"--output expects delta or absolute"};
  s.arch.output = output == "delta" ? pushgn::OutputMode::delta : pushgn::OutputMode::absolute;
  const std::string frames = a.get("box-frames", "canonical");
  if (frames != "canonical" && frames != "given") {
    throw UsageError{"--box-frames expects canonical or given, got '" + frames + "'"};
  }
  s.arch.box_frames = frames == "canonical" ? pushgn::BoxFrames::canonical : pushgn::BoxFrames::given;
  s.arch.set_pusher_inputs(a.has("pusher-inputs"));
  s.arch.set_shape_inputs(a.has("shape-inputs"));
  s.arch.set_material_inputs(a.has("material-inputs"));
  if (a.has("material-dropout") && !s.arch.material_inputs)
    throw UsageError{"--material-dropout needs --material-inputs"};
  s.material_dropout = a.number("material-dropout", s.material_dropout);
  if (!(s.material_dropout >= 0 && s.material_dropout <= 1))
    throw UsageError{"--material-dropout expects a probability in [0, 1]"};
  s.arch.edge_radius_mm = pushgn::edge_radius_mm(a.number("edge-radius", 0), "--edge-radius");
  const std::string aggregation = a.get("aggregation", "sum");
  if (aggregation != "sum" && aggregation != "mean" && aggregation != "graph-mean") {
    throw UsageError{"--aggregation expects sum, mean or graph-mean, got '" + aggregation + "'"};
  }
  s.arch.aggregation = aggregation == "mean"         ? pushgn::Aggregation::mean
                       : aggregation == "graph-mean" ? pushgn::Aggregation::graph_mean
                                                     : pushgn::Aggregation::sum;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(std::vector<std::string>(argv + 1, argv + argc));
    pushgn::train::BackendFactory factory = pushgn::train::make_native_backend;
#ifdef PUSHGN_HAVE_TORCH
    if (o.backend == "torch") {
      at::set_num_threads(o.settings.threads);
      std::fprintf(stderr, "%s%s", at::show_config().c_str(), at::get_parallel_info().c_str());
      factory = pushgn::train::make_torch_backend;
    }
#endif
    pushgn::train::train(o.settings, factory, stderr);
    return 0;
  } catch (const pushgn::cli::HelpRequested&) {
    std::fputs(kUsage, stdout);
    return 0;
  } catch (const pushgn::cli::UsageError& e) {
    std::fprintf(stderr, "pushgn-train: %s (see pushgn-train --help)\n", e.message.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgn-train: %s\n", e.what());
    return 1;
  }
}
