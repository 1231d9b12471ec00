// Materials of the realistic look: glazed porcelain (white body under a clear glaze: diffuse plus a
// Fresnel-weighted mirror reflection of the environment and a tight sun highlight), a wooden table
// (procedural grain, a broad sheen) and clear glass walls. All receive the sun's shadow.
in vec3 vWorldPos;
in vec3 vWorldNormal;
layout(location = 5) uniform vec4 uColour;
layout(location = 6) uniform int uMaterial;   // 0 porcelain, 1 table, 2 glass
layout(location = 7) uniform vec3 uEye;       // world
layout(location = 8) uniform mat4 uLightVP;
layout(binding = 0) uniform sampler2DShadow uShadow;
layout(location = 0) out vec4 outColour;


void main() {
  vec3 v = normalize(uEye - vWorldPos);
  // Open shells (the teapot) are seen from both sides, and generated meshes may wind either way: the
  // shading normal is the one facing the viewer.
  vec3 n = normalize(vWorldNormal);
  if (dot(n, v) < 0.0) n = -n;
  vec3 l = uSunDir;
  float ndl = max(dot(n, l), 0.0), ndv = max(dot(n, v), 1e-3);
  float sun = sunVisibility(uShadow, uLightVP, vWorldPos, 0.0015);
  vec3 h = normalize(l + v);
  vec3 albedo = uColour.rgb;
  float f0 = 0.04, power = 600.0, mirror = 1.0;
  if (uMaterial == 1) {
    // Wood: grain rings along x, warped; a satin finish.
    float g = sin(vWorldPos.x * 1400.0 + 14.0 * sin(vWorldPos.y * 40.0) + 4.0 * sin(vWorldPos.x * 90.0 + vWorldPos.y * 17.0));
    albedo = vec3(0.30, 0.17, 0.09) * (0.93 + 0.07 * g);
    f0 = 0.03;
    power = 60.0;
    mirror = 0.5;
  }
  float F = fresnel(ndv, f0);
  vec3 diffuse = albedo * (ambient(n) + uSunColour * ndl * sun * 0.32);
  vec3 spec = uSunColour * sun * ndl * pow(max(dot(n, h), 0.0), power) * (power + 8.0) / 25.0 * F;
  // Satin wood blurs the environment to its average; the glaze and glass mirror it.
  vec3 r = reflect(-v, n);
  vec3 refl = (uMaterial == 1 ? ambient(r) : environment(r)) * F * mirror;
  if (uMaterial == 2) {
    outColour = vec4(refl + spec + albedo * 0.05, clamp(uColour.a + F, 0.0, 1.0));
    return;
  }
  outColour = vec4(diffuse * (1.0 - F) + refl + spec, 1.0);
}
