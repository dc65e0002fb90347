// A piece of vtkTextureSliceFS.glsl (inserted at "//LAMINA::Gradients" where LAMINA_GRADIENTS is
// defined; it uses sampleVolume() and the shader's eyeWC): the field's gradient, Phong shading
// with the renderer's lights (Blinn-Phong or Phong's specular), gradient-magnitude opacity.
// Gradients by central differences one voxel either side along each index axis (texture-space
// offsets), taken to world space with the inverse index-to-world matrix (spacing and direction
// matrix applied). Phong shading with the volume property's coefficients and the renderer's
// lights, two-sided as the renderer says; gradient-magnitude opacity from its own table.
uniform vec3 gradientStep;      // one voxel along each axis, in texture coordinates
uniform vec3 gradientToWorld0;  // rows of the map from (d/di, d/dj, d/dk) to the world gradient
uniform vec3 gradientToWorld1;
uniform vec3 gradientToWorld2;
uniform float texelToValue;     // data value per texel unit (the encoder's scale)
const int shade = LAMINA_SHADE; // compiled in, as the lights below
uniform float ambient;
uniform float diffuse;
uniform float specular;
uniform float specularPower;
uniform int twoSidedLighting;
// The specular term, compiled in: 0 Blinn-Phong (N.H, VTK 9.1's ray caster), 1 Phong's reflection
// vector (R.V, R the direction to the light mirrored about N: VTK 9.2's and later).
const int specularModel = LAMINA_SPECULAR_MODEL;
const int numberOfLights = LAMINA_LIGHTS; // at most 6
// 0 headlight (at the eye), 1 directional, 2 positional
const int lightKind[6] = int[6](LAMINA_LIGHT_KINDS);
uniform vec3 lightDiffuseColour[6];
uniform vec3 lightSpecularColour[6];
uniform vec3 lightDirection[6]; // the direction the light travels (world)
uniform vec3 lightPosition[6];  // model coordinates (relative to the volume centre)
uniform vec3 lightAttenuation[6];
uniform float lightConeCosine[6]; // <= -1: no cone
uniform float lightExponent[6];
const int gradientOpacity = LAMINA_GRADIENT_OPACITY;
uniform sampler1D gradientOpacityTable;
uniform vec2 gradientToTable;   // table coordinate = |gradient| (data units per world unit) * x + y

// The world-space gradient of the field (data units per world unit) at a texture position.
vec3 gradientAt(vec3 coord)
{
  vec3 g;
  for (int i = 0; i < 3; ++i)
  {
    vec3 e = vec3(0.0);
    e[i] = gradientStep[i];
    g[i] = sampleVolume(coord + e, false).r - sampleVolume(coord - e, false).r;
  }
  g *= 0.5 * texelToValue;
  return vec3(dot(gradientToWorld0, g), dot(gradientToWorld1, g), dot(gradientToWorld2, g));
}

// The colour a surface of normal direction `gradient` (any length; none: ambient only) at model
// position p shows towards the eye along `ray`, for the unshaded colour `colour`, with the
// coefficients k (ambient, diffuse, specular, specular power).
vec3 shadeColourWith(vec3 colour, vec3 gradient, vec3 p, vec3 ray, vec4 k)
{
  float length2 = dot(gradient, gradient);
  vec3 n = length2 > 0.0 ? gradient * inversesqrt(length2) : vec3(0.0);
  vec3 toEye = -ray;
  // Ambient as VTK's mappers (polygonal and ray-cast) light it: the property's coefficient times
  // the colour, once, whatever the lights' ambient colours.
  vec3 result = k.x * colour;
  for (int i = 0; i < 6; ++i)
  {
    if (i >= numberOfLights)
    {
      break;
    }
    vec3 toLight;
    vec3 viewer = toEye;
    float attenuation = 1.0;
    if (lightKind[i] == 0)
    {
      // A headlight as VTK's GPU ray caster lights it: from the eye, seen from the eye.
      toLight = normalize(eyeWC - p);
      viewer = toLight;
    }
    else if (lightKind[i] == 1)
    {
      toLight = -lightDirection[i];
    }
    else
    {
      vec3 d = lightPosition[i] - p;
      float distance = length(d);
      toLight = d / max(distance, 1e-30);
      vec3 a = lightAttenuation[i];
      attenuation = 1.0 / max(a.x + a.y * distance + a.z * distance * distance, 1e-30);
      float coneDot = dot(-toLight, lightDirection[i]);
      if (lightConeCosine[i] > -1.0)
      {
        attenuation *= coneDot >= lightConeCosine[i] ? pow(max(coneDot, 0.0), lightExponent[i]) : 0.0;
      }
    }
    float nDotL = dot(n, toLight);
    // Blinn-Phong: N.H, H halfway between the light and the viewer; Phong: R.V, which does not
    // depend on N's sign (two-sided lighting changes only N.L's).
    float highlight = specularModel == 0 ? dot(n, normalize(toLight + viewer))
                                         : dot(2.0 * nDotL * n - toLight, viewer);
    if (twoSidedLighting != 0)
    {
      nDotL = abs(nDotL);
      highlight = specularModel == 0 ? abs(highlight) : highlight;
    }
    if (nDotL > 0.0)
    {
      result += attenuation * k.y * nDotL * lightDiffuseColour[i] * colour;
    }
    if (highlight > 0.0 && nDotL > 0.0)
    {
      result += attenuation * k.z * pow(highlight, k.w) * lightSpecularColour[i];
    }
  }
  return clamp(result, 0.0, 1.0);
}

