// Inserted at "//LAMINA::Components" of vtkTextureSliceFS.glsl (its multi-component variant,
// LAMINA_MULTI_COMPONENT): 2 to 4 components classified as VTK's ray caster classifies them,
// independent (each with its own table, weight, lighting and gradient opacity) or dependent.
//LAMINA::TableLookup

// Component i's table at texel value v.
vec4 lookup(int i, float v)
{
  return lookupTable(i, v * valueToTables[i].x + valueToTables[i].y);
}

#ifdef LAMINA_GRADIENTS
// The channels' gradients at the sample being classified.
mat4x3 componentGradients;

// A component's premultiplied colour and opacity c shaded and weighted as VTK 9.1's ray caster
// does it for multi-component data: lit with component i's gradient and coefficients (dependent
// data: component 0's, i = 0); the opacity times, for independent components, the product over
// every component j of gradient-opacity table j at component i's gradient magnitude times j's
// weight (its computeLighting), for dependent ones gradient-opacity table 0.
vec4 shadeComponent(vec4 c, int i, vec3 p, vec3 ray)
{
  vec3 g = componentGradients[i];
  float a = c.a;
  if (gradientOpacity != 0)
  {
    float x = length(g) * gradientToUnits[i];
    if (componentMode == 0)
    {
      for (int j = 0; j < 4; ++j)
      {
        if (j < numberOfComponents)
        {
          a *= gradientOpacityTableAt(j, x) * componentWeights[j];
        }
      }
    }
    else
    {
      a *= gradientOpacityTableAt(0, x);
    }
  }
  vec3 colour = c.a > 0.0 ? c.rgb / c.a : vec3(0.0);
  if (shade != 0 && c.a > 0.0)
  {
    colour = shadeColourWith(colour, g, p, ray, componentLighting[i]);
  }
  return vec4(colour * a, a);
}
#define LAMINA_SHADE_COMPONENT(c, i) shadeComponent(c, i, p, ray)
#else
#define LAMINA_SHADE_COMPONENT(c, i) (c)
#endif

// The slab of multi-component data as vtkGPUVolumeRayCastMapper classifies a sample s at texture
// position coord, model position p on the ray: independent components mix as A = sum w_i a_i,
// colour sum w_i a_i c_i, opacity sum a_i^2 / A (over the components of positive weight);
// dependent ones take colour and opacity from different components; with gradients each
// component shaded and weighted first (shadeComponent).
vec4 classifyComponents(vec4 s, float segment, vec3 coord, vec3 p, vec3 ray)
{
#ifdef LAMINA_GRADIENTS
  componentGradients = gradientsAt(coord);
#endif
  if (componentMode == 1)
  {
    vec3 colour = lookup(0, s.r).rgb;
    float a = correctOpacity(lookup(1, s.g).a, segment / unitDistances[0]);
    return LAMINA_SHADE_COMPONENT(vec4(colour * a, a), 0);
  }
  if (componentMode == 2)
  {
    float a = correctOpacity(lookup(3, s.a).a, segment / unitDistances[0]);
    return LAMINA_SHADE_COMPONENT(vec4(s.rgb * a, a), 0);
  }
  float total = 0.0;
  float squares = 0.0;
  vec3 colour = vec3(0.0);
  for (int i = 0; i < 4; ++i)
  {
    if (i < numberOfComponents)
    {
      vec4 c = overSegment(lookup(i, s[i]), segment / unitDistances[i]);
      c = LAMINA_SHADE_COMPONENT(c, i);
      total += componentWeights[i] * c.a;
      if (componentWeights[i] > 0.0)
      {
        colour += componentWeights[i] * c.rgb;
        squares += c.a * c.a;
      }
    }
  }
  return total > 0.0 ? vec4(colour, squares / total) : vec4(0.0);
}
