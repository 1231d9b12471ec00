#version 450 core
layout(location = 5) uniform vec4 uColour;
layout(location = 0) out vec4 outColour;
void main() { outColour = uColour; }
