// The shared packed weights of a Model (see pack_cache.hpp).
#include "exec/pack_cache.hpp"

namespace pushgn::detail {

std::shared_ptr<const PackedModel> ModelAccess::packed(const Model& model, const kernels::KernelTable& table,
                                                       Precision precision) {
  PackCache& cache = *model.packs_;
  // One lock over lookup and packing: a second thread asking for the same packing waits for the
  // first instead of packing a copy of its own.
  std::lock_guard<std::mutex> lock(cache.mutex);
  for (const PackCache::Entry& e : cache.entries) {
    if (e.table == &table && e.precision == precision) return e.packed;
  }
  auto packed = std::make_shared<const PackedModel>(*model.params_, table, precision);
  cache.entries.push_back({&table, precision, packed});
  return packed;
}

}  // namespace pushgn::detail
