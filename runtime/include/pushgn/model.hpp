// The learned model: architecture, parameters, the .pgnw weight file, and prediction.
//
// Model is immutable once loaded and may be shared by threads; it holds the packed weights too,
// packed once and shared. Predictor owns the mutable per-call workspace, one per thread.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pushgn/graph.hpp"
#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// How messages are pooled (docs/model.md, "Aggregation"): sum adds a node's incoming edges and
// a graph's nodes and edges (the paper's); mean divides each of those sums by its count, so the
// pooled latents keep their scale whatever the number of boxes; graph_mean sums a node's incoming
// edges (its neighbourhood, bounded under an edge rule) and averages the graph's nodes and edges,
// so that the global latent keeps its scale whatever the number of objects.
enum class Aggregation : std::uint32_t { sum = 0, mean = 1, graph_mean = 2 };

// "sum", "mean" or "graph-mean" (pushgn-train --aggregation, the trainer's settings, Python).
const char* aggregation_name(Aggregation a);

// Whether a pool along `to_graph` (true) or `to_receiver` (false) divides its sum by its count.
constexpr bool pools_mean(Aggregation a, bool to_graph) {
  return a == Aggregation::mean || (a == Aggregation::graph_mean && to_graph);
}
enum class Activation : std::uint32_t { relu = 0 };
// absolute: the decoder predicts the after-push node features; delta: it predicts
// after - before, added to the input features.
enum class OutputMode : std::uint32_t { absolute = 0, delta = 1 };

// The seven MLPs of encode-process-decode, in weight-file order.
enum MlpId : int {
  kEncoderNode = 0,
  kEncoderEdge,
  kCoreEdge,
  kCoreNode,
  kCoreGlobal,
  kDecoderNode,
  kDecoderEdge,
  kMlpCount
};

// Name of an MLP as used in tensor names, e.g. "core.node".
const char* mlp_name(MlpId id);

struct MlpSpec {
  int input = 0;                // input width
  std::vector<int> layers;      // output width of every linear layer, last = MLP output
  bool activate_final = false;  // ReLU after the last layer too
};

// Everything that fixes the shapes of a model (docs/model.md).
struct Architecture {
  int node_in = kNodeFeatures, edge_in = kEdgeFeatures;
  int node_out = kNodeFeatures, edge_out = kEdgeFeatures;
  int node_latent = 96, edge_latent = 96, global_latent = 64;
  int steps = 10;  // core applications, weights shared
  Aggregation aggregation = Aggregation::sum;
  Activation activation = Activation::relu;
  bool batch_norm = true;         // per-step batch norm after hidden layers
  bool batch_norm_folded = true;  // folded into per-step scale/shift (required by v1)
  bool residual = true;           // core updates add to the latents
  OutputMode output = OutputMode::delta;
  BoxFrames box_frames = BoxFrames::given;  // input convention (docs/model.md, "Canonical box frames")
  bool pusher_inputs = false;    // node rows end with the pusher's width and depth (docs/model.md, "Pusher inputs")
  bool shape_inputs = false;     // reads cylinders too; the shape one-hot a node input (docs/model.md, "Shape inputs")
  bool material_inputs = false;  // friction and mass node inputs (docs/model.md, "Material inputs")
  // The edge rule's radius r in millimetres: graphs join only objects within r of each other or
  // driven by the pusher; 0 = complete graphs (docs/model.md, "Interaction graph").
  int edge_radius_mm = 0;
  std::array<MlpSpec, kMlpCount> mlps;

  // The paper's sizes (encoders [64,64], core edge [128,96], node [256,192,96], global [64,64]).
  static Architecture paper();
  // Turns the pusher inputs on or off: sets pusher_inputs, node_in and the node encoder's input width.
  void set_pusher_inputs(bool on);
  // The same for the shape and material inputs.
  void set_shape_inputs(bool on);
  void set_material_inputs(bool on);
  // Throws Error naming the first inconsistency (widths that do not chain, zero sizes...).
  void validate() const;
  // Normalisation sets (scale/shift rows) a layer of this MLP stores: steps for core MLPs, else 1.
  int norm_sets(MlpId id) const;
  // Learnable linear parameters (weights + biases), counting shared core weights once.
  long long parameter_count() const;
};

