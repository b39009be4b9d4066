#include "ddsolver/core/History.hpp"

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

const char* history_mode_name(HistoryMode m) {
  switch (m) {
    case HistoryMode::None:
      return "none";
    case HistoryMode::Energy:
      return "energy";
    case HistoryMode::InternalVariables:
      return "internal_variables";
  }
  return "?";
}

HistoryMode parse_history_mode(const std::string& name) {
  if (name == "none") return HistoryMode::None;
  if (name == "energy") return HistoryMode::Energy;
  if (name == "internal_variables") return HistoryMode::InternalVariables;
  throw Error("unknown history mode '" + name + "' (known: none, energy, internal_variables)");
}

}  // namespace dd
}  // namespace grainlab
