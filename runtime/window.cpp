#include "runtime/window.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "runtime/image_files.h"
#include "runtime/vk_check.h"

namespace boxcast {
namespace {

void onScroll(GLFWwindow* w, double, double dy) {
  static_cast<double*>(glfwGetWindowUserPointer(w))[0] += dy;
}

}  // namespace

ContextOptions Window::contextOptions() {
  if (!glfwInit()) throw VulkanError("cannot open a window: glfwInit failed (no display?)");
  if (!glfwVulkanSupported()) throw VulkanError("cannot open a window: GLFW finds no Vulkan loader");
  ContextOptions options;
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  options.instance_extensions.assign(names, names + count);
  options.swapchain = true;
  return options;
}

Window::Window(VulkanContext& ctx, uint32_t width, uint32_t height, const std::string& title,
               bool vsync)
    : ctx_(&ctx), vsync_(vsync) {
  if (!glfwInit()) throw VulkanError("cannot open a window: glfwInit failed (no display?)");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
  if (!window_) throw VulkanError("cannot open a window: glfwCreateWindow failed");
  glfwSetWindowUserPointer(window_, &scroll_);
  glfwSetScrollCallback(window_, onScroll);
  VK_CHECK(glfwCreateWindowSurface(ctx.instance(), window_, nullptr, &surface_));
  VkBool32 supported = VK_FALSE;
  VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice(), ctx.queueFamily(), surface_,
                                                &supported));
  if (!supported) throw VulkanError("the graphics queue cannot present to this window");
  VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VK_CHECK(vkCreateSemaphore(ctx.device(), &info, nullptr, &acquired_));
  createSwapchain();
}

