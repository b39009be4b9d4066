/// \file Names.hpp
/// \brief The rule for the names users give runs, stages, campaigns and paths: each may
///        become one component of a file or folder name.
#pragma once

#include <string>

namespace grainlab {

/// \brief Whether `name` is 1 to 64 letters, digits, '_', '-', '.' and not only dots ("."
///        and ".." are not folder names).
bool is_plain_name(const std::string& name);

}  // namespace grainlab
