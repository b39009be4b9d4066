/// \file FiniteCheck.hpp
/// \brief Refusal of non-finite coordinates, shared by every index kind.
#pragma once

#include <cstdint>
#include <string>

namespace grainlab {
namespace search {
namespace detail {

/// \brief Throw SearchError naming the first row (of `what`, e.g. "data" or "query") of
///        the n x d row-major array that holds a NaN or infinity, its column and value.
void check_finite_rows(const float* rows, int64_t n, int d, const std::string& index, const char* what);

}  // namespace detail
}  // namespace search
}  // namespace grainlab
