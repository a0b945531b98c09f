// The process steps' training-mode forward and backward (core_steps.hpp).
#include "trainer/native/core_steps.hpp"

#include <span>

#include "pushgn/wiring.hpp"

namespace pushgn::train::native {
namespace {

bool pooled_route(BlockRoute route) { return route == BlockRoute::to_receiver || route == BlockRoute::to_graph; }

// The wiring (pushgn/wiring.hpp) on one batch: rows, latents, indices and counts by latent set and
// route.
template <class T>
struct Walk {
  const CoreGraph& g;
  CoreSteps<T>& steps;
  const Aggregation aggregation;
  const std::size_t step_count;

  // Whether the pool of `route` is a mean (pools_mean); only pooled routes ask.
  bool mean(BlockRoute route) const { return pools_mean(aggregation, route == BlockRoute::to_graph); }

  std::size_t rows_of(LatentSet x) const {
    return x == LatentSet::edge ? g.edges : x == LatentSet::node ? g.nodes : g.graphs;
  }
  Rows<T>& state(LatentSet x, std::size_t step) const {
    return x == LatentSet::edge ? steps.e[step] : x == LatentSet::node ? steps.v[step] : steps.u[step];
  }
  Rows<T>& dstate(LatentSet x) const {
    return x == LatentSet::edge ? steps.de : x == LatentSet::node ? steps.dv : steps.du;
  }
  // Step `step`'s update of x: the output of the update that writes x.
  const Rows<T>& updated(LatentSet x, std::size_t step) const {
    if (rows_of(x) == 0) return steps.empty;
    std::size_t i = 0;
    while (kCoreUpdates[i].output != x) ++i;
    return steps.core[step][i].output();
  }
  // Gathered routes: row -> source row; pooled routes: source row -> row.
  const std::int32_t* index_of(BlockRoute route, LatentSet rows, LatentSet source) const {
    const std::int32_t* const indices[] = {nullptr, g.senders, g.receivers, g.edge_graph,
                                           g.node_graph};  // BlockIndex order
    return indices[static_cast<int>(block_index(route, rows, source))];
  }
  const std::vector<T>& count_of(BlockRoute route, LatentSet source) const {
    if (route == BlockRoute::to_receiver) return steps.in_degree;
    return source == LatentSet::edge ? steps.graph_edges : steps.graph_nodes;
  }
};

template <class T>
Walk<T> walk(const Architecture& arch, const CoreGraph& g, CoreSteps<T>& steps) {
  return {g, steps, arch.aggregation, static_cast<std::size_t>(arch.steps)};
}

}  // namespace

template <class T>
void core_prepare(const Architecture& arch, const CoreGraph& g, CoreSteps<T>& w) {
  const std::size_t steps = static_cast<std::size_t>(arch.steps);
  w.v.resize(steps + 1);
  w.e.resize(steps + 1);
  w.u.resize(steps + 1);
  w.core.resize(steps);
  w.pooled.resize(steps);
  w.empty.zero(0, static_cast<std::size_t>(arch.edge_latent));
  // Mean aggregation's counts: incoming edges per node, nodes and edges per graph.
  if (arch.aggregation == Aggregation::sum) return;
  w.in_degree.assign(g.nodes, T(0));
  w.graph_nodes.assign(g.graphs, T(0));
  w.graph_edges.assign(g.graphs, T(0));
  for (std::size_t k = 0; k < g.edges; ++k) {
    w.in_degree[static_cast<std::size_t>(g.receivers[k])] += T(1);
    w.graph_edges[static_cast<std::size_t>(g.edge_graph[k])] += T(1);
  }
  for (std::size_t i = 0; i < g.nodes; ++i) w.graph_nodes[static_cast<std::size_t>(g.node_graph[i])] += T(1);
}

template <class T>
void core_forward(DenseOps<T>& ops, const Architecture& arch, const ParameterLayout& layout, const T* params,
                  T* running, const CoreGraph& graph, CoreSteps<T>& steps, Rows<T>& proj, std::vector<T>& partial) {
  const Walk<T> w = walk(arch, graph, steps);
  for (std::size_t s = 0; s < w.step_count; ++s) {
    const int set = static_cast<int>(s);
    for (std::size_t ci = 0; ci < kCoreUpdates.size(); ++ci) {
      const CoreUpdate& c = kCoreUpdates[ci];
      const std::size_t rows = w.rows_of(c.output);
      std::array<InputBlock<T>, 4> in{};
      for (int b = 0; b < c.block_count; ++b) {
        const InputBlockSpec& spec = c.blocks[b];
        const Rows<T>& src = spec.updated ? w.updated(spec.source, s) : w.state(spec.source, s);
        const std::int32_t* index = w.index_of(spec.route, c.output, spec.source);
        if (pooled_route(spec.route)) {
          Rows<T>& sum = w.steps.pooled[s][ci][static_cast<std::size_t>(b)];
          sum.zero(rows, static_cast<std::size_t>(latent_width(arch, spec.source)));
          if (src.rows > 0) {
            scatter_add(sum, src, index);
            if (w.mean(spec.route)) divide_rows(sum, w.count_of(spec.route, spec.source));
          }
          in[static_cast<std::size_t>(b)] = {&sum, nullptr, nullptr};
        } else {
          in[static_cast<std::size_t>(b)] = {&src, index, nullptr};
        }
      }
      if (rows == 0) continue;
      mlp_forward<T>(ops, layout.mlps[c.mlp], params, running, set,
                     std::span<const InputBlock<T>>(in.data(), c.block_count), rows, w.steps.core[s][ci], proj,
                     partial);
    }
    for (LatentSet x : {LatentSet::edge, LatentSet::node, LatentSet::global}) {
      const std::size_t width = static_cast<std::size_t>(latent_width(arch, x));
      if (w.rows_of(x) == 0) {
        w.state(x, s + 1).zero(0, width);
      } else if (arch.residual) {
        assign_sum(w.state(x, s + 1), w.state(x, s), w.updated(x, s));
      } else {
        assign(w.state(x, s + 1), w.updated(x, s));
      }
    }
  }
}

template <class T>
void core_backward(DenseOps<T>& ops, const Architecture& arch, const ParameterLayout& layout, const T* params, T* grads,
                   const CoreGraph& graph, CoreSteps<T>& steps, Rows<T>& scratch, std::vector<T>& partial) {
  const Walk<T> w = walk(arch, graph, steps);
  for (std::size_t s = w.step_count; s-- > 0;) {
    const int set = static_cast<int>(s);
    for (std::size_t ci = kCoreUpdates.size(); ci-- > 0;) {
      const CoreUpdate& c = kCoreUpdates[ci];
      const std::size_t rows = w.rows_of(c.output);
      if (rows == 0) continue;
      MlpTape<T>& tape = w.steps.core[s][ci];
      // The update's output feeds the next state (all of its gradient; without residual the
      // step's input starts from zero) and the pooled blocks of the later updates.
      Rows<T>& dy = tape.output_grad();
      assign(dy, w.dstate(c.output));
      for (std::size_t cj = kCoreUpdates.size(); cj-- > ci + 1;) {
        const CoreUpdate& later = kCoreUpdates[cj];
        for (int b = 0; b < later.block_count; ++b) {
          const InputBlockSpec& spec = later.blocks[b];
          if (!spec.updated || spec.source != c.output) continue;
          add_gathered(dy, w.steps.dpooled[cj][static_cast<std::size_t>(b)],
                       w.index_of(spec.route, later.output, spec.source));
        }
      }
      if (!arch.residual) w.dstate(c.output).zero(rows, static_cast<std::size_t>(latent_width(arch, c.output)));
      std::array<InputBlock<T>, 4> in{};
      for (int b = 0; b < c.block_count; ++b) {
        const InputBlockSpec& spec = c.blocks[b];
        const std::size_t bi = static_cast<std::size_t>(b);
        if (pooled_route(spec.route)) {
          Rows<T>& d = w.steps.dpooled[ci][bi];
          d.zero(rows, static_cast<std::size_t>(latent_width(arch, spec.source)));
          in[bi] = {&w.steps.pooled[s][ci][bi], nullptr, &d};
        } else {
          in[bi] = {&w.state(spec.source, s), w.index_of(spec.route, c.output, spec.source), &w.dstate(spec.source)};
        }
      }
      mlp_backward<T>(ops, layout.mlps[c.mlp], params, grads, set,
                      std::span<const InputBlock<T>>(in.data(), c.block_count), tape, scratch, partial);
      for (int b = 0; b < c.block_count; ++b) {  // a mean passes 1/count of its gradient to each term
        const InputBlockSpec& spec = c.blocks[b];
        if (pooled_route(spec.route) && w.mean(spec.route))
          divide_rows(w.steps.dpooled[ci][static_cast<std::size_t>(b)], w.count_of(spec.route, spec.source));
      }
    }
  }
}

#define PUSHGN_CORE_STEPS(T)                                                                              \
  template void core_prepare<T>(const Architecture&, const CoreGraph&, CoreSteps<T>&);                    \
  template void core_forward<T>(DenseOps<T>&, const Architecture&, const ParameterLayout&, const T*, T*,  \
                                const CoreGraph&, CoreSteps<T>&, Rows<T>&, std::vector<T>&);              \
  template void core_backward<T>(DenseOps<T>&, const Architecture&, const ParameterLayout&, const T*, T*, \
                                 const CoreGraph&, CoreSteps<T>&, Rows<T>&, std::vector<T>&);
PUSHGN_CORE_STEPS(float)
PUSHGN_CORE_STEPS(double)
#undef PUSHGN_CORE_STEPS

}  // namespace pushgn::train::native
