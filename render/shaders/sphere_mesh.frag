#version 450 core
in vec3 vNormalView;
in vec3 vPosView;
in float vValue;
layout(location = 3) uniform vec2 uRange;
layout(location = 0) out vec4 outColour;
vec3 ramp(float t) {
  const vec3 c0 = vec3(0.267, 0.005, 0.329), c1 = vec3(0.128, 0.567, 0.551), c2 = vec3(0.369, 0.789, 0.383),
             c3 = vec3(0.993, 0.906, 0.144);
  if (t < 0.33) return mix(c0, c1, t / 0.33);
  if (t < 0.66) return mix(c1, c2, (t - 0.33) / 0.33);
  return mix(c2, c3, (t - 0.66) / 0.34);
}
void main() {
  vec3 n = normalize(vNormalView);
  vec3 l = normalize(vec3(-0.4, 0.7, 0.6));
  vec3 v = normalize(-vPosView);
  vec3 h = normalize(l + v);
  float t = clamp((vValue - uRange.x) / max(uRange.y - uRange.x, 1e-9), 0.0, 1.0);
  vec3 base = ramp(t);
  vec3 c = base * (0.18 + 0.7 * max(dot(n, l), 0.0) + 0.35 * max(dot(n, v), 0.0)) +
           vec3(0.35 * pow(max(dot(n, h), 0.0), 48.0));
  outColour = vec4(c, 1.0);
}
