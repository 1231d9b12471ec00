#version 450 core
// Steam: the mist over the tea ray-marched through its grid, single scattering of the sun and the room's
// window with the Henyey-Greenstein phase function (water droplets scatter forwards, g about 0.75) and an
// isotropic share of the room's light, Beer-Lambert extinction. The march starts where the view ray enters the grid and
// stops at the porcelain or table (the scene's depth) or the tea (its smoothed eye depth), so steam
// passes in front of the pot and behind it. Output: the scattered light and the transmittance, composited
// over the frame by steam_composite.frag.
in vec2 vUv;
layout(binding = 0) uniform sampler3D uMist;          // [kg/m^3]
layout(binding = 1) uniform sampler3D uLight;         // sun transmittance through the mist
layout(binding = 2) uniform sampler2D uSceneDepth;    // window depth of the meshes (1 = nothing)
layout(binding = 3) uniform sampler2D uTeaDepth;      // the tea's eye depth [m], 0 = none
layout(binding = 4) uniform sampler2DShadow uShadow;  // the sun's depth map of the meshes
layout(location = 0) uniform mat4 uInvViewProj;
layout(location = 1) uniform vec3 uEye;
layout(location = 2) uniform vec3 uForward;           // the camera's view direction, unit
layout(location = 3) uniform vec3 uLo;                // the grid's corners [m]
layout(location = 4) uniform vec3 uHi;
layout(location = 5) uniform float uExtinction;       // [m^2/kg]
layout(location = 6) uniform float uCell;             // [m]
layout(location = 7) uniform vec3 uSunDir;            // towards the sun, unit
layout(location = 8) uniform vec3 uSunColour;
layout(location = 9) uniform vec3 uAmbient;           // the room's light on a droplet, averaged over directions
layout(location = 10) uniform float uG;               // Henyey-Greenstein asymmetry
layout(location = 11) uniform mat4 uLightViewProj;
layout(location = 15) uniform vec3 uWindowDir;        // towards the room's window, unit
layout(location = 16) uniform vec3 uWindowIrradiance;
layout(location = 0) out vec4 outColour;

float henyeyGreenstein(float inCos, float inG) {
  float g2 = inG * inG;
  return (1.0 - g2) / (12.566371 * pow(max(1.0 + g2 - 2.0 * inG * inCos, 1e-4), 1.5));
}

void main() {
  vec4 farH = uInvViewProj * vec4(vUv * 2.0 - 1.0, 1.0, 1.0);
  vec3 dir = normalize(farH.xyz / farH.w - uEye);
  vec3 inv = 1.0 / (dir + vec3(1e-9));
  vec3 ta = (uLo - uEye) * inv, tb = (uHi - uEye) * inv;
  vec3 tn = min(ta, tb), tf = max(ta, tb);
  float t0 = max(max(tn.x, tn.y), max(tn.z, 0.0)), t1 = min(tf.x, min(tf.y, tf.z));
  float d = texture(uSceneDepth, vUv).r;
  if (d < 1.0) {
    vec4 w = uInvViewProj * vec4(vUv * 2.0 - 1.0, d * 2.0 - 1.0, 1.0);
    t1 = min(t1, length(w.xyz / w.w - uEye));
  }
  float tea = texture(uTeaDepth, vUv).r;
  if (tea > 0.0) t1 = min(t1, tea / max(dot(dir, uForward), 1e-3));
  if (t1 <= t0) {
    outColour = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  // Half a cell per sample, started at a per-pixel offset (interleaved gradient noise) so that the steps
  // show as fine grain instead of bands.
  float ds = 0.5 * uCell;
  int n = min(int((t1 - t0) / ds) + 1, 192);
  float jitter = fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
  // The scattering angle: light travelling along -uSunDir turned towards the eye, along -dir.
  float phase = henyeyGreenstein(dot(dir, uSunDir), uG);
  vec3 window = uWindowIrradiance * henyeyGreenstein(dot(dir, uWindowDir), uG);
  vec3 size = uHi - uLo;
  float transmittance = 1.0;
  vec3 light = vec3(0.0);
  for (int i = 0; i < n; ++i) {
    float t = t0 + (float(i) + jitter) * ds;
    if (t > t1) break;
    vec3 p = uEye + dir * t;
    vec3 uvw = (p - uLo) / size;
    float mist = texture(uMist, uvw).r;
    if (mist <= 1e-7) continue;
    float sigma = mist * uExtinction;
    vec4 ls = uLightViewProj * vec4(p, 1.0);
    vec3 s = ls.xyz / ls.w * 0.5 + 0.5;
    float sun = texture(uShadow, vec3(s.xy, s.z - 0.002)) * texture(uLight, uvw).r;
    // The window's light self-shadowed like the sun's (an approximation: its direction is not the sun's);
    // the room's reaches the mist from every side, past thin mist, unshadowed.
    vec3 scattered = uSunColour * (phase * sun) + window * texture(uLight, uvw).r + uAmbient;
    float a = exp(-sigma * ds);
    light += transmittance * (1.0 - a) * scattered;
    transmittance *= a;
    if (transmittance < 0.01) break;
  }
  outColour = vec4(light, transmittance);
}
