/// \file ViewTransfer.hpp
/// \brief Generic copies between Kokkos views (rank 1, or rank 2 with a static second
///        extent, LayoutRight) and flat row-major std::vectors, used by the DEM
///        checkpoint state so that no field needs a hand-written copy.
#pragma once

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "host/common/Error.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace dem {

/// \brief Values per row of View: 1 for rank 1, the static second extent for rank 2.
template <class View>
constexpr size_t view_columns() {
  static_assert(View::rank == 1 || (View::rank == 2 && View::rank_dynamic == 1),
                "grainlab::view_columns: rank-1 views or rank-2 views with a static second extent only");
  return View::rank == 1 ? 1 : View::static_extent(1);
}

/// \brief Host copy of a whole view as a flat row-major vector.
template <class View>
std::vector<typename View::non_const_value_type> view_to_vector(const View& v) {
  static_assert(View::rank == 1 || std::is_same<typename View::array_layout, Kokkos::LayoutRight>::value,
                "grainlab::view_to_vector: rank-2 views must be LayoutRight");
  auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  return std::vector<typename View::non_const_value_type>(m.data(), m.data() + m.size());
}

/// \brief New view labelled `label` holding `data` (rows = data.size() / view_columns).
///        Throws grainlab::Error naming `label` when data.size() is not a multiple of the columns.
template <class View>
View vector_to_view(const std::string& label, const std::vector<typename View::non_const_value_type>& data) {
  static_assert(View::rank == 1 || std::is_same<typename View::array_layout, Kokkos::LayoutRight>::value,
                "grainlab::vector_to_view: rank-2 views must be LayoutRight");
  constexpr size_t cols = view_columns<View>();
  require(data.size() % cols == 0, label, ": ", data.size(), " values are not rows of ", cols);
  View v(Kokkos::ViewAllocateWithoutInitializing(label), data.size() / cols);
  auto m = Kokkos::create_mirror_view(v);
  std::copy(data.begin(), data.end(), m.data());
  Kokkos::deep_copy(v, m);
  return v;
}

/// \brief Overwrite an existing view with `data`; throws grainlab::Error naming `what`
///        when the sizes differ.
template <class View>
void copy_vector_into(const std::string& what, const std::vector<typename View::non_const_value_type>& data,
                      const View& v) {
  require(data.size() == v.size(), what, ": state holds ", data.size(), " values, the engine needs ",
          v.size());
  auto m = Kokkos::create_mirror_view(v);
  std::copy(data.begin(), data.end(), m.data());
  Kokkos::deep_copy(v, m);
}

}  // namespace dem
}  // namespace grainlab