// One linear layer y = act(scale[s] * (W x) + shift[s]) for normalisation set s.
struct LayerParams {
  int in = 0, out = 0, sets = 1;
  std::vector<float> weight;  // [out x in], row-major
  std::vector<float> scale;   // [sets x out]
  std::vector<float> shift;   // [sets x out]; holds the bias
};

// Per-feature affine normalisation: x_normalised = (x - mean) / std.
struct FeatureNorm {
  std::vector<float> mean, std;
};

// A range of object counts [min, max] per scene (docs/model.md, "Trained object counts"); 0, 0: unknown.
struct ObjectCounts {
  int min = 0, max = 0;
  // Whether the range is known (min >= 1).
  bool known() const { return min > 0; }
  // Whether a known range holds `objects`.
  bool contains(std::size_t objects) const {
    return known() && objects >= static_cast<std::size_t>(min) && objects <= static_cast<std::size_t>(max);
  }
  bool operator==(const ObjectCounts&) const = default;
};

// The most objects a recorded trained range may name (docs/weight-format.md, "Architecture descriptor").
inline constexpr int kMaxTrainedObjects = 1 << 16;

// Where Model::trained_objects() comes from.
enum class TrainedObjectsSource : std::uint32_t {
  unknown = 0,     // nothing recorded: every count up to max_objects is accepted
  descriptor = 1,  // the weight descriptor (format version 5), as trainers write it
  metadata = 2,    // derived from an older file's metadata (docs/weight-format.md)
};

// A complete model in memory; what a .pgnw file holds.
struct ModelParams {
  Architecture arch;
  std::array<std::vector<LayerParams>, kMlpCount> mlps;
  FeatureNorm node_in, edge_in, node_out, edge_out;
  std::string metadata_json = "{}";  // free-form JSON object
  // The object counts the model was trained on, as its descriptor records them (unknown: none
  // recorded, an untrained model or a file older than format version 5).
  ObjectCounts trained_objects;

  // Parameters shaped for `arch` (validated): zero weights and shifts, unit scales, identity
  // normalisation (mean 0, std 1). Trainers and exporters fill them in.
  static ModelParams shaped(const Architecture& arch);
  // Random parameters for `arch`, the same for the same seed on every platform; for tests and
  // benchmarks (untrained: predictions are meaningless).
  static ModelParams random(const Architecture& arch, std::uint64_t seed);
  // Throws Error unless every tensor has the shape the architecture asks for and all values
  // are finite (std > 0).
  void validate() const;
};

// An architecture as the descriptor block of a .pgnw file (docs/weight-format.md) and the format
// version that encoding belongs to; formats that embed an architecture (the native trainer's
// checkpoints, docs/checkpoint-format.md) reuse it.
struct ArchitectureBlock {
  std::uint32_t format_version = 0;
  std::vector<std::byte> bytes;
};
// Encodes `arch` (validated) as the descriptor block of the lowest format version that holds it.
ArchitectureBlock encode_architecture(const Architecture& arch);
// Decodes and validates a descriptor block of .pgnw format `format_version`; throws Error naming the problem.
Architecture decode_architecture(std::span<const std::byte> block, std::uint32_t format_version);

// Serialises to the .pgnw format (docs/weight-format.md).
std::vector<std::byte> serialize_weights(const ModelParams& params);
// Writes a .pgnw file; throws Error on I/O failure.
void write_weights(const std::string& path, const ModelParams& params);
// Parses and validates .pgnw bytes; throws Error naming the problem. Never reads out of bounds.
ModelParams parse_weights(std::span<const std::byte> bytes, const std::string& source = "<memory>");

#pragma GCC visibility push(hidden)  // the runtime's own, not exported
namespace detail {
struct PackCache;  // the model packed per kernel family and precision (exec/pack_cache.hpp)
struct ModelAccess;
}  // namespace detail
#pragma GCC visibility pop

