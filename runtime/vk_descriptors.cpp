#include "runtime/vk_descriptors.h"

#include <algorithm>
#include <vector>

#include "runtime/vk_check.h"

namespace boxcast {

VkDescriptorSetLayout createSetLayout(VkDevice device,
                                      std::span<const VkDescriptorSetLayoutBinding> bindings) {
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = static_cast<uint32_t>(bindings.size());
  info.pBindings = bindings.data();
  VkDescriptorSetLayout layout;
  VK_CHECK(vkCreateDescriptorSetLayout(device, &info, nullptr, &layout));
  return layout;
}

VkPipelineLayout createPipelineLayout(VkDevice device, std::span<const VkDescriptorSetLayout> sets,
                                      const VkPushConstantRange* push) {
  VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  info.setLayoutCount = static_cast<uint32_t>(sets.size());
  info.pSetLayouts = sets.data();
  info.pushConstantRangeCount = push ? 1 : 0;
  info.pPushConstantRanges = push;
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device, &info, nullptr, &layout));
  return layout;
}

VkDescriptorPool createDescriptorPool(VkDevice device, uint32_t max_sets,
                                      std::span<const VkDescriptorPoolSize> sizes) {
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.maxSets = max_sets;
  info.poolSizeCount = static_cast<uint32_t>(sizes.size());
  info.pPoolSizes = sizes.data();
  VkDescriptorPool pool;
  VK_CHECK(vkCreateDescriptorPool(device, &info, nullptr, &pool));
  return pool;
}

VkDescriptorSet allocateDescriptorSet(VkDevice device, VkDescriptorPool pool,
                                      VkDescriptorSetLayout layout) {
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device, &alloc, &set));
  return set;
}

PassBindings createPassBindings(VkDevice device,
                                std::span<const VkDescriptorSetLayoutBinding> bindings,
                                const VkPushConstantRange& push) {
  PassBindings pass;
  pass.set_layout = createSetLayout(device, bindings);
  pass.layout = createPipelineLayout(device, {&pass.set_layout, 1}, &push);
  std::vector<VkDescriptorPoolSize> sizes;
  for (const VkDescriptorSetLayoutBinding& b : bindings) {
    auto same = [&](const VkDescriptorPoolSize& s) { return s.type == b.descriptorType; };
    auto found = std::find_if(sizes.begin(), sizes.end(), same);
    if (found == sizes.end())
      sizes.push_back({b.descriptorType, b.descriptorCount});
    else
      found->descriptorCount += b.descriptorCount;
  }
  pass.pool = createDescriptorPool(device, 1, sizes);
  pass.set = allocateDescriptorSet(device, pass.pool, pass.set_layout);
  return pass;
}

void destroyPassBindings(VkDevice device, PassBindings& pass) {
  vkDestroyDescriptorPool(device, pass.pool, nullptr);
  vkDestroyPipelineLayout(device, pass.layout, nullptr);
  vkDestroyDescriptorSetLayout(device, pass.set_layout, nullptr);
  pass = PassBindings{};
}

void writeDescriptorSet(VkDevice device, VkDescriptorSet set,
                        std::span<const DescriptorWrite> writes) {
  std::vector<VkWriteDescriptorSet> vk_writes(writes.size());
  for (size_t i = 0; i < writes.size(); ++i) {
    const DescriptorWrite& w = writes[i];
    VkWriteDescriptorSet& v = vk_writes[i];
    v.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    v.dstSet = set;
    v.dstBinding = w.binding;
    v.descriptorCount = 1;
    v.descriptorType = w.type;
    const bool buffer =
        w.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER || w.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    if (buffer)
      v.pBufferInfo = &w.buffer;
    else
      v.pImageInfo = &w.image;
  }
  vkUpdateDescriptorSets(device, uint32_t(vk_writes.size()), vk_writes.data(), 0, nullptr);
}

}  // namespace boxcast
