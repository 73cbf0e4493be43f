// GLSL 4.50 core sources. Every shape is an instanced quad (a 4-vertex triangle strip
// over corners in [-1, 1]^2); disks and arrows are signed-distance shapes in the fragment
// shader with coverage from fwidth(d), so edges are antialiased without multisampling.
// Colours are written premultiplied (blend ONE, ONE_MINUS_SRC_ALPHA).
#pragma once

namespace granular::render::shaders {

// u_xform maps world coordinates to clip space: ndc = world * u_xform.xy + u_xform.zw.
// u_px is the size of one pixel in world units (padding of the quads).

inline constexpr const char* kDiskVertex = R"(#version 450 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec3 disk;   // centre x, y, radius
layout(location = 2) in vec4 fill;
uniform vec4 u_xform;
uniform float u_px;
out vec2 v_local;
out float v_radius;
out vec4 v_fill;
void main() {
  float half_side = disk.z + 1.5 * u_px;
  v_local = corner * half_side;
  v_radius = disk.z;
  v_fill = fill;
  gl_Position = vec4((disk.xy + v_local) * u_xform.xy + u_xform.zw, 0.0, 1.0);
}
)";

// A filled disk with a rim of width u_rim; the signed distance d to the circle gives the
// coverage of the disk (d < 0 inside) and of the rim (-u_rim < d < 0).
inline constexpr const char* kDiskFragment = R"(#version 450 core
in vec2 v_local;
in float v_radius;
in vec4 v_fill;
uniform vec4 u_outline;
uniform float u_rim;
out vec4 colour;
void main() {
  float d = length(v_local) - v_radius;
  float aa = max(fwidth(d), 1e-6);
  float disk = clamp(0.5 - d / aa, 0.0, 1.0);
  if (disk <= 0.0) discard;
  float rim = disk * clamp(0.5 + (d + u_rim) / aa, 0.0, 1.0);
  float body = v_fill.a * (disk - rim);
  colour = vec4(u_outline.rgb * rim + v_fill.rgb * body, rim + body);
}
)";

inline constexpr const char* kArrowVertex = R"(#version 450 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 arrow;  // tail x, y, vector x, y
layout(location = 2) in vec4 tint;
uniform vec4 u_xform;
uniform float u_px;
uniform vec3 u_shape;                // shaft half width, head half width, head length
out vec2 v_uv;                       // along, across the arrow (world units)
out float v_length;
out vec4 v_tint;
void main() {
  float len = length(arrow.zw);
  vec2 dir = len > 0.0 ? arrow.zw / len : vec2(1.0, 0.0);
  vec2 across = vec2(-dir.y, dir.x);
  float pad = 1.5 * u_px;
  float u = mix(-pad, len + pad, 0.5 * corner.x + 0.5);
  float v = corner.y * (u_shape.y + pad);
  v_uv = vec2(u, v);
  v_length = len;
  v_tint = tint;
  gl_Position = vec4((arrow.xy + dir * u + across * v) * u_xform.xy + u_xform.zw, 0.0, 1.0);
}
)";

// Shaft (a rectangle from the tail) united with the head (a triangle ending at the tip);
// the head shrinks with short arrows so that they keep the shape of an arrow.
inline constexpr const char* kArrowFragment = R"(#version 450 core
in vec2 v_uv;
in float v_length;
in vec4 v_tint;
uniform float u_px;
uniform vec3 u_shape;
out vec4 colour;
void main() {
  if (v_length < 0.5 * u_px) discard;
  float hl = min(u_shape.z, 0.45 * v_length);
  float hh = u_shape.y * hl / u_shape.z;
  float hw = min(u_shape.x, 0.5 * hh);
  float u = v_uv.x, v = abs(v_uv.y);
  float u0 = v_length - hl;
  float shaft = max(max(-u, u - u0), v - hw);
  float head = max(u0 - u, ((u - v_length) * hh + v * hl) / sqrt(hh * hh + hl * hl));
  float d = min(shaft, head);
  float aa = max(fwidth(d), 1e-6);
  float cover = clamp(0.5 - d / aa, 0.0, 1.0);
  if (cover <= 0.0) discard;
  colour = vec4(v_tint.rgb * cover, cover);
}
)";

inline constexpr const char* kRectVertex = R"(#version 450 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 rect;   // x, y, width, height (pixels, bottom-left origin)
layout(location = 2) in vec4 tint;
uniform vec4 u_xform;
out vec4 v_tint;
void main() {
  v_tint = tint;
  vec2 p = rect.xy + (0.5 * corner + 0.5) * rect.zw;
  gl_Position = vec4(p * u_xform.xy + u_xform.zw, 0.0, 1.0);
}
)";

inline constexpr const char* kRectFragment = R"(#version 450 core
in vec4 v_tint;
out vec4 colour;
void main() { colour = vec4(v_tint.rgb * v_tint.a, v_tint.a); }
)";

}  // namespace granular::render::shaders
