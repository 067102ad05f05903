#include "vk/program.h"

#include <string>

#include "common/error.h"
#include "vk/embedded_shaders.h"

namespace stochspec::vk {

Program createProgram(Context& ctx, std::string_view shader, uint32_t bindings, uint32_t pushSize,
                      const std::vector<uint32_t>& specialization) {
  return createProgram(ctx, shader, std::vector<VkDescriptorType>(bindings, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
                       pushSize, specialization);
}

Program createProgram(Context& ctx, std::string_view shader, const std::vector<VkDescriptorType>& types,
                      uint32_t pushSize, const std::vector<uint32_t>& specialization) {
  const auto bindings = uint32_t(types.size());
  const EmbeddedShader* code = nullptr;
  for (const auto& s : embeddedShaders())
    if (s.name == shader) code = &s;
  if (!code) throw Error(Exit::internal, "shader '" + std::string(shader) + "' is not embedded");

  Program p;
  p.types = types;
  p.pushSize = pushSize;
  VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  moduleInfo.codeSize = code->count * sizeof(uint32_t);
  moduleInfo.pCode = code->words;
  check(vkCreateShaderModule(ctx.device, &moduleInfo, nullptr, &p.module), "vkCreateShaderModule");

  std::vector<VkDescriptorSetLayoutBinding> slots(bindings);
  for (uint32_t i = 0; i < bindings; ++i) slots[i] = {i, types[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = bindings;
  setInfo.pBindings = slots.data();
  check(vkCreateDescriptorSetLayout(ctx.device, &setInfo, nullptr, &p.setLayout), "vkCreateDescriptorSetLayout");

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushSize};
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &p.setLayout;
  layoutInfo.pushConstantRangeCount = pushSize ? 1 : 0;
  layoutInfo.pPushConstantRanges = &range;
  check(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &p.layout), "vkCreatePipelineLayout");

  std::vector<VkSpecializationMapEntry> entries(specialization.size());
  for (uint32_t i = 0; i < entries.size(); ++i) entries[i] = {i, i * uint32_t(sizeof(uint32_t)), sizeof(uint32_t)};
  VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(), specialization.size() * sizeof(uint32_t),
                            specialization.data()};
  VkComputePipelineCreateInfo pipelineInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pipelineInfo.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = p.module;
  pipelineInfo.stage.pName = "main";
  pipelineInfo.stage.pSpecializationInfo = &spec;
  pipelineInfo.layout = p.layout;
  check(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &pipelineInfo, nullptr, &p.pipeline),
        "vkCreateComputePipelines");
  return p;
}

void destroyProgram(Context& ctx, Program& p) {
  vkDestroyPipeline(ctx.device, p.pipeline, nullptr);
  vkDestroyPipelineLayout(ctx.device, p.layout, nullptr);
  vkDestroyDescriptorSetLayout(ctx.device, p.setLayout, nullptr);
  vkDestroyShaderModule(ctx.device, p.module, nullptr);
  p = Program{};
}

void dispatch(Context& ctx, VkCommandBuffer cmd, const Program& p, std::initializer_list<const Buffer*> buffers,
              const void* push, uint32_t groupsX, uint32_t groupsY, uint32_t groupsZ) {
  if (buffers.size() > p.types.size()) throw Error(Exit::internal, "dispatch: more buffers than bindings");
  std::vector<VkDescriptorBufferInfo> infos;
  std::vector<const Buffer*> list(buffers);
  for (const Buffer* b : list) infos.push_back({b->buffer, 0, VK_WHOLE_SIZE});
  std::vector<VkWriteDescriptorSet> writes(infos.size());
  for (uint32_t i = 0; i < writes.size(); ++i) {
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = p.types[i];
    if (p.types[i] == VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER) {
      if (!list[i]->texel)
        throw Error(Exit::internal, "dispatch: binding " + std::to_string(i) + " needs a texel view");
      writes[i].pTexelBufferView = &list[i]->texel;
    } else {
      writes[i].pBufferInfo = &infos[i];
    }
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
  ctx.cmdPushDescriptorSet(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, uint32_t(writes.size()), writes.data());
  if (p.pushSize) vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, p.pushSize, push);
  vkCmdDispatch(cmd, groupsX, groupsY, groupsZ);
}

}  // namespace stochspec::vk
