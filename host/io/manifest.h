// JSON manifests: what ran, where, with which configuration and how long it took.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "vk/context.h"

namespace stochspec {

// The commit the binary was built from ("-dirty" with local changes); generated at build time.
extern const char* const kGitCommit;

// {"name", "version", "commit"}
nlohmann::json toolJson();
// {"name", "type", "driver", "driver_info", "api"}
nlohmann::json deviceJson(const vk::DeviceInfo& device);
// {"cpu", "threads"}: the machine the host ran on (for lavapipe, also the device's silicon).
nlohmann::json hostJson();
// `fields` plus what every results file records of where it came from: "tool", "command", "host" and, when a
// device ran (device not null), "device".
nlohmann::json provenanceJson(const vk::DeviceInfo* device, nlohmann::json fields);
// What every text output (CSV comments, markdown reports) says of where it came from, as provenanceJson says it
// in manifests: "stochspec VERSION (commit)" and a device as "name (driver driver_info)".
std::string toolLine();
std::string deviceLine(const vk::DeviceInfo& device);
// The same from a manifest's `device` object (deviceJson): what a merge knows of the shards' devices.
std::string deviceLine(const nlohmann::json& device);
// "llvmpipe (LLVM 15.0.6, 256 bits)" → "llvmpipe-llvm-15.0.6-256-bits": a folder name per device.
std::string deviceSlug(const std::string& name);
// Pretty-printed, written atomically.
void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& json);

// The command line as typed, for manifests ("stochspec spectrum -s jitter …").
void setCommandLine(int argc, char** argv);
const std::string& commandLine();

}  // namespace stochspec
