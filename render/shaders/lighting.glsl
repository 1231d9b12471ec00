#version 450 core
// Shared lighting of the realistic look, compiled in front of the fragment shaders that use it (which
// therefore carry no #version line of their own):
// a sun (direction and colour from the renderer, the same one the shadow map is fitted to) and a studio
// environment: a bright overcast sky, a warm dim floor and one large soft window whose reflection reads as
// the gloss on glazed porcelain and on the tea. Radiance is linear HDR; tone mapping comes last.
layout(location = 20) uniform vec3 uSunDir;     // world, towards the light, unit
layout(location = 21) uniform vec3 uSunColour;  // linear radiance scale

vec3 environment(vec3 d) {
  float up = d.z;
  vec3 sky = mix(vec3(0.62, 0.60, 0.58), vec3(0.95, 0.97, 1.00), smoothstep(-0.05, 0.7, up));
  vec3 floorCol = mix(vec3(0.30, 0.25, 0.21), vec3(0.12, 0.10, 0.08), smoothstep(0.0, -0.4, up));
  vec3 c = up >= 0.0 ? sky : floorCol;
  // The window: a soft-edged bright panel above and to the side.
  vec3 w = normalize(vec3(-0.55, 0.55, 0.62));
  c += vec3(5.0, 4.85, 4.6) * smoothstep(0.94, 0.975, dot(d, w));
  return c;
}

// Irradiance of the environment on a surface with normal n (a hemisphere blend), divided by pi.
vec3 ambient(vec3 n) { return mix(vec3(0.20, 0.17, 0.14), vec3(0.62, 0.63, 0.65), 0.5 + 0.5 * n.z); }

// Schlick's Fresnel approximation with normal-incidence reflectance f0.
float fresnel(float inCos, float f0) { return f0 + (1.0 - f0) * pow(1.0 - clamp(inCos, 0.0, 1.0), 5.0); }

// Percentage-closer filtered sun visibility (3x3 taps) from a shadow map in light clip space.
float sunVisibility(sampler2DShadow map, mat4 lightVP, vec3 worldPos, float bias) {
  vec4 c = lightVP * vec4(worldPos, 1.0);
  vec3 s = c.xyz / c.w * 0.5 + 0.5;
  if (s.x < 0.0 || s.x > 1.0 || s.y < 0.0 || s.y > 1.0 || s.z > 1.0) return 1.0;
  vec2 texel = 1.0 / vec2(textureSize(map, 0));
  float v = 0.0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) v += texture(map, vec3(s.xy + vec2(x, y) * texel, s.z - bias));
  return v / 9.0;
}
