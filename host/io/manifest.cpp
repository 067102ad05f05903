#include "io/manifest.h"

#include <cctype>
#include <fstream>
#include <thread>

#include "io/atomic_file.h"

namespace stochspec {
namespace {
std::string gCommandLine;
}

nlohmann::json toolJson() { return {{"name", "stochspec"}, {"version", STOCHSPEC_VERSION}, {"commit", kGitCommit}}; }

std::string toolLine() { return "stochspec " + std::string(STOCHSPEC_VERSION) + " (" + kGitCommit + ")"; }

std::string deviceLine(const vk::DeviceInfo& d) { return deviceLine(deviceJson(d)); }

std::string deviceLine(const nlohmann::json& d) {
  return d.value("name", "") + " (" + d.value("driver", "") + " " + d.value("driver_info", "") + ")";
}

nlohmann::json deviceJson(const vk::DeviceInfo& d) {
  return {{"name", d.name}, {"type", d.type}, {"driver", d.driver}, {"driver_info", d.driverInfo}, {"api", d.api}};
}

nlohmann::json hostJson() {
  std::string cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return {{"cpu", cpu}, {"threads", std::thread::hardware_concurrency()}};
}

nlohmann::json provenanceJson(const vk::DeviceInfo* device, nlohmann::json fields) {
  fields["tool"] = toolJson();
  fields["command"] = commandLine();
  fields["host"] = hostJson();
  if (device) fields["device"] = deviceJson(*device);
  return fields;
}

void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& json) {
  writeTextFile(path, json.dump(2) + "\n");
}

void setCommandLine(int argc, char** argv) {
  gCommandLine.clear();
  for (int i = 0; i < argc; ++i) {
    std::string arg = i == 0 ? "stochspec" : argv[i];
    if (!gCommandLine.empty()) gCommandLine += ' ';
    gCommandLine += arg.find(' ') == std::string::npos ? arg : "'" + arg + "'";
  }
}

const std::string& commandLine() { return gCommandLine; }

std::string deviceSlug(const std::string& name) {
  std::string slug;
  for (char c : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.';
    if (keep)
      slug += char(std::tolower(static_cast<unsigned char>(c)));
    else if (!slug.empty() && slug.back() != '-')
      slug += '-';
  }
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  return slug;
}

}  // namespace stochspec