// A loaded, validated, immutable model. Copies share the parameters and the packed weights:
// every Predictor and Planner made from one Model (or its copies) uses one packed copy of the
// weights per instruction set and precision, packed by the first that needs it. Thread-safe.
class Model {
 public:
  // Loads a .pgnw file: a regular file of at most 1 GiB (Error naming the file otherwise).
  static Model load(const std::string& path);
  // Takes validated parameters (validate() is called).
  explicit Model(ModelParams params);

  // The architecture descriptor.
  const Architecture& architecture() const { return params_->arch; }
  // All parameters.
  const ModelParams& params() const { return *params_; }
  // The free-form metadata JSON object.
  const std::string& metadata_json() const { return params_->metadata_json; }
  // The object counts the model was trained on: the descriptor's, else derived from the metadata
  // of an older file (docs/weight-format.md), else unknown. Predictors refuse scenes outside a
  // known range unless PredictorOptions::allow_untrained_object_counts.
  const ObjectCounts& trained_objects() const { return trained_objects_; }
  // Where trained_objects() comes from.
  TrainedObjectsSource trained_objects_source() const { return trained_objects_source_; }

 private:
  friend struct detail::ModelAccess;
  std::shared_ptr<const ModelParams> params_;
  std::shared_ptr<detail::PackCache> packs_;
  ObjectCounts trained_objects_;
  TrainedObjectsSource trained_objects_source_ = TrainedObjectsSource::unknown;
};

// The object counts an older weight file's metadata JSON implies (docs/weight-format.md, "Trained
// object counts of files without them"): unknown when it records no upper bound.
ObjectCounts trained_objects_from_metadata(const std::string& metadata_json);

// Raw network output for a graph batch, in the push frame, denormalised; absolute features
// (delta outputs already added to the inputs), rotations not yet projected.
struct GraphPrediction {
  std::vector<float> nodes;  // [total nodes x node_out]
  std::vector<float> edges;  // [total edges x edge_out]
};

// Instruction set of the fast forward pass (PredictorOptions::isa); each level includes the ones before.
enum class Isa : std::uint32_t { automatic = 0, scalar, avx2, avx512, avx512bf16 };
// Arithmetic of the process block (PredictorOptions::precision).
// int8: the process block's products, and those of the encoders' and decoders' inner layers, on
// uint8 activations (a scale per row) and int8 weights (a scale per output channel), int32 sums
// (docs/performance.md).
enum class Precision : std::uint32_t { fp32 = 0, bf16 = 1, int8 = 2 };

// A thread pool the program already runs (TBB, its own, ...), for a Predictor that should start
// no threads: pushgn calls parallel_for(pool, count, task, context), which must call
// task(context, i) once for every i in [0, count), on any threads in any order, and return when
// all have finished. pushgn splits its work into at most `concurrency` such tasks.
struct CallerThreadPool {
  void (*parallel_for)(void* pool, int count, void (*task)(void* context, int index), void* context) = nullptr;
  void* pool = nullptr;
  int concurrency = 1;  // tasks to split a call into: the pool's thread count, typically
};

