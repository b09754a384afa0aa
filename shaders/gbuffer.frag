#version 450 core
// G-buffer: view depth, world normal (turned towards the viewer: surfaces are two-sided), albedo.
in vec3 vNormal;
in vec3 vAlbedo;
in float vViewDepth;

layout(location = 0) out float outDepth;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outAlbedo;

void main() {
  vec3 n = normalize(vNormal);
  outDepth = vViewDepth;
  outNormal = vec4(gl_FrontFacing ? n : -n, 0.0);
  outAlbedo = vec4(vAlbedo, 1.0);
}
