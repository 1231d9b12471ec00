#version 450 core
// Depth-only rendering of meshes from the sun (shadow map).
layout(location = 0) in vec3 inPos;
layout(location = 0) uniform mat4 uLightVP;
layout(location = 4) uniform mat4 uModel;
void main() { gl_Position = uLightVP * uModel * vec4(inPos, 1.0); }
