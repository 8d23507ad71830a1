// SPDX-License-Identifier: Apache-2.0
#include <mpar/renderer/gl_context.hpp>

#include <GL/osmesa.h>

#include <array>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

namespace mpar::render {
namespace {

class OsmesaContext final : public GlContext {
 public:
  explicit OsmesaContext(int llvmpipe_threads) {
    if (llvmpipe_threads > 0) {
      // llvmpipe reads LP_NUM_THREADS when the first screen is created, so set it before that.
      static std::once_flag once;
      std::call_once(once,
                     [llvmpipe_threads] { setenv("LP_NUM_THREADS", std::to_string(llvmpipe_threads).c_str(), 1); });
    }
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr) {
      throw std::runtime_error("renderer: OSMesaCreateContextAttribs failed to create a GL 4.5 core context");
    }
    const char* threads = std::getenv("LP_NUM_THREADS");
    threads_ = threads != nullptr ? threads : "default";
  }
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current() override {
    if (OSMesaGetCurrentContext() == context_) return;
    // All rendering goes to framebuffer objects; the context's own buffer is only a placeholder.
    if (OSMesaMakeCurrent(context_, placeholder_.data(), GL_UNSIGNED_BYTE, kPlaceholderSize, kPlaceholderSize) == 0) {
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
    }
  }
  void release() override {
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  }
  void* get_proc_address(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  std::string description() const override { return "OSMesa (LP_NUM_THREADS=" + threads_ + ")"; }

 private:
  static constexpr int kPlaceholderSize = 4;
  OSMesaContext context_ = nullptr;
  std::array<unsigned char, 4 * kPlaceholderSize * kPlaceholderSize> placeholder_{};
  std::string threads_;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context(int llvmpipe_threads) {
  return std::make_unique<OsmesaContext>(llvmpipe_threads);
}

}  // namespace mpar::render
