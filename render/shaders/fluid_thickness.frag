#version 450 core
// Screen-space fluid, pass 2 (Green 2010): thickness by additive splats. Each particle adds a paraboloid
// footprint 2V/(pi R^2) (1 - q^2) whose integral over the disc is the particle's volume V, so the sum is
// the fluid's thickness along the view ray in metres (what Beer-Lambert needs). Depth-tested against the
// scene, so tea behind porcelain does not count.
in vec2 vCorner;
in vec3 vCentreView;
layout(location = 2) uniform float uRadius;
layout(location = 4) uniform float uVolume;
layout(location = 0) out float outThickness;
void main() {
  float q2 = dot(vCorner, vCorner);
  if (q2 > 1.0) discard;
  outThickness = 2.0 * uVolume / (3.14159265 * uRadius * uRadius) * (1.0 - q2);
}
