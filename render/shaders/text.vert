#version 450 core
// Screen-space text quads from stb_easy_font, in pixels with y down.
layout(location = 0) in vec2 inPos;
layout(location = 6) uniform vec2 uViewport;
void main() { gl_Position = vec4(inPos.x / uViewport.x * 2.0 - 1.0, 1.0 - inPos.y / uViewport.y * 2.0, 0.0, 1.0); }
