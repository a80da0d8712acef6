// Errors as values across stage boundaries (after cesium-native's Result<T>):
// a stage returns its value plus the errors and warnings it met; it never throws
// for bad input data.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace merian {

template <class T>
struct Result {
  std::optional<T> value;
  std::vector<std::string> errors;
  std::vector<std::string> warnings;

  bool ok() const { return value.has_value() && errors.empty(); }
  static Result success(T v) { Result r; r.value = std::move(v); return r; }
  static Result failure(std::string why) { Result r; r.errors.push_back(std::move(why)); return r; }
};

}  // namespace merian
