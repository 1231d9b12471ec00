#version 450 core
// Ray-cast sphere impostors: one camera-facing quad per particle, expanded from gl_VertexID.
layout(location = 0) in vec4 inInstance;   // xyz = centre (world), w = colour value
layout(location = 0) uniform mat4 uView;
layout(location = 1) uniform mat4 uProj;
layout(location = 2) uniform float uRadius;
out vec2 vCorner;
out vec3 vCentreView;
out float vValue;
void main() {
  const vec2 corners[4] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(-1, 1), vec2(1, 1));
  vCorner = corners[gl_VertexID];
  vCentreView = (uView * vec4(inInstance.xyz, 1.0)).xyz;
  vValue = inInstance.w;
  // The quad sits in front of the sphere (towards the camera) so its depth never clips the sphere.
  vec3 p = vCentreView + vec3(vCorner * uRadius, uRadius);
  gl_Position = uProj * vec4(p, 1.0);
}
