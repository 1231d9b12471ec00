#version 450 core
in vec2 vCorner;
in vec3 vCentreView;
in float vValue;
layout(location = 1) uniform mat4 uProj;
layout(location = 2) uniform float uRadius;
layout(location = 3) uniform vec2 uRange;
layout(location = 0) out vec4 outColour;
vec3 ramp(float t);
vec3 shade(vec3 base, vec3 n, vec3 viewPos);
void main() {
  float r2 = dot(vCorner, vCorner);
  if (r2 > 1.0) discard;
  vec3 n = vec3(vCorner, sqrt(1.0 - r2));
  vec3 p = vCentreView + n * uRadius;
  vec4 clip = uProj * vec4(p, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
  float t = clamp((vValue - uRange.x) / max(uRange.y - uRange.x, 1e-9), 0.0, 1.0);
  outColour = vec4(shade(ramp(t), n, p), 1.0);
}
// A viridis-like ramp: dark blue, teal, green, yellow.
vec3 ramp(float t) {
  const vec3 c0 = vec3(0.267, 0.005, 0.329), c1 = vec3(0.128, 0.567, 0.551), c2 = vec3(0.369, 0.789, 0.383),
             c3 = vec3(0.993, 0.906, 0.144);
  if (t < 0.33) return mix(c0, c1, t / 0.33);
  if (t < 0.66) return mix(c1, c2, (t - 0.33) / 0.33);
  return mix(c2, c3, (t - 0.66) / 0.34);
}
// Blinn-Phong with a key light from the upper left and a headlight fill, in view space.
vec3 shade(vec3 base, vec3 n, vec3 viewPos) {
  vec3 l = normalize(vec3(-0.4, 0.7, 0.6));
  vec3 v = normalize(-viewPos);
  vec3 h = normalize(l + v);
  float diff = max(dot(n, l), 0.0);
  float fill = 0.35 * max(dot(n, v), 0.0);
  float spec = pow(max(dot(n, h), 0.0), 48.0);
  return base * (0.18 + 0.7 * diff + fill) + vec3(0.35 * spec);
}
