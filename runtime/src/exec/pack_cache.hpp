// The packed weights of a Model, one PackedModel per (kernel table, precision), made on first
// use and shared by every executor of that model and its copies (the "load once, share
// everywhere" of an immutable model; a Predictor is then only a workspace).
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "exec/packed_model.hpp"
#include "pushgn/model.hpp"

namespace pushgn::detail {

struct PackCache {
  struct Entry {
    const kernels::KernelTable* table;
    Precision precision;
    std::shared_ptr<const PackedModel> packed;
  };
  std::mutex mutex;
  std::vector<Entry> entries;
};

// What runtime code may see of a Model beyond its public interface.
struct ModelAccess {
  // The model packed for `table` and `precision`: the shared copy, packed now if none exists yet.
  static std::shared_ptr<const PackedModel> packed(const Model& model, const kernels::KernelTable& table,
                                                   Precision precision);
};

}  // namespace pushgn::detail
