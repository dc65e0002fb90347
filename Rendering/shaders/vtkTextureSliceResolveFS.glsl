//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec
// The mapper defines LAMINA_BLEND (the blend mode's code) here, LAMINA_TWO_STACKS when the
// axis-aligned mode mixes two stacks, and LAMINA_MULTI_VOLUME for several volumes in a blend
// mode other than composite.
//LAMINA::Defines

// Resolves vtkTextureSliceVolumeMapper's float accumulation into premultiplied RGBA: written to
// the float result target and blended once into VTK's framebuffer (ONE, ONE_MINUS_SRC_ALPHA).
// The axis-aligned mode near a stack switch accumulates two stacks; their pictures are mixed here,
// (1 - w) first + w second, so the image is continuous where the major axis changes.
in vec2 texCoord;

uniform sampler2D accumulation;
#ifdef LAMINA_TWO_STACKS
uniform sampler2D accumulation2; // the second stack's
uniform float secondWeight;
#endif
uniform sampler1D transferFunction;
const int blendMode = LAMINA_BLEND; // 0 composite, 1 mip, 2 minip, 3 average, 4 additive
uniform vec2 valueToTable;

#ifdef LAMINA_MULTI_VOLUME
// Several volumes (vtkTextureSliceMultiFS.glsl): volume i's term in channel i of the
// accumulation, its coverage (mip, minip) or length (average, additive) in channel i of
// `lengths`. Each volume's picture as one volume's resolve makes it, the pictures added, each
// channel clamped to [0, 1] (VTK's independent components in these blend modes, weights 1).
uniform sampler2D lengths;
uniform sampler1D transferFunction1;
uniform sampler1D transferFunction2;
uniform sampler1D transferFunction3;
uniform vec2 valueToTables[4];
uniform int numberOfVolumes;

//LAMINA::TableLookup

vec4 resolveVolumes(vec4 values, vec4 length4)
{
  vec4 sum = vec4(0.0);
  bool covered = false;
  for (int i = 0; i < 4; ++i)
  {
    if (i >= numberOfVolumes)
    {
      break;
    }
    if (!(length4[i] > 0.0))
    {
      continue; // volume i is not on this pixel's ray
    }
    covered = true;
    if (blendMode == 1 || blendMode == 2)
    {
      float v = blendMode == 1 ? values[i] : -values[i];
      sum += lookupTable(i, v * valueToTables[i].x + valueToTables[i].y);
    }
    else if (blendMode == 4)
    {
      sum.rgb += vec3(clamp(values[i], 0.0, 1.0));
    }
    else
    {
      sum.rgb += vec3(clamp(values[i] / length4[i], 0.0, 1.0));
    }
  }
  if (!covered)
  {
    return vec4(0.0);
  }
  if (blendMode == 3 || blendMode == 4)
  {
    sum.a = 1.0;
  }
  return clamp(sum, 0.0, 1.0);
}
#endif

// One accumulation's premultiplied picture; a pixel no slice covered is transparent.
vec4 resolve(vec4 acc)
{
  if (blendMode == 0)
  {
    return acc;
  }
  if (blendMode == 1 || blendMode == 2)
  {
    if (acc.a <= 0.0)
    {
      return vec4(0.0);
    }
    float v = blendMode == 1 ? acc.r : -acc.r;
    // premultiplied colour and opacity of the extreme value, uncorrected
    return texture(transferFunction, v * valueToTable.x + valueToTable.y);
  }
  if (blendMode == 4)
  {
    if (acc.a <= 0.0)
    {
      return vec4(0.0);
    }
    float v = clamp(acc.r, 0.0, 1.0);
    return vec4(v, v, v, 1.0);
  }
  if (acc.g <= 0.0)
  {
    return vec4(0.0);
  }
  float v = clamp(acc.r / acc.g, 0.0, 1.0);
  return vec4(v, v, v, 1.0);
}

void main()
{
#ifdef LAMINA_MULTI_VOLUME
  vec4 c = resolveVolumes(texture(accumulation, texCoord), texture(lengths, texCoord));
#else
  vec4 c = resolve(texture(accumulation, texCoord));
#endif
#ifdef LAMINA_TWO_STACKS
  c = mix(c, resolve(texture(accumulation2, texCoord)), secondWeight);
#endif
  if (c == vec4(0.0))
  {
    discard; // nothing here: VTK's framebuffer keeps its pixel
  }
  gl_FragData[0] = c;
}
