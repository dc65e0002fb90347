/**
 * @class   vtkScalarTextureEncoder
 * @brief   Turns one component of a scalar array into texels a GPU can filter, and says how to
 *          get the data value back.
 *
 * The slicing mapper uploads volumes through this class, which knows nothing of GL. For every
 * VTK scalar type it picks an encoding that loses nothing a float can hold:
 * - unsigned char / signed char / char → 8-bit normalized texels (signed values offset by 128);
 * - unsigned short / short → 16-bit normalized texels (signed values offset by 32768);
 * - every other type (int, unsigned int, long, long long, their unsigned kinds, float, double) →
 *   32-bit float texels holding (value − shift)·scale computed in double, with shift the finite
 *   minimum and scale 1/(max − min): data such as 1e9 + [0, 1e-3] keeps its structure, which a
 *   plain cast to float would erase.
 * In every case `value = texel·GetValueScale() + GetValueShift()` (texel in [0, 1] for the
 * normalized formats, as a GPU sampler returns it), evaluated in double.
 *
 * NaN and ±Inf values (float and double data) are encoded as NaN texels, so that a shader can
 * make them transparent (linear filtering spreads NaN to the cells that touch it — the same cells
 * the reference integrator leaves transparent). A constant or all-NaN array encodes to zeros with
 * a unit scale.
 *
 * Supports: every numeric VTK type, any component of a multi-component array, point or cell
 * arrays (the caller chooses). Does not support: bit arrays, strings, more than 2^31 tuples.
 */
#ifndef vtkScalarTextureEncoder_h
#define vtkScalarTextureEncoder_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"

#include <cstdint> // for uint8_t
#include <vector>  // for the texels

class vtkDataArray;

class LAMINAVOLUMESLICING_EXPORT vtkScalarTextureEncoder : public vtkObject
{
public:
  static vtkScalarTextureEncoder* New();
  vtkTypeMacro(vtkScalarTextureEncoder, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The texel formats.
  enum Format
  {
    UNORM8 = 0,  ///< one byte per texel, normalized to [0, 1]
    UNORM16 = 1, ///< two bytes per texel, normalized to [0, 1]
    FLOAT32 = 2, ///< a 32-bit float per texel
  };

  /**
   * Encode component `component` of `array`. Returns false with an error naming the problem
   * (no array, unsupported type, component out of range, no tuples).
   */
  bool Encode(vtkDataArray* array, int component = 0);

  ///@{
  /// The result of the last successful Encode().
  int GetFormat() const { return this->TexelFormat; }
  int GetBytesPerTexel() const;
  ///@}

  ///@{
  /// The texel format and its size that Encode() chooses for a VTK scalar type, before encoding
  /// (for budgets computed ahead of an upload).
  static int FormatForType(int dataType);
  static int BytesPerTexelForType(int dataType);
  const std::vector<std::uint8_t>& GetTexels() const { return this->Texels; }
  vtkGetMacro(ValueScale, double);
  vtkGetMacro(ValueShift, double);
  vtkGetVector2Macro(FiniteRange, double); ///< finite min, max of the data (0, 0 if none)
  vtkGetMacro(NumberOfNonFinite, vtkIdType);
  ///@}

protected:
  vtkScalarTextureEncoder() = default;
  ~vtkScalarTextureEncoder() override = default;

  int TexelFormat = UNORM8;
  std::vector<std::uint8_t> Texels;
  double ValueScale = 1.0;
  double ValueShift = 0.0;
  double FiniteRange[2] = { 0.0, 0.0 };
  vtkIdType NumberOfNonFinite = 0;

private:
  vtkScalarTextureEncoder(const vtkScalarTextureEncoder&) = delete;
  void operator=(const vtkScalarTextureEncoder&) = delete;
};

#endif
