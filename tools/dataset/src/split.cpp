// The split by scene: 70 / 20 / 10 % from a fixed hash, so a scene never straddles two splits.
#include "dataset/dataset.hpp"
#include "dataset/mix.hpp"

namespace pushgn::data {

Split split_of_scene(std::uint64_t scene) {
  const std::uint64_t bucket = splitmix64(scene) % 100;
  if (bucket < 70) return Split::train;
  if (bucket < 90) return Split::validation;
  return Split::test;
}

const char* split_name(Split split) {
  switch (split) {
    case Split::train:
      return "train";
    case Split::validation:
      return "validation";
    case Split::test:
      return "test";
  }
  return "?";
}

Split parse_split(const std::string& name) {
  for (Split s : {Split::train, Split::validation, Split::test}) {
    if (name == split_name(s)) return s;
  }
  throw Error("unknown split '" + name + "' (expected train, validation or test)");
}

}  // namespace pushgn::data
