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
    // Wood: planks 12 cm wide along x with dark seams, a warped grain along each and fine fibres.
    float plank = floor(vWorldPos.y / 0.12);
    float u = vWorldPos.x + 0.37 * plank, w = fract(vWorldPos.y / 0.12);
    float g = sin(u * 240.0 + 5.0 * sin(w * 6.3 + plank) + 2.0 * sin(u * 37.0 + plank * 1.7));
    float fibre = sin(u * 2300.0 + 40.0 * w);
    float seam = smoothstep(0.0, 0.012, w) * smoothstep(1.0, 0.988, w);
    albedo = vec3(0.30, 0.17, 0.09) * (0.92 + 0.06 * g + 0.02 * fibre) * (0.55 + 0.45 * seam) *
             (0.9 + 0.1 * fract(sin(plank * 12.9898) * 43758.5453));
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
