#include <cstdio>
#include <memory>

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

int withContexts(const GlobalOptions& global, const std::function<int(const std::vector<vk::Context*>&)>& body) {
  std::vector<std::string> names;
  if (global.device == "all") {
    for (const auto& d : vk::listDevices())
      if (d.usable()) names.push_back(std::to_string(d.index));
  } else {
    std::string rest = global.device;
    for (std::size_t comma; (comma = rest.find(',')) != std::string::npos; rest = rest.substr(comma + 1))
      names.push_back(rest.substr(0, comma));
    names.push_back(rest);
  }
  for (const auto& n : names)
    if (n.empty() && names.size() > 1) throw Error(Exit::usage, "--device: empty entry in '" + global.device + "'");
  if (names.empty()) throw Error(Exit::noDevice, "--device all: no usable Vulkan device");
  // Contexts hold an atomic and must not move.
  std::vector<std::unique_ptr<vk::Context>> contexts;
  ScopeExit destroy([&contexts] {
    for (auto& c : contexts) vk::destroyContext(*c);
  });
  std::vector<vk::Context*> pointers;
  for (const auto& n : names) {
    contexts.push_back(std::make_unique<vk::Context>());
    try {
      vk::createContext(*contexts.back(), {n, global.validate});
    } catch (...) {
      contexts.pop_back();  // createContext cleaned up after itself
      throw;
    }
    pointers.push_back(contexts.back().get());
  }
  const int code = body(pointers);
  int messages = 0;
  for (const auto& c : contexts) messages += c->validationMessages;
  if (messages > 0) throw Error(Exit::internal, std::to_string(messages) + " Vulkan validation message(s)");
  return code;
}

}  // namespace stochspec
