// One Vulkan context per test suite, with the validation layer on; any message it emits fails the test, and a
// missing device fails it too (the gpu label promises a device: tests never skip).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "samplers/sampler_key.h"
#include "spectrum/gpu_spectrum.h"
#include "vk/context.h"

namespace stochspec {

class GpuTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ctx_ = new vk::Context;
    try {
      vk::createContext(*ctx_, {"", true});
    } catch (const std::exception& e) {
      error_ = e.what();
      delete ctx_;
      ctx_ = nullptr;
    }
  }
  static void TearDownTestSuite() {
    if (!ctx_) return;
    const int messages = ctx_->validationMessages.load();
    vk::destroyContext(*ctx_);
    delete ctx_;
    ctx_ = nullptr;
    EXPECT_EQ(messages, 0) << "Vulkan validation messages in this suite";
  }
  void SetUp() override { ASSERT_NE(ctx_, nullptr) << "cannot create a Vulkan context: " << error_; }
  void TearDown() override {
    if (ctx_) {
      EXPECT_EQ(ctx_->validationMessages.load(), 0) << "Vulkan validation messages (see stderr)";
    }
  }

  static SamplerRun makeRun(const std::string& key, int n, std::uint32_t seed) {
    SamplerRun run{parseSamplerKey(key), n, seed};
    validatePointCount(run.spec, n);
    return run;
  }

  static inline vk::Context* ctx_ = nullptr;
  static inline std::string error_;
};

}  // namespace stochspec
