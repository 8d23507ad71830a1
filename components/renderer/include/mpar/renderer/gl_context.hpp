// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>

namespace mpar::render {

/// An offscreen OpenGL 4.5 core context. The renderer only needs "make current" and a way to
/// resolve entry points, so an EGL surfaceless backend can replace OSMesa behind this interface.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Binds the context to the calling thread (cheap if it already is).
  virtual void make_current() = 0;
  /// Unbinds it from the calling thread, so that another thread may bind it next (a GL context is
  /// current in one thread at a time; an executor runs a node's callbacks on any of its threads).
  virtual void release() {}
  /// Resolves a GL entry point through the backend (never through a process-wide libGL).
  virtual void* get_proc_address(const char* name) const = 0;
  /// Human-readable backend name, e.g. "OSMesa (llvmpipe, 2 threads)".
  virtual std::string description() const = 0;
};

/// Creates an OSMesa GL 4.5 core context. `llvmpipe_threads` > 0 sets LP_NUM_THREADS before the
/// first context of the process is created (llvmpipe reads it once); 0 leaves the environment.
/// Throws std::runtime_error if OSMesa cannot create a 4.5 core context.
std::unique_ptr<GlContext> create_osmesa_context(int llvmpipe_threads);

}  // namespace mpar::render
