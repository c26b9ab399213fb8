#include "apps/btftile/commands.h"

#include <fmt/format.h>

namespace btf::app {

void addDevicesCommand(CLI::App& app, const GlobalOptions&, Action& action) {
  auto* cmd = app.add_subcommand("devices", "List the Vulkan devices btftile can use");
  cmd->callback([&action] {
    action = [] {
#ifdef BTFTILE_HAS_GPU
      fmt::print("(device listing not built yet)\n");
#else
      fmt::print("btftile was built without Vulkan (BTFTILE_GPU=OFF)\n");
#endif
    };
  });
}

}  // namespace btf::app
