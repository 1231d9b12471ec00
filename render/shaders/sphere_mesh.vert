#version 450 core
// Instanced icospheres: the unit icosphere scaled by the radius and moved to each particle.
layout(location = 0) in vec3 inPos;        // unit sphere vertex (= its normal)
layout(location = 1) in vec4 inInstance;   // xyz = centre, w = colour value
layout(location = 0) uniform mat4 uView;
layout(location = 1) uniform mat4 uProj;
layout(location = 2) uniform float uRadius;
out vec3 vNormalView;
out vec3 vPosView;
out float vValue;
void main() {
  vec4 pv = uView * vec4(inInstance.xyz + inPos * uRadius, 1.0);
  vPosView = pv.xyz;
  vNormalView = mat3(uView) * inPos;
  vValue = inInstance.w;
  gl_Position = uProj * pv;
}
