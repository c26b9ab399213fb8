// btftile devices: the Vulkan devices btftile sees and the one it would use.
#include "apps/btftile/commands.h"

#ifdef BTFTILE_HAS_GPU
#include "compute/device_select.h"
#include "compute/instance.h"
#endif

#include <fmt/format.h>

#include <memory>
#include <string>

namespace btf::app {

void addDevicesCommand(CLI::App& app, const GlobalOptions&, Action& action) {
  auto* cmd = app.add_subcommand("devices", "List the Vulkan devices btftile can use and the one it picks");
  auto device = std::make_shared<std::string>();
  cmd->add_option("--device", *device,
                  "Pick the device whose name contains this text (case-insensitive); default: BTFTILE_DEVICE, "
                  "else discrete > integrated > virtual > CPU");
  cmd->callback([&action, device] {
    action = [device] {
#ifdef BTFTILE_HAS_GPU
      const compute::Result<compute::DeviceList> list = compute::listDevices(*device);
      if (!list) {
        // Not an error of the command: "no GPU here" is an answer.
        fmt::print("No Vulkan device available: {}\n", list.error());
        fmt::print("btftile still runs every command on the CPU path.\n");
        return;
      }
      const compute::DeviceList& l = list.value();
      fmt::print("Vulkan loader {}; {} device(s):\n", compute::formatVulkanVersion(l.loaderVersion),
                 l.devices.size());
      for (const compute::DeviceInfo& d : l.devices) {
        const bool chosen = static_cast<int>(d.index) == l.chosen;
        fmt::print("{} [{}] {}\n", chosen ? "*" : " ", d.index, d.name);
        fmt::print("      type {}, Vulkan {}, driver {}{}\n", compute::deviceKindName(d.kind),
                   compute::formatVulkanVersion(d.apiVersion), d.driverName.empty() ? "?" : d.driverName,
                   d.driverInfo.empty() ? "" : fmt::format(" ({})", d.driverInfo));
        fmt::print("      device-local memory {:.1f} GiB; {}\n", static_cast<double>(d.deviceLocalBytes) / (1 << 30),
                   d.usable ? "usable" : "not usable: " + d.unusableReason);
      }
      if (l.chosen >= 0)
        fmt::print("btftile uses [{}] {} (override with BTFTILE_DEVICE=<name> or --device).\n", l.chosen,
                   l.devices[static_cast<std::size_t>(l.chosen)].name);
      else
        fmt::print("btftile would use none of them: {}\n", l.chooseError);
#else
      fmt::print("btftile was built without Vulkan (BTFTILE_GPU=OFF); every command runs on the CPU.\n");
#endif
    };
  });
}

}  // namespace btf::app
