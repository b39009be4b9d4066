/// \file Names.cpp
/// \brief The rule of plain names (see Names.hpp).
#include "host/common/Names.hpp"

#include <cctype>

namespace grainlab {

bool is_plain_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  if (s.find_first_not_of('.') == std::string::npos) return false;  // "." and "..": not a folder name
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

}  // namespace grainlab
