#include <iostream>

#include "host/app/cli/Commands.hpp"
#include "host/app/cli/Run.hpp"
#include "host/common/Version.hpp"

namespace grainlab {
namespace cli {

void add_info_command(CLI::App& app) {
  auto* sub = app.add_subcommand("info", "Print versions, Kokkos backends and the default execution space");
  sub->callback([] {
    run_in_kokkos([] {
      std::cout << build_info();
      std::cout << "default execution space " << Kokkos::DefaultExecutionSpace::name() << " with "
                << Kokkos::DefaultExecutionSpace().concurrency() << " threads\n";
      return 0;
    });
  });
}

}  // namespace cli
}  // namespace grainlab