Window::~Window() {
  vkDeviceWaitIdle(ctx_->device());
  destroySwapchain();
  destroyBuffer(*ctx_, staging_);
  destroyBuffer(*ctx_, capture_);
  vkDestroySemaphore(ctx_->device(), acquired_, nullptr);
  if (surface_) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::createSwapchain() {
  VkPhysicalDevice gpu = ctx_->physicalDevice();
  VkSurfaceCapabilitiesKHR caps;
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(gpu, surface_, &caps));
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window_, &fb_w, &fb_h);
  extent_ = caps.currentExtent.width != UINT32_MAX
                ? caps.currentExtent
                : VkExtent2D{std::clamp(uint32_t(fb_w), caps.minImageExtent.width, caps.maxImageExtent.width),
                             std::clamp(uint32_t(fb_h), caps.minImageExtent.height, caps.maxImageExtent.height)};
  if (extent_.width == 0 || extent_.height == 0) return;  // minimised

  uint32_t count = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(gpu, surface_, &count, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(count);
  vkGetPhysicalDeviceSurfaceFormatsKHR(gpu, surface_, &count, formats.data());
  VkSurfaceFormatKHR format = formats[0];
  for (const auto& f : formats)  // UNORM like the offscreen target: the blit copies values as they are
    if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) format = f;

  vkGetPhysicalDeviceSurfacePresentModesKHR(gpu, surface_, &count, nullptr);
  std::vector<VkPresentModeKHR> modes(count);
  vkGetPhysicalDeviceSurfacePresentModesKHR(gpu, surface_, &count, modes.data());
  VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;  // always there: vsync
  if (!vsync_)
    for (VkPresentModeKHR m : modes)
      if (m == VK_PRESENT_MODE_IMMEDIATE_KHR || m == VK_PRESENT_MODE_MAILBOX_KHR) mode = m;

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface_;
  info.minImageCount = std::max(caps.minImageCount, 2u);
  if (caps.maxImageCount) info.minImageCount = std::min(info.minImageCount, caps.maxImageCount);
  info.imageFormat = format.format;
  format_ = format.format;
  info.imageColorSpace = format.colorSpace;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  readable_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
  format_ = format.format;
  info.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | (readable_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  info.presentMode = mode;
  info.clipped = VK_TRUE;
  VK_CHECK(vkCreateSwapchainKHR(ctx_->device(), &info, nullptr, &swapchain_));
  VK_CHECK(vkGetSwapchainImagesKHR(ctx_->device(), swapchain_, &count, nullptr));
  images_.resize(count);
  VK_CHECK(vkGetSwapchainImagesKHR(ctx_->device(), swapchain_, &count, images_.data()));
  VkSemaphoreCreateInfo semaphore{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  rendered_.resize(count);
  for (VkSemaphore& s : rendered_) VK_CHECK(vkCreateSemaphore(ctx_->device(), &semaphore, nullptr, &s));
}

void Window::destroySwapchain() {
  if (swapchain_) vkDestroySwapchainKHR(ctx_->device(), swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
  images_.clear();
  for (VkSemaphore s : rendered_) vkDestroySemaphore(ctx_->device(), s, nullptr);
  rendered_.clear();
}

bool Window::open() const { return !glfwWindowShouldClose(window_); }
void Window::pollEvents() { glfwPollEvents(); }
void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void Window::moveCamera(Camera& camera, double seconds) {
  double x, y;
  glfwGetCursorPos(window_, &x, &y);
  const bool down = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool orbiting = down && dragging_ && (x != last_x_ || y != last_y_);
  // Leave the camera exactly as it is when nothing moved it, unless its eye sits on the target.
  if (orbiting || scroll_ != 0.0 || !(glm::length(camera.eye - camera.target) >= minimumOrbitDistance(camera.target)))
    orbitCamera(camera, orbiting ? -float(x - last_x_) * 0.005f : 0.0f, orbiting ? float(y - last_y_) * 0.005f : 0.0f,
                scroll_);
  scroll_ = 0;
  dragging_ = down;
  last_x_ = x;
  last_y_ = y;
  const float distance = glm::length(camera.eye - camera.target);
  // Fly: a quarter of the distance to the target per second, so speed suits any scene scale.
  const glm::vec3 forward = glm::normalize(camera.target - camera.eye);
  const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up()));
  glm::vec3 move(0.0f);
  auto key = [&](int k) { return glfwGetKey(window_, k) == GLFW_PRESS ? 1.0f : 0.0f; };
  move += forward * (key(GLFW_KEY_W) - key(GLFW_KEY_S));
  move += right * (key(GLFW_KEY_D) - key(GLFW_KEY_A));
  move += camera.up() * (key(GLFW_KEY_E) - key(GLFW_KEY_Q));
  if (glm::length(move) > 0.0f) {
    const glm::vec3 step = move * float(0.25 * distance * seconds);
    camera.eye += step;
    camera.target += step;
  }
  if (glfwGetKey(window_, GLFW_KEY_ESCAPE) == GLFW_PRESS) glfwSetWindowShouldClose(window_, GLFW_TRUE);
  const bool v = glfwGetKey(window_, GLFW_KEY_V) == GLFW_PRESS;
  if (v && !v_down_) {  // vsync on/off: a new swapchain with the other present mode
    vsync_ = !vsync_;
    vkDeviceWaitIdle(ctx_->device());
    destroySwapchain();
  }
  v_down_ = v;
}

bool Window::keyTapped(char key) {
  const bool down = glfwGetKey(window_, key) == GLFW_PRESS;  // GLFW_KEY_0.. and GLFW_KEY_A.. are ASCII
  const bool was = std::find(keys_down_.begin(), keys_down_.end(), key) != keys_down_.end();
  if (down && !was) keys_down_.push_back(key);
  if (!down && was) std::erase(keys_down_, key);
  return down && !was;
}

void Window::presentImage(Renderer& renderer, const ColorImage& image, bool capture) {
  const VkDeviceSize bytes = VkDeviceSize(image.width) * image.height * 4;
  if (staging_.size < bytes) {
    vkDeviceWaitIdle(ctx_->device());
    destroyBuffer(*ctx_, staging_);
    staging_ = createBuffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  }
  shown_ = &image;
  present(renderer, FrameInput{}, capture);  // an empty frame: only its command buffer is wanted
  shown_ = nullptr;
}

