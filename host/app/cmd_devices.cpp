#include <cstdio>

#include "app/commands.h"
#include "common/error.h"
#include "common/scope_exit.h"

namespace stochspec {

Command addDevicesCommand(CLI::App& app, const GlobalOptions&) {
  CLI::App* cmd = app.add_subcommand("devices", "List the Vulkan devices the loader sees");
  return [cmd] {
    (void)cmd;
    const auto devices = vk::listDevices();
    if (devices.empty()) std::printf("no Vulkan devices (Debian: apt-get install mesa-vulkan-drivers)\n");
    for (const auto& d : devices)
      std::printf("%d  %-40s %-15s %s %s  api %s  fp64 %s  int64 %s%s\n", d.index, d.name.c_str(), d.type.c_str(),
                  d.driver.c_str(), d.driverInfo.c_str(), d.api.c_str(), d.float64 ? "yes" : "no",
                  d.int64 ? "yes" : "no", d.usable() ? "" : "  (unusable)");
    return 0;
  };
}

int withContext(const GlobalOptions& global, const std::function<int(vk::Context&)>& body) {
  vk::Context ctx;
  vk::createContext(ctx, {global.device, global.validate});
  ScopeExit destroy([&ctx] { vk::destroyContext(ctx); });
  const int code = body(ctx);
  if (ctx.validationMessages > 0)
    throw Error(Exit::internal, std::to_string(ctx.validationMessages.load()) + " Vulkan validation message(s)");
  return code;
}

}  // namespace stochspec
