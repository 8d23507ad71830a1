// SPDX-License-Identifier: Apache-2.0
#include "gl_api.hpp"

#include <mpar/renderer/gl_context.hpp>

#include <stdexcept>
#include <string>

namespace mpar::render {

void GlApi::load(const GlContext& context) {
  std::string missing;
#define MPAR_GL_RESOLVE(name, upper)                                                 \
  name = reinterpret_cast<PFNGL##upper##PROC>(context.get_proc_address("gl" #name)); \
  if (name == nullptr) missing += " gl" #name;
  MPAR_GL_FUNCTIONS(MPAR_GL_RESOLVE)
#undef MPAR_GL_RESOLVE
  if (!missing.empty()) {
    throw std::runtime_error("renderer: GL entry points not found via " + context.description() + ":" + missing);
  }
}

}  // namespace mpar::render
