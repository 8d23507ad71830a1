// SPDX-License-Identifier: Apache-2.0
#pragma once

// Only typedefs and enums: no gl* prototypes are declared, so no call can bind to a libGL that
// happens to be loaded in the process. Every entry point comes from the context's resolver.
#include <GL/glcorearb.h>

namespace mpar::render {

class GlContext;

// One X(Name, NAME) per GL entry point, laid out by hand (clang-format cannot keep it stable).
// clang-format off
#define MPAR_GL_FUNCTIONS(X)                                                                    \
  X(ActiveTexture, ACTIVETEXTURE) X(AttachShader, ATTACHSHADER) X(BindBuffer, BINDBUFFER)         \
  X(BindFramebuffer, BINDFRAMEBUFFER) X(BindRenderbuffer, BINDRENDERBUFFER)                       \
  X(BindTexture, BINDTEXTURE) X(BindVertexArray, BINDVERTEXARRAY) X(BufferData, BUFFERDATA)      \
  X(CheckFramebufferStatus, CHECKFRAMEBUFFERSTATUS) X(Clear, CLEAR)                               \
  X(ClearBufferfv, CLEARBUFFERFV) X(ClearDepth, CLEARDEPTH) X(CompileShader, COMPILESHADER)      \
  X(CreateProgram, CREATEPROGRAM) X(CreateShader, CREATESHADER) X(DeleteBuffers, DELETEBUFFERS)  \
  X(DeleteFramebuffers, DELETEFRAMEBUFFERS) X(DeleteProgram, DELETEPROGRAM)                       \
  X(DeleteRenderbuffers, DELETERENDERBUFFERS) X(DeleteShader, DELETESHADER)                       \
  X(DeleteTextures, DELETETEXTURES) X(DeleteVertexArrays, DELETEVERTEXARRAYS)                     \
  X(DepthFunc, DEPTHFUNC) X(Disable, DISABLE) X(DrawBuffers, DRAWBUFFERS)                         \
  X(DrawElements, DRAWELEMENTS) X(Enable, ENABLE) X(EnableVertexAttribArray, ENABLEVERTEXATTRIBARRAY) \
  X(Finish, FINISH) X(FramebufferRenderbuffer, FRAMEBUFFERRENDERBUFFER)                           \
  X(FramebufferTexture2D, FRAMEBUFFERTEXTURE2D) X(GenBuffers, GENBUFFERS)                         \
  X(GenFramebuffers, GENFRAMEBUFFERS) X(GenRenderbuffers, GENRENDERBUFFERS)                       \
  X(GenTextures, GENTEXTURES) X(GenVertexArrays, GENVERTEXARRAYS) X(GenerateMipmap, GENERATEMIPMAP) \
  X(GetError, GETERROR) X(GetFloatv, GETFLOATV) X(GetProgramInfoLog, GETPROGRAMINFOLOG)           \
  X(GetProgramiv, GETPROGRAMIV) X(GetShaderInfoLog, GETSHADERINFOLOG) X(GetShaderiv, GETSHADERIV) \
  X(GetString, GETSTRING) X(GetUniformLocation, GETUNIFORMLOCATION) X(LinkProgram, LINKPROGRAM)  \
  X(PixelStorei, PIXELSTOREI) X(PolygonOffset, POLYGONOFFSET) X(ReadBuffer, READBUFFER)           \
  X(ReadPixels, READPIXELS) X(RenderbufferStorage, RENDERBUFFERSTORAGE) X(ShaderSource, SHADERSOURCE) \
  X(TexImage2D, TEXIMAGE2D) X(TexParameterf, TEXPARAMETERF) X(TexParameteri, TEXPARAMETERI)       \
  X(TexSubImage2D, TEXSUBIMAGE2D) X(Uniform1f, UNIFORM1F) X(Uniform1i, UNIFORM1I)                 \
  X(Uniform3f, UNIFORM3F) X(UniformMatrix4fv, UNIFORMMATRIX4FV) X(UseProgram, USEPROGRAM)         \
  X(VertexAttribPointer, VERTEXATTRIBPOINTER) X(Viewport, VIEWPORT)
// clang-format on

/// The GL entry points the renderer uses, resolved once per context.
struct GlApi {
#define MPAR_GL_MEMBER(name, upper) PFNGL##upper##PROC name = nullptr;
  MPAR_GL_FUNCTIONS(MPAR_GL_MEMBER)
#undef MPAR_GL_MEMBER

  /// Resolves every entry point; throws std::runtime_error listing the ones that are missing.
  void load(const GlContext& context);
};

}  // namespace mpar::render
