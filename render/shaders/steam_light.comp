#version 450 core
// The sun's light that reaches each cell of the mist through the mist between it and the sun
// (Beer-Lambert), marched one cell at a time towards the sun: the steam's self-shadowing, read by the
// ray march (steam_march.frag). The porcelain's shadow is the shadow map's, applied there.
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0) uniform sampler3D uMist;               // mist [kg/m^3] per cell
layout(r16f, binding = 0) writeonly uniform image3D uLight;  // transmittance towards the sun
layout(location = 0) uniform ivec3 uSize;                  // cells per axis
layout(location = 1) uniform vec3 uSunDir;                 // towards the sun, unit
layout(location = 2) uniform float uExtinction;            // [m^2/kg] of mist
layout(location = 3) uniform float uCell;                  // [m]

void main() {
  ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, uSize))) return;
  vec3 p = (vec3(c) + 0.5) / vec3(uSize);
  vec3 step = uSunDir / vec3(uSize);  // one cell's length in texture space
  float tau = 0.0;
  for (int k = 1; k < 128; ++k) {
    vec3 q = p + step * float(k);
    if (any(lessThan(q, vec3(0.0))) || any(greaterThan(q, vec3(1.0)))) break;
    tau += texture(uMist, q).r * uExtinction * uCell;
  }
  imageStore(uLight, c, vec4(exp(-tau)));
}
