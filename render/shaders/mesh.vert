#version 450 core
// Triangle meshes (STL models, colliders) with per-vertex normals.
layout(location = 0) in vec3 inPos;
layout(location = 1) in vec3 inNormal;
layout(location = 0) uniform mat4 uView;
layout(location = 1) uniform mat4 uProj;
layout(location = 4) uniform mat4 uModel;
out vec3 vNormalView;
out vec3 vPosView;
void main() {
  vec4 pv = uView * uModel * vec4(inPos, 1.0);
  vPosView = pv.xyz;
  vNormalView = mat3(uView) * mat3(uModel) * inNormal;
  gl_Position = uProj * pv;
}
