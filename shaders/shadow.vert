#version 450 core
// Sun shadow map: depth only, orthographic light projection.
#include "common/frame.glsl"

layout(location = 0) in vec3 position;

void main() { gl_Position = frame.lightViewProjection * vec4(position, 1.0); }
