#version 450 core
// Last pass of the realistic look: box-filters uSupersample^2 HDR texels into each output pixel
// (supersampling), applies exposure and the ACES filmic curve (Narkowicz 2015 fit), and encodes gamma 2.2.
layout(binding = 0) uniform sampler2D uHdr;
layout(location = 0) uniform int uSupersample;
layout(location = 1) uniform float uExposure;
layout(location = 0) out vec4 outColour;
vec3 aces(vec3 x) { return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
void main() {
  ivec2 base = ivec2(gl_FragCoord.xy) * uSupersample;
  vec3 sum = vec3(0.0);
  for (int y = 0; y < uSupersample; ++y)
    for (int x = 0; x < uSupersample; ++x) sum += texelFetch(uHdr, base + ivec2(x, y), 0).rgb;
  vec3 c = aces(sum / float(uSupersample * uSupersample) * uExposure);
  outColour = vec4(pow(c, vec3(1.0 / 2.2)), 1.0);
}
