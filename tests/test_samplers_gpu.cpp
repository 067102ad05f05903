// Every family of shaders/common/shared.h's list against its CPU twin on the device, and the sampler shaders'
// dispatch: each writes a family of its own kind and refuses (kUnknownFamilyWord everywhere) every other number.
// The families come from the list, so a strategy added to it without a device or CPU twin fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "gpu_fixture.h"
#include "samplers/cpu_samplers.h"
#include "samplers/gpu_samplers.h"
#include "shared.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/program.h"

namespace stochspec {
namespace {

// Keys that cover each family and the modifiers that change what its shader computes. No `default:`: a new
// family does not compile here until it has keys.
std::vector<std::string> keysOf(Family f) {
  switch (f) {
    case Family::random:
      return {"random"};
    case Family::grid:
      return {"grid"};
    case Family::ujitter:
      return {"ujitter"};
    case Family::jitter:
      return {"jitter"};
    case Family::gjitter:
      return {"gjitter:0.1", "gjitter.unit.clamp:0.2", "gjitter.radial:0.3"};
    case Family::bjitter:
      return {"bjitter:0.3", "bjitter.clamp:1", "bjitter.radial:0.7", "bjitter.n.radial:6"};
    case Family::ugjitter:
      return {"ugjitter:1,0.25", "ugjitter:0.5,0"};
    case Family::rotgrid:
      return {"rotgrid"};
    case Family::sobol:
      return {"sobol"};
    case Family::sobolSkip:
      return {"sobol.skip"};
    case Family::sobolShift:
      return {"sobol.shift"};
    case Family::sobolLinear:
      return {"sobol.lms"};
    case Family::sobolOwen:
      return {"sobol.owen"};
    case Family::halton:
      return {"halton"};
    case Family::hammersley:
      return {"hammersley"};
    case Family::lhs:
      return {"lhs"};
    case Family::poisson:
      return {"poisson"};
    case Family::poissonMaximal:
      return {"poisson.maximal"};
  }
  return {};
}

constexpr int kN = 64;  // a square, for the grid-based families
constexpr int kRealizations = 3;

class SamplerTwins : public GpuTest {};

TEST_F(SamplerTwins, EveryFamilyOfTheListIsItsCpuTwinBitForBit) {
  for (const Family f : allFamilies()) {
    const std::vector<std::string> keys = keysOf(f);
    ASSERT_FALSE(keys.empty()) << "family " << std::uint32_t(f);
    for (const std::string& key : keys) {
      const SamplerRun run = makeRun(key, kN, 2026);
      ASSERT_EQ(run.spec.family, f) << key;
      const PointSet device = samplePoints(*ctx_, run, kRealizations);
      const PointSet twin = generatePoints(run, 0, kRealizations);
      ASSERT_EQ(device.xy.size(), twin.xy.size()) << key;
      const auto differ = std::mismatch(device.xy.begin(), device.xy.end(), twin.xy.begin());
      EXPECT_TRUE(differ.first == device.xy.end())
          << key << ": word " << (differ.first - device.xy.begin()) << " is " << *differ.first << " on the device, "
          << *differ.second << " in the twin (" << gpu::kUnknownFamilyWord << ": the shader has no branch for it)";
    }
  }
}

// One dispatch of `program` with `push` over kN points of one realization, read back.
std::vector<std::uint32_t> dispatchOnce(vk::Context& ctx, const vk::Program& program, const gpu::SamplerPush& push) {
  vk::Buffer points = vk::createBuffer(ctx, 8 * kN, vk::Memory::host);
  vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
    vk::dispatch(ctx, cmd, program, {&points}, &push, (kN + gpu::kSamplerGroup - 1) / gpu::kSamplerGroup, 1);
    vk::computeBarrier(cmd);
  });
  const auto* words = static_cast<const std::uint32_t*>(points.mapped);
  std::vector<std::uint32_t> out(words, words + 2 * kN);
  vk::destroyBuffer(ctx, points);
  return out;
}

// Each shader computes the families of its kind and no other: a family number it has no branch for, one of
// another kind or one past the list, gives kUnknownFamilyWord in every coordinate, never another strategy.
TEST_F(SamplerTwins, EachShaderRefusesEveryFamilyNumberNotOfItsKind) {
  SamplerStage stage = createSamplerStage(*ctx_);
  const std::pair<const vk::Program*, FamilyKind> shaders[] = {{&stage.random, FamilyKind::random},
                                                               {&stage.stratified, FamilyKind::grid},
                                                               {&stage.sequences, FamilyKind::sequence}};
  const SamplerRun grid = makeRun("grid", kN, 7);
  for (std::uint32_t number = 0; number <= kFamilyCount; ++number) {
    const bool known = number < kFamilyCount;
    gpu::SamplerPush push = samplerPush(known ? makeRun(keysOf(Family(number)).front(), kN, 7) : grid, 0);
    push.family = number;
    for (const auto& [program, kind] : shaders) {
      const std::vector<std::uint32_t> words = dispatchOnce(*ctx_, *program, push);
      const auto refused = std::count(words.begin(), words.end(), gpu::kUnknownFamilyWord);
      if (known && familyKind(Family(number)) == kind)
        EXPECT_LT(refused, long(words.size())) << "family " << number << ": its own shader refuses it";
      else
        EXPECT_EQ(refused, long(words.size())) << "family " << number << " runs on a shader of another kind";
    }
  }
  destroySamplerStage(*ctx_, stage);
}

}  // namespace
}  // namespace stochspec
