// Typed, validating access to JSON fields; every error names where the field is.
#pragma once

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "pushgn/types.hpp"

namespace pushgn::detail {

// Turns a JSON path into "<source>:<line>: <path>" for messages.
using Where = std::function<std::string(const std::string& path)>;

// The member `key` of the object at `path`; throws if `j` is no object or lacks it.
const nlohmann::json& member(const nlohmann::json& j, const std::string& path, const std::string& key,
                             const Where& where);

// An array of exactly N finite numbers.
template <std::size_t N>
std::array<double, N> read_numbers(const nlohmann::json& j, const std::string& path, const Where& where);

// An object {"position","rotation","size"[,"name"]}, validated.
Object read_object(const nlohmann::json& j, const std::string& path, const Where& where);

// {"position","rotation","size"} plus "name" when set and `with_name`.
nlohmann::json object_to_json(const Object& o, bool with_name);

}  // namespace pushgn::detail