bool Window::screenshotRequested() {
  const bool p = glfwGetKey(window_, GLFW_KEY_P) == GLFW_PRESS;
  const bool requested = p && !p_down_;
  p_down_ = p;
  return requested;
}

void Window::setSize(uint32_t width, uint32_t height) { glfwSetWindowSize(window_, int(width), int(height)); }
void Window::hide() { glfwHideWindow(window_); }
void Window::show() { glfwShowWindow(window_); }

void Window::present(Renderer& renderer, const FrameInput& frame, bool capture) {
  if (capture) presented_ = ColorImage{};  // stays empty unless this frame reaches the swapchain
  int fb_width = 0, fb_height = 0;
  glfwGetFramebufferSize(window_, &fb_width, &fb_height);
  if (fb_width > 0 && fb_height > 0) renderer.resize(uint32_t(fb_width), uint32_t(fb_height));
  if (!swapchain_) {  // minimised, resized, or vsync toggled
    destroySwapchain();
    createSwapchain();
    if (!swapchain_) {
      renderer.render(frame);
      return;
    }
  }
  uint32_t index = 0;
  VkResult acquired =
      vkAcquireNextImageKHR(ctx_->device(), swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    vkDeviceWaitIdle(ctx_->device());
    destroySwapchain();
    renderer.render(frame);
    return;
  }
  if (acquired != VK_SUBOPTIMAL_KHR) VK_CHECK(acquired);

  GpuImage target;  // the swapchain image, for the barrier helper
  target.image = images_[index];
  target.aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  const VkExtent2D extent = extent_;
  if (shown_) {  // presentImage: the texels in the swapchain's channel order (a copy converts nothing)
    const bool bgra = format_ == VK_FORMAT_B8G8R8A8_UNORM || format_ == VK_FORMAT_B8G8R8A8_SRGB;
    auto* out = static_cast<uint8_t*>(staging_.mapped);
    for (size_t p = 0; p < size_t(shown_->width) * shown_->height; ++p)
      for (int c = 0; c < 4; ++c) out[4 * p + size_t(c)] = shown_->rgba[4 * p + size_t(bgra && c < 3 ? 2 - c : c)];
  }
  const ColorImage* shown = shown_;
  const VkBuffer staging = staging_.buffer;
  capture = capture && readable_;
  const VkDeviceSize capture_bytes = VkDeviceSize(extent.width) * extent.height * 4;
  if (capture && capture_.size < capture_bytes) {
    destroyBuffer(*ctx_, capture_);
    capture_ = createBuffer(*ctx_, capture_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  }
  renderer.render(
      frame,
      [&](VkCommandBuffer cmd, const GpuImage& color) {
        imageBarrier(cmd, target, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_NONE,
                     VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        if (shown) {
          VkBufferImageCopy copy{};
          copy.bufferRowLength = shown->width;
          copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          copy.imageExtent = {std::min(shown->width, extent.width), std::min(shown->height, extent.height), 1};
          vkCmdCopyBufferToImage(cmd, staging, target.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
        } else {
          VkImageBlit blit{};
          blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          blit.srcOffsets[1] = {int32_t(color.width), int32_t(color.height), 1};
          blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          blit.dstOffsets[1] = {int32_t(extent.width), int32_t(extent.height), 1};
          vkCmdBlitImage(cmd, color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target.image,
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
        }
        VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
        if (capture) {  // the image as it will be presented, into the host-visible buffer
          imageBarrier(cmd, target, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                       VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                       VK_ACCESS_2_TRANSFER_READ_BIT);
          layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
          VkBufferImageCopy copy{};
          copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          copy.imageExtent = {extent.width, extent.height, 1};
          vkCmdCopyImageToBuffer(cmd, target.image, layout, capture_.buffer, 1, &copy);
          memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
        }
        imageBarrier(cmd, target, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_NONE,
                     VK_ACCESS_2_NONE);
      },
      std::span<const VkSemaphore>(&acquired_, 1), std::span<const VkSemaphore>(&rendered_[index], 1));
  if (capture) {  // render() has waited for the frame, copy included
    presented_.width = extent.width;
    presented_.height = extent.height;
    presented_.rgba.resize(size_t(capture_bytes));
    const uint8_t* texels = static_cast<const uint8_t*>(capture_.mapped);
    const bool bgra = format_ == VK_FORMAT_B8G8R8A8_UNORM || format_ == VK_FORMAT_B8G8R8A8_SRGB;
    for (size_t p = 0; p < size_t(capture_bytes); p += 4) {
      presented_.rgba[p + 0] = texels[p + (bgra ? 2 : 0)];
      presented_.rgba[p + 1] = texels[p + 1];
      presented_.rgba[p + 2] = texels[p + (bgra ? 0 : 2)];
      presented_.rgba[p + 3] = texels[p + 3];
    }
  }

  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &rendered_[index];
  present.swapchainCount = 1;
  present.pSwapchains = &swapchain_;
  present.pImageIndices = &index;
  VkResult presented = vkQueuePresentKHR(ctx_->queue(), &present);
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window_, &fb_w, &fb_h);
  const bool resized = uint32_t(fb_w) != extent_.width || uint32_t(fb_h) != extent_.height;
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR || resized) {
    vkDeviceWaitIdle(ctx_->device());
    destroySwapchain();
  } else {
    VK_CHECK(presented);
  }
}

namespace {

// The presented image; where none could be read back (minimised: nothing is presented; or a
// surface whose images cannot be copied from), the frame the window would show, and it says so.
void writeScreenshot(const Window& window, Renderer& renderer, const std::string& path) {
  if (!window.presentedImage().rgba.empty()) {
    writeColorImage(path, window.presentedImage());
  } else {
    writeColorImage(path, renderer.readColor());
    std::printf("screenshot %s: no presented image to read back (minimised?), so the frame the window would show\n",
                path.c_str());
  }
}

}  // namespace

int runViewerLoop(Window& window, Renderer& renderer, FrameInput& frame, const ViewerOptions& options,
                  const std::function<void(double, FrameInput&)>& update) {
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  int frames = 0;
  int screenshots = 0;
  while (window.open() && (options.frames == 0 || frames < options.frames)) {
    window.pollEvents();
    const auto now = std::chrono::steady_clock::now();
    window.moveCamera(frame.camera, std::chrono::duration<double>(now - last).count());
    if (update) update(std::chrono::duration<double>(now - start).count(), frame);
    // Screenshots are the swapchain image as presented: the frame a P press or the last frame of
    // --screenshot asks for is copied back as it is presented (until closed: every frame).
    const bool key_shot = window.screenshotRequested();
    const bool last_shot = !options.screenshot.empty() && (options.frames == 0 || frames + 1 == options.frames);
    window.present(renderer, frame, key_shot || last_shot);
    if (key_shot) {
      const std::string name = "boxcast_screenshot_" + std::to_string(screenshots++) + ".png";
      writeScreenshot(window, renderer, name);
      std::printf("screenshot: %s\n", name.c_str());
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - last).count();
    last = std::chrono::steady_clock::now();
    char title[200];
    std::snprintf(title, sizeof(title), "boxcast  %.1f ms/frame (GPU %.1f ms)  vsync %s  [drag: orbit, WASD/QE: fly, V: vsync, P: screenshot]",
                  ms, renderer.lastPassTimes().total_ms, window.vsync() ? "on" : "off");
    window.setTitle(title);
    ++frames;
  }
  if (!options.screenshot.empty()) writeScreenshot(window, renderer, options.screenshot);
  return 0;
}

}  // namespace boxcast
