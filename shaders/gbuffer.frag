#version 450 core
// G-buffer: view depth, world normal (turned to the side of the surface the viewer sees: surfaces
// are two-sided, and the test is geometric, so it does not depend on the triangles' winding),
// albedo. With backLayer (node/passes/gbuffer_pass.hpp) only a view depth, into a channel of the
// second layer's target: 1, of fragments seen from behind (the shading normal facing away from
// the eye); 2, of fragments seen from the front beyond the first layer (`firstLayer`), also into
// the second target (the next draw's input); 3, of fragments seen from behind beyond those (the
// second layer's next surfaces, in `firstLayer`): where the next solid ends.
#include "common/frame.glsl"

layout(location = 0) uniform int backLayer;
// View depth, 0: nothing — the first layer (backLayer 2) or the next surfaces (backLayer 3).
layout(binding = 0) uniform sampler2D firstLayer;

in vec3 vNormal;
in vec3 vAlbedo;
in float vViewDepth;
in vec3 vWorld;

layout(location = 0) out vec4 outDepth;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outAlbedo;

void main() {
  vec3 n = normalize(vNormal);
  outDepth = vec4(vViewDepth);
  // The depth test on the view depth itself (scaled by a power of two: exact), not on window z,
  // whose float loses the view depth's low bits far from the near plane: so one rank keeps the
  // nearer of two fragments 10⁻⁵ apart exactly as brick mode's depth composite does.
  gl_FragDepth = vViewDepth * frame.cameraParams.z;
  if (backLayer == 1) {
    if (dot(n, frame.inverseView[3].xyz - vWorld) >= 0.0) discard;
    return;
  }
  if (backLayer == 2 || backLayer == 3) {
    // Beyond the layer given (its own fragment, drawn again, has the same depth; 0.1 % more
    // keeps coplanar copies out), facing the eye (2) or away from it (3).
    bool facing = dot(n, frame.inverseView[3].xyz - vWorld) >= 0.0;
    if (facing != (backLayer == 2)) discard;
    float first = texelFetch(firstLayer, ivec2(gl_FragCoord.xy), 0).r;
    if (first <= 0.0 || vViewDepth <= first * 1.001) discard;
    outNormal = vec4(vViewDepth);
    return;
  }
  // The face as seen: its geometric normal towards the eye; the shading normal on the same side
  // (an interpolated normal may lean away from the eye near a silhouette and still be right).
  vec3 face = cross(dFdx(vWorld), dFdy(vWorld));
  vec3 toEye = frame.inverseView[3].xyz - vWorld;
  if (dot(face, toEye) < 0.0) face = -face;
  outNormal = vec4(dot(n, face) >= 0.0 ? n : -n, 0.0);
  outAlbedo = vec4(vAlbedo, 1.0);
}
