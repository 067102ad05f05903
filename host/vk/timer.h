// GPU timestamps: named intervals between marks written into the command stream.
#pragma once

#include <vulkan/vulkan.h>

#include <map>
#include <string>
#include <vector>

#include "vk/context.h"

namespace stochspec::vk {

class GpuTimer {
 public:
  GpuTimer(Context& ctx, uint32_t capacity);  // capacity: marks per submission
  ~GpuTimer();
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  void reset(VkCommandBuffer cmd);                           // start of a submission
  void mark(VkCommandBuffer cmd, const std::string& stage);  // the interval since the previous mark is `stage`
  void collect();                                            // after the submission finished: add to totals

  const std::map<std::string, double>& totalsMs() const { return totals_; }
  bool available() const { return pool_ != VK_NULL_HANDLE; }

 private:
  Context& ctx_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t capacity_;
  std::vector<std::string> stages_;  // stages_[i] ends at mark i + 1
  std::map<std::string, double> totals_;
};

}  // namespace stochspec::vk
