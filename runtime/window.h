// A GLFW window that shows a Renderer's offscreen target: each frame is rendered as headless and
// blitted (scaled) to the swapchain image, so the window shows exactly what tests read back.
// Only this file touches GLFW: the headless path never calls glfwInit (it fails without a display).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "runtime/renderer.h"
#include "runtime/vk_context.h"
#include "runtime/vk_resources.h"

struct GLFWwindow;

namespace boxcast {

class Window {
 public:
  // What the VulkanContext needs to present to a window (initialises GLFW; throws without a
  // display). Make the context with these, then the Window, so the Window goes first.
  static ContextOptions contextOptions();
  Window(VulkanContext& ctx, uint32_t width, uint32_t height, const std::string& title,
         bool vsync = true);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  bool open() const;
  bool vsync() const { return vsync_; }
  void pollEvents();
  void setTitle(const std::string& title);
  // Orbit and fly camera: drag with the left button to orbit the target, scroll to zoom, W/A/S/D
  // and Q/E to fly (eye and target together), `seconds` since the last frame.
  void moveCamera(Camera& camera, double seconds);
  // One-shot keys since the last call: V toggles vsync, P asks for a screenshot, Esc closes.
  bool screenshotRequested();
  // Presents an image made on the CPU (the viewer's difference overlay), copied to the swapchain
  // image from its top-left corner; `renderer` gives the frame its command buffer and follows the
  // window's size, so an image made at renderer's size fills the window. `capture` as for present.
  void presentImage(Renderer& renderer, const ColorImage& image, bool capture = false);
  // A key pressed since the last call (edge, not level): '1'..'9', 'A'..'Z'.
  bool keyTapped(char key);
  // Renders `frame` at the window's size (the renderer follows resizes) and presents it. With
  // `capture`, the swapchain image as presented is copied back too (presentedImage()).
  void present(Renderer& renderer, const FrameInput& frame, bool capture = false);
  // The last captured frame exactly as the swapchain image held it when presented (RGBA, row 0 at
  // the top); empty until a frame is captured, and while minimised (nothing is presented).
  const ColorImage& presentedImage() const { return presented_; }

  // For tests and scripted runs: the window's size in screen coordinates, and hiding (what a
  // minimised window is to X11: unmapped) and showing it again.
  void setSize(uint32_t width, uint32_t height);
  void hide();
  void show();
  // The swapchain now: its extent (0 x 0 while there is none) and its images, each with its own
  // "rendered" semaphore.
  VkExtent2D swapchainExtent() const { return swapchain_ ? extent_ : VkExtent2D{0, 0}; }
  size_t swapchainImageCount() const { return images_.size(); }
  size_t renderedSemaphoreCount() const { return rendered_.size(); }

 private:
  void createSwapchain();
  void destroySwapchain();

  GLFWwindow* window_ = nullptr;
  VulkanContext* ctx_ = nullptr;
  bool vsync_ = true;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkExtent2D extent_{};
  std::vector<VkImage> images_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  const ColorImage* shown_ = nullptr;  // presentImage's image, copied in place of the blit
  GpuBuffer staging_;                  // its texels in the swapchain's channel order
  std::vector<char> keys_down_;
  bool readable_ = false;  // the swapchain images can be copied from (capture)
  // One acquire semaphore serves every frame: render() waits for its frame before returning, so
  // its wait is done before the next acquire. Presentation may still wait on a frame's "rendered"
  // semaphore after that, so each swapchain image has its own, reused only when that image is
  // acquired again.
  VkSemaphore acquired_ = VK_NULL_HANDLE;
  std::vector<VkSemaphore> rendered_;
  GpuBuffer capture_;
  ColorImage presented_;
  double last_x_ = 0, last_y_ = 0;
  bool dragging_ = false;
  double scroll_ = 0;
  bool v_down_ = false, p_down_ = false;
};

struct ViewerOptions {
  int frames = 0;          // 0: until the window is closed
  std::string screenshot;  // written from the last frame when set
};

// Runs the window loop: `update` (optional) advances the scene each frame (seconds since start).
// Returns the process exit status.
int runViewerLoop(Window& window, Renderer& renderer, FrameInput& frame, const ViewerOptions& options,
                  const std::function<void(double, FrameInput&)>& update = {});

}  // namespace boxcast
