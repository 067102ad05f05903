#include "vk/timer.h"

#include "common/error.h"

namespace stochspec::vk {

GpuTimer::GpuTimer(Context& ctx, uint32_t capacity) : ctx_(ctx), capacity_(capacity) {
  if (!ctx.timestamps) return;
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = capacity;
  check(vkCreateQueryPool(ctx.device, &info, nullptr, &pool_), "vkCreateQueryPool");
}

GpuTimer::~GpuTimer() {
  if (pool_) vkDestroyQueryPool(ctx_.device, pool_, nullptr);
}

void GpuTimer::reset(VkCommandBuffer cmd) {
  stages_.clear();
  if (!pool_) return;
  vkCmdResetQueryPool(cmd, pool_, 0, capacity_);
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, 0);
}

void GpuTimer::mark(VkCommandBuffer cmd, const std::string& stage) {
  if (!pool_) return;
  if (stages_.size() + 2 > capacity_) throw Error(Exit::internal, "GpuTimer capacity exceeded");
  stages_.push_back(stage);
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, uint32_t(stages_.size()));
}

void GpuTimer::collect() {
  if (!pool_ || stages_.empty()) return;
  std::vector<uint64_t> ticks(stages_.size() + 1);
  check(vkGetQueryPoolResults(ctx_.device, pool_, 0, uint32_t(ticks.size()), ticks.size() * sizeof(uint64_t),
                              ticks.data(), sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults");
  double period = ctx_.properties.limits.timestampPeriod * 1e-6;  // ns per tick → ms
  for (size_t i = 0; i < stages_.size(); ++i) totals_[stages_[i]] += double(ticks[i + 1] - ticks[i]) * period;
}

}  // namespace stochspec::vk
