// Descriptor set layouts, pipeline layouts, descriptor pools and sets. Every set here holds single
// descriptors, one per binding, written when the set is made or a buffer it names grows.
#pragma once

#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

namespace boxcast {

VkDescriptorSetLayout createSetLayout(VkDevice device,
                                      std::span<const VkDescriptorSetLayoutBinding> bindings);
// `push`: one push-constant range, or null for none.
VkPipelineLayout createPipelineLayout(VkDevice device, std::span<const VkDescriptorSetLayout> sets,
                                      const VkPushConstantRange* push);
VkDescriptorPool createDescriptorPool(VkDevice device, uint32_t max_sets,
                                      std::span<const VkDescriptorPoolSize> sizes);
VkDescriptorSet allocateDescriptorSet(VkDevice device, VkDescriptorPool pool,
                                      VkDescriptorSetLayout layout);

// What a pass that binds only its own resources holds (runtime/nearest_hit.h,
// runtime/instanced_meshes.h): one set layout, the pipeline layout over it with one push-constant
// range, a pool that holds just the one set, and that set.
struct PassBindings {
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;  // freed with the pool
};

// The pool is sized from `bindings`; the set is left for writeDescriptorSet.
PassBindings createPassBindings(VkDevice device,
                                std::span<const VkDescriptorSetLayoutBinding> bindings,
                                const VkPushConstantRange& push);
void destroyPassBindings(VkDevice device, PassBindings& bindings);

// One descriptor of a set: a buffer (uniform or storage types) or an image (the other types).
struct DescriptorWrite {
  uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  VkDescriptorBufferInfo buffer{};
  VkDescriptorImageInfo image{};
};

inline DescriptorWrite bufferDescriptor(uint32_t binding, VkDescriptorType type, VkBuffer buffer,
                                        VkDeviceSize range = VK_WHOLE_SIZE) {
  return {binding, type, {buffer, 0, range}, {}};
}
inline DescriptorWrite imageDescriptor(uint32_t binding, VkDescriptorType type, VkSampler sampler,
                                       VkImageView view, VkImageLayout layout) {
  return {binding, type, {}, {sampler, view, layout}};
}

void writeDescriptorSet(VkDevice device, VkDescriptorSet set,
                        std::span<const DescriptorWrite> writes);

}  // namespace boxcast
