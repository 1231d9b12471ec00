#version 450 core
in vec3 vNormalView;
in vec3 vPosView;
layout(location = 5) uniform vec4 uColour;
layout(location = 0) out vec4 outColour;
void main() {
  vec3 n = normalize(vNormalView);
  if (!gl_FrontFacing) n = -n;  // thin shells and open meshes are lit from both sides
  vec3 l = normalize(vec3(-0.4, 0.7, 0.6));
  vec3 v = normalize(-vPosView);
  vec3 h = normalize(l + v);
  vec3 c = uColour.rgb * (0.25 + 0.6 * max(dot(n, l), 0.0) + 0.25 * max(dot(n, v), 0.0)) +
           vec3(0.25 * pow(max(dot(n, h), 0.0), 32.0));
  outColour = vec4(c, uColour.a);
}
