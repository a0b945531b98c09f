// One evaluation of a model on recorded pushes, shared by `pushgn eval` and the Python module.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "pushgn/model.hpp"
#include "trainer/accuracy.hpp"

namespace pushgn::eval {

// What to evaluate on: a dataset or JSON Lines file and the filters of `pushgn eval`.
struct EvalRequest {
  std::string data;               // .pgnd dataset or .jsonl push records
  std::string split = "all";      // all, train, validation or test
  std::string boxes = "all";      // all, off-base or base
  bool allow_unfinished = false;  // read a dataset still being generated
  // The pusher of pushes whose record gives none (`pushgn eval --pusher`; docs/json-formats.md,
  // "The pusher of a push"), named `pusher_option` in errors; read by models with pusher inputs.
  std::optional<Pusher> pusher;
  std::string pusher_option = "--pusher";
  // Predict as a robot that is not told any object's friction or mass (`pushgn eval
  // --hide-material`): both cleared before prediction, so a model with material inputs reads its
  // prior (docs/model.md, "Material inputs"). Models without material inputs read neither anyway.
  bool hide_material = false;
};

// The outcome: the accuracy table and whether the dataset was finished.
struct EvalResult {
  AccuracyTable table;
  bool data_finished = true;
  bool mirror_average = false;            // the predictor's PredictorOptions::mirror_average
  Precision precision = Precision::fp32;  // the predictor's PredictorOptions::precision
};

// Throws Error naming the option unless `request`'s split and boxes are known values and its pusher,
// if any, is in validate_pusher's range.
void check_request(const EvalRequest& request);

// The processes an evaluation is shared by (the CLI's MPI ranks, docs/cluster.md): every process
// reads the pushes, chunk c of them is predicted by process c % size(), and process 0 scores every
// chunk in order, with the poses the others send it, so that its table is the one-process table
// bit for bit. The default is one process; the CLI implements it over MPI (the library links no
// MPI).
class EvalWorkers {
 public:
  virtual ~EvalWorkers() = default;
  // This process's index, 0..size() - 1.
  virtual int rank() const { return 0; }
  // The number of processes.
  virtual int size() const { return 1; }
  // Sends one chunk's predicted poses (kPoseValues per object, in push and object order) to process 0.
  virtual void send_poses(std::span<const double> poses) { (void)poses; }
  // Receives one chunk's predicted poses from process `from`.
  virtual void receive_poses(int from, std::span<double> poses) { (void)from, (void)poses; }
  // Values per object: position (3), rotation (9).
  static constexpr int kPoseValues = 12;
};

// Predicts every push of the request with `predictor` (in chunks) and accumulates the table; with
// `workers` of several processes only process 0's result holds the table. Throws Error on a bad
// request, an unreadable file or when no push passes the filters.
EvalResult evaluate(Predictor& predictor, const EvalRequest& request, EvalWorkers* workers = nullptr);

// The JSON object `pushgn eval --json` prints, less its "weights" key (docs/accuracy.md).
nlohmann::json result_json(const EvalResult& result, const EvalRequest& request);

}  // namespace pushgn::eval
