#version 450 core
// Triangle meshes for the realistic look: world-space position and normal for lighting and shadows.
layout(location = 0) in vec3 inPos;
layout(location = 1) in vec3 inNormal;
layout(location = 0) uniform mat4 uView;
layout(location = 1) uniform mat4 uProj;
layout(location = 4) uniform mat4 uModel;
out vec3 vWorldPos;
out vec3 vWorldNormal;
void main() {
  vec4 pw = uModel * vec4(inPos, 1.0);
  vWorldPos = pw.xyz;
  vWorldNormal = mat3(uModel) * inNormal;
  gl_Position = uProj * uView * pw;
}
