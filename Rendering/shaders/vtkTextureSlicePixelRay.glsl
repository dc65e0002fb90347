// A piece of vtkTextureSliceVolumeMapper's fragment shaders (the chord pass and the slices,
// inserted at "//LAMINA::PixelRay"; they declare eyeWC, viewDirectionWC, parallelProjection):
// a pixel's ray from the camera's own terms (no inverse projection: with a near plane very close
// to the eye and a far one very far, unprojecting loses float precision). In view coordinates a
// point of the ray is (X, Y, -s) (perspective, through the eye) or (X, Y, 0) + s (0, 0, -1)
// (parallel), s the distance along the view direction.
uniform vec3 viewToWorld0;      // rows of the camera's rotation, view -> world directions
uniform vec3 viewToWorld1;
uniform vec3 viewToWorld2;
uniform vec4 projectionX;       // the projection's first row (P00, P01, P02, P03)
uniform vec4 projectionY;       // (P11, P12, P13, unused)

vec3 toWorld(vec3 v)
{
  return vec3(dot(viewToWorld0, v), dot(viewToWorld1, v), dot(viewToWorld2, v));
}

// The ray of the pixel at normalized device coordinates ndc: its origin (model coordinates,
// relative to the volume centre) and its step per unit of s (not normalized).
void pixelRayAt(vec2 ndc, out vec3 origin, out vec3 step)
{
  if (parallelProjection != 0)
  {
    float Y = (ndc.y - projectionY.z) / projectionY.x;
    float X = (ndc.x - projectionX.w - projectionX.y * Y) / projectionX.x;
    origin = eyeWC + toWorld(vec3(X, Y, 0.0));
    step = viewDirectionWC;
  }
  else
  {
    float Y = (ndc.y + projectionY.y) / projectionY.x;
    float X = (ndc.x + projectionX.z - projectionX.y * Y) / projectionX.x;
    origin = eyeWC;
    step = toWorld(vec3(X, Y, -1.0));
  }
}
