#version 450 core
// The ray-marched steam (half resolution, filtered up) over the frame: blended as
// colour = scattered + frame * transmittance (glBlendFunc(GL_ONE, GL_SRC_ALPHA)).
in vec2 vUv;
layout(binding = 0) uniform sampler2D uSteam;
layout(location = 0) out vec4 outColour;
void main() { outColour = texture(uSteam, vUv); }
