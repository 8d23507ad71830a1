// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace mpar::render::shaders {

inline constexpr const char* kSceneVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec2 a_uv;
uniform mat4 u_clip_from_world;
uniform mat4 u_camera_from_world;
uniform mat4 u_projector_clip_from_world;
out vec2 v_uv;
out float v_z;
out vec4 v_projector_clip;
void main() {
  vec4 p = vec4(a_position, 1.0);
  gl_Position = u_clip_from_world * p;
  v_z = (u_camera_from_world * p).z;
  v_uv = a_uv;
  v_projector_clip = u_projector_clip_from_world * p;
}
)";

// Compiled in variants (MPAR_TEXTURED, MPAR_PROJECTOR defined 0/1 after the version line):
// llvmpipe pays for texture fetches in branches that are never taken, so variants replace branches.
inline constexpr const char* kColourFragment = R"(
in vec2 v_uv;
in float v_z;
in vec4 v_projector_clip;
uniform sampler2D u_albedo_texture;
uniform sampler2D u_projector_texture;
uniform sampler2DShadow u_shadow_map;
uniform vec3 u_albedo;
uniform float u_ambient;
uniform float u_brightness;
uniform float u_exposure;
uniform float u_shadow_bias;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out float o_z;
void main() {
#if MPAR_TEXTURED
  vec3 albedo = texture(u_albedo_texture, v_uv).rgb * u_albedo;
#else
  vec3 albedo = u_albedo;
#endif
  vec3 light = vec3(u_ambient);
#if MPAR_PROJECTOR
  if (v_projector_clip.w > 0.0) {
    vec3 ndc = v_projector_clip.xyz / v_projector_clip.w;
    if (all(greaterThanEqual(ndc.xy, vec2(-1.0))) && all(lessThanEqual(ndc.xy, vec2(1.0))) && ndc.z <= 1.0) {
      vec2 tc = 0.5 * ndc.xy + 0.5;
      float lit = texture(u_shadow_map, vec3(tc, 0.5 * ndc.z + 0.5 - u_shadow_bias));
      light += u_brightness * lit * texture(u_projector_texture, tc).rgb;
    }
  }
#endif
  o_colour = vec4(clamp(u_exposure * albedo * light, 0.0, 1.0), 1.0);
  o_z = v_z;
}
)";

inline constexpr const char* kDepthFragment = R"(#version 450 core
in vec2 v_uv;
in float v_z;
in vec4 v_projector_clip;
layout(location = 1) out float o_z;
void main() { o_z = v_z; }
)";

inline constexpr const char* kShadowVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_clip_from_world;
void main() { gl_Position = u_clip_from_world * vec4(a_position, 1.0); }
)";

inline constexpr const char* kShadowFragment = R"(#version 450 core
void main() {}
)";

}  // namespace mpar::render::shaders