// The same with the property's coefficients of component 0.
vec3 shadeColour(vec3 colour, vec3 gradient, vec3 p, vec3 ray)
{
  return shadeColourWith(colour, gradient, p, ray, vec4(ambient, diffuse, specular, specularPower));
}

#ifdef LAMINA_MULTI_COMPONENT
// Multi-component data: each component's coefficients, texel -> data value, and gradient
// magnitude (times the mean voxel spacing) over a quarter of its range; the gradient-opacity
// tables of components 1 to 3 (component 0's is gradientOpacityTable).
uniform vec4 componentLighting[4];
uniform float texelToValues[4];
uniform float gradientToUnits[4];
uniform sampler1D gradientOpacityTable1;
uniform sampler1D gradientOpacityTable2;
uniform sampler1D gradientOpacityTable3;

// The world-space gradients of the four channels at a texture position, one a column.
mat4x3 gradientsAt(vec3 coord)
{
  vec4 d[3];
  for (int i = 0; i < 3; ++i)
  {
    vec3 e = vec3(0.0);
    e[i] = gradientStep[i];
    d[i] = sampleVolume(coord + e, false) - sampleVolume(coord - e, false);
  }
  mat4x3 g;
  for (int c = 0; c < 4; ++c)
  {
    vec3 gc = vec3(d[0][c], d[1][c], d[2][c]) * (0.5 * texelToValues[c]);
    g[c] = vec3(dot(gradientToWorld0, gc), dot(gradientToWorld1, gc), dot(gradientToWorld2, gc));
  }
  return g;
}

// Gradient-opacity table i at the normalized gradient magnitude x (0..1).
float gradientOpacityTableAt(int i, float x)
{
  const float n = 1024.0; // TransferTables::GradientTableSize
  float t = clamp(x, 0.0, 1.0) * (n - 1.0) / n + 0.5 / n;
  if (i == 0)
  {
    return texture(gradientOpacityTable, t).r;
  }
  if (i == 1)
  {
    return texture(gradientOpacityTable1, t).r;
  }
  if (i == 2)
  {
    return texture(gradientOpacityTable2, t).r;
  }
  return texture(gradientOpacityTable3, t).r;
}
#endif

// The gradient opacity of a gradient g (1 without gradient opacity).
float gradientOpacityOf(vec3 g)
{
  return gradientOpacity != 0
    ? texture(gradientOpacityTable, length(g) * gradientToTable.x + gradientToTable.y).r
    : 1.0;
}

// A premultiplied colour lit with the gradient g at model position p: the colour is shaded
// before it is premultiplied again.
vec4 shadeWithGradient(vec4 c, vec3 g, vec3 p, vec3 ray)
{
  if (shade == 0 || c.a <= 0.0)
  {
    return c;
  }
  return vec4(shadeColour(c.rgb / c.a, g, p, ray) * c.a, c.a);
}

// A premultiplied table entry (opacity for the unit distance) lit and weighted by gradient
// opacity at texture position coord, model position p: the colour is shaded before it is
// premultiplied again; gradient opacity multiplies the opacity (it is not distance-corrected).
vec4 shadeSample(vec4 c, vec3 coord, vec3 p, vec3 ray, out float opacityFactor)
{
  vec3 g = gradientAt(coord);
  opacityFactor = gradientOpacityOf(g);
  return shadeWithGradient(c, g, p, ray);
}
