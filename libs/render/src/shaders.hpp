#pragma once
// GLSL 3.30 core shaders of the renderer, compiled in variants: KIND selects
// what is drawn (plain colour, procedural floor, marker texture, background) and
// FOG / LIGHTING / MONO switch on only what a frame needs, because on
// llvmpipe the fragment shader is most of a frame's cost. Shading (Lambert)
// is folded into the vertex colours on the CPU.

#include <string>

namespace visform::render::detail {

enum ShaderKind { kKindPlain = 0, kKindFloor = 1, kKindMarker = 2, kKindBackground = 3 };

struct ShaderVariant {
  int kind = kKindPlain;
  bool fog = false;
  bool lighting = false;
  bool mono = false;
  int key() const { return kind | (fog ? 4 : 0) | (lighting ? 8 : 0) | (mono ? 16 : 0); }
};

inline constexpr const char* kVertexShader = R"(
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aUv;   // u, v, texture array layer
layout(location = 2) in vec3 aColour;
uniform mat4 uViewProj;   // clip from (world - camera origin)
out vec3 vUv;
out vec3 vColour;
#ifdef FOG
out float vDistance;
#endif
void main() {
  vUv = aUv;
  vColour = aColour;
#if KIND == 3
  gl_Position = vec4(aPos.xy, 1.0, 1.0);   // aPos already in NDC
#ifdef FOG
  vDistance = 1.0e30;
#endif
#else
  gl_Position = uViewProj * vec4(aPos, 1.0);
#ifdef FOG
  vDistance = length(aPos);  // positions are relative to the camera
#endif
#endif
}
)";

// Effects (effects.hpp): fog I = f·I + (1 − f)·fog_grey, f = exp(−density·distance);
// lighting I = gain·I + offset + gradient·(pixel − centre).
inline constexpr const char* kFragmentShader = R"(
in vec3 vUv;
in vec3 vColour;
#ifdef FOG
in float vDistance;
uniform float uFogDensity;
uniform float uFogGrey;
#endif
#ifdef LIGHTING
uniform float uGain;
uniform float uOffset;       // [0,1] units
uniform vec2 uGradient;      // [0,1] units per pixel
uniform vec2 uCentre;        // image centre in pixel coordinates
#endif
#if KIND == 1
// Procedural floor, vUv in tiles: the project's own rather than a texture
// lookup, because a mipmapped lookup per floor pixel cost ~1 ms of a 640x480
// frame on llvmpipe (one robot in view: 1.55 ms of CPU with the texture,
// ~1.0 ms with this, 0.56 ms with an untextured floor).
// Tiles of brightness 0.72..0.95 with dark joints (the first uJoint of each
// tile along x and y), box-filtered over the pixel's footprint so that
// distant joints and tiles average to grey instead of aliasing.
uniform float uJoint;
float tileBrightness(vec2 cell) {
  uvec2 q = uvec2(ivec2(cell) + ivec2(32768));  // |cell| < 32768 tiles
  uint h = (q.x * 0x8da6b343u) ^ (q.y * 0xd8163841u);
  h = (h ^ (h >> 13u)) * 0x27d4eb2du;
  h ^= h >> 15u;
  return 0.72 + 0.23 * float(h & 0xffffu) / 65535.0;
}
// Length of joint in [0, x] along one axis (tile units).
vec2 jointLength(vec2 x) { return floor(x) * uJoint + min(fract(x), vec2(uJoint)); }
#endif
#if KIND == 2
uniform sampler2DArray uTex;
uniform float uInkBlack;     // reflectance of black ink relative to the panel white
#endif
out vec4 fragColour;
void main() {
  vec3 c = vColour;
#if KIND == 1
  vec2 w = max(fwidth(vUv.xy), vec2(1.0e-4));
  vec2 joint = (jointLength(vUv.xy + 0.5 * w) - jointLength(vUv.xy - 0.5 * w)) / w;
  float onJoint = 1.0 - (1.0 - joint.x) * (1.0 - joint.y);
  // A footprint wider than a tile sees many: their mean brightness.
  float tile = mix(tileBrightness(floor(vUv.xy)), 0.835, clamp(max(w.x, w.y) - 0.5, 0.0, 1.0));
  c *= mix(tile, 0.45, onJoint);
#elif KIND == 2
  c *= mix(uInkBlack, 1.0, texture(uTex, vUv).r);
#endif
#ifdef FOG
  c = mix(vec3(uFogGrey), c, exp(-uFogDensity * vDistance));
#endif
#ifdef LIGHTING
  c = uGain * c + vec3(uOffset + dot(uGradient, gl_FragCoord.xy - vec2(0.5) - uCentre));
#endif
#ifdef MONO
  fragColour = vec4(c.ggg, 1.0);
#else
  fragColour = vec4(c, 1.0);
#endif
}
)";

inline std::string shaderSource(const char* body, const ShaderVariant& v) {
  std::string s = "#version 330 core\n#define KIND " + std::to_string(v.kind) + "\n";
  if (v.fog) s += "#define FOG 1\n";
  if (v.lighting) s += "#define LIGHTING 1\n";
  if (v.mono) s += "#define MONO 1\n";
  return s + body;
}

}  // namespace visform::render::detail