// How a Predictor runs the model. The defaults are the fast fp32 path on all cores.
//
// Threads: by default every Predictor and Planner of the process shares one pool of all cores
// (a call that finds it busy with another Predictor's call runs on its own thread rather than
// wait). Programs that run predictors on threads of their own (one per thread) should set
// threads = 1; programs with a pool of their own pass it as caller_pool. Results are the same
// bytes in every case.
struct PredictorOptions {
  // Threads over graphs, the caller's included: 0, the process-wide pool of all cores; 1, the
  // calling thread only; N, the process-wide pool of N threads. Ignored with a caller_pool.
  int threads = 0;
  Isa isa = Isa::automatic;               // automatic: $PUSHGN_ISA if set, else the best this CPU has
  Precision precision = Precision::fp32;  // bf16: core layers in bf16 with fp32 sums (fast with AVX512_BF16);
                                          // int8: core layers and the encoders' and decoders' inner
                                          // layers in int8 (fast with AVX512_VNNI)
  bool reference = false;                 // run the plain reference forward pass (the test oracle, slow)
  // The most objects a scene may have (1..kMaxObjects = 256): a scene over it is an error naming
  // its count and the memory one push of it would take; the complete graph grows as N(N-1).
  int max_objects = 64;
  // The most memory one predict call's graphs may take (inputs and outputs; batch_bytes): a
  // call over it is an error naming the counts, before anything is allocated. The complete
  // graph of N objects has N(N-1) edges, so 256 objects x 1,000 pushes already need ~2 GiB.
  std::size_t max_batch_bytes = std::size_t{1} << 30;
  CallerThreadPool caller_pool{};  // parallel_for set: run on the caller's pool instead of threads
  // The pusher the predictions are for, read by models with pusher inputs (docs/model.md,
  // "Pusher inputs"); sizes in [0.001, 1] m (checked for every model). Other models ignore it.
  Pusher pusher{};
  // Also predict each push's mirror image (the scene mirrored across the vertical plane through
  // the push line, which maps the push onto itself) and return the mean of the two outcomes,
  // mirrored back: positions averaged, rotations the nearest rotation to the mean matrix. The
  // physics is mirror-symmetric, the model only approximately: the mean is more accurate
  // (docs/accuracy.md, "Mirror averaging") at twice the cost and memory of a call (max_batch_bytes
  // counts both copies).
  bool mirror_average = false;
  // Predict scenes whose object count lies outside the counts the model was trained on
  // (Model::trained_objects(); docs/model.md, "Trained object counts"). Off, such a scene is an
  // error naming its count and the trained range: beyond it a model may fail without a sign (the
  // shipped sum models predict boxes far from the push to move metres to kilometres at 30 boxes).
  bool allow_untrained_object_counts = false;
};

// The memory the graphs of a predict call over `graphs` scenes of `nodes` objects in all and
// `edges` = sum of N(N-1) take: the batch's features, indices and relabellings plus the outputs.
std::size_t batch_bytes(std::size_t nodes, std::size_t edges);

// The best instruction set of this CPU (CPUID), ignoring $PUSHGN_ISA.
Isa best_isa();
// "automatic", "scalar", "avx2", "avx512" or "avx512bf16".
const char* isa_name(Isa isa);
// "fp32", "bf16" or "int8".
const char* precision_name(Precision precision);
// The CPU features the kernels can use on this machine, read once ("fma avx2 avx512f ...").
std::string cpu_feature_names();

// Runs a model; owns the reusable workspace. Not thread-safe: one Predictor per thread.
class Predictor {
 public:
  // Binds a model (shared, not copied).
  explicit Predictor(Model model);
  // Binds a model and chooses how to run it; throws Error for an ISA this CPU lacks.
  Predictor(Model model, const PredictorOptions& options);
  ~Predictor();
  Predictor(Predictor&&) noexcept;
  Predictor& operator=(Predictor&&) noexcept;

  // The world-frame scene after each push of the same scene: out[i] follows pushes[i].
  void predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out);
  // The world-frame scene after pushes[i] applied to scenes[i] (equal lengths).
  void predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out);
  // The same with push i made by pushers[i] (equal lengths; empty: options().pusher for all).
  void predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::span<const Pusher> pushers,
               std::vector<Scene>& out);
  // Changes the pusher later calls predict for (options().pusher); throws Error for a size outside [0.001, 1] m.
  void set_pusher(const Pusher& pusher);
  // Network output for an already built batch (built with the model's architecture().box_frames);
  // its graphs' object counts are checked as predict checks scenes'.
  void predict_graphs(const GraphBatch& batch, GraphPrediction& out);
  // Throws the Error predict raises for a scene of `objects` objects outside the model's trained
  // object counts (unless options().allow_untrained_object_counts); `what` begins its message.
  void check_trained_objects(std::size_t objects, const std::string& what) const;

  const Model& model() const { return model_; }
  // The options in force: threads and isa resolved to the values in use.
  const PredictorOptions& options() const;

 private:
  struct Workspace;
  // The shared body of the scene-level predict calls (scenes already checked).
  template <class SceneOf>
  void run_scenes(std::size_t count, SceneOf scene_of, std::span<const Push> pushes, std::span<const Pusher> pushers,
                  std::vector<Scene>& out);
  Model model_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace pushgn
#pragma GCC visibility pop
