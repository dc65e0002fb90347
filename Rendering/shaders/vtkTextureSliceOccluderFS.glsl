//VTK::System::Dec
// VTK declares the fragment output here and turns gl_FragData[0] into it.
//VTK::Output::Dec

// The occlusion query's fragments only count (colour writes are off).
void main()
{
  gl_FragData[0] = vec4(0.0);
}
