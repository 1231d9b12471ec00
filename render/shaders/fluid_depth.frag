#version 450 core
// Screen-space fluid, pass 1 (van der Laan et al. 2009, sec. 3.1): each particle as a ray-cast sphere,
// writing the nearest fluid surface's eye-space distance (metres, 0 = no fluid) and its hardware depth.
in vec2 vCorner;
in vec3 vCentreView;
layout(location = 1) uniform mat4 uProj;
layout(location = 2) uniform float uRadius;
layout(location = 0) out float outEyeDepth;
void main() {
  float r2 = dot(vCorner, vCorner);
  if (r2 > 1.0) discard;
  vec3 p = vCentreView + vec3(vCorner, sqrt(1.0 - r2)) * uRadius;
  vec4 clip = uProj * vec4(p, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
  outEyeDepth = -p.z;
}
