// Private to Lamina (not installed, not wrapped).
// The mapper's helpers (encoders, adaptors, geometry, estimator, region surface) report problems
// as ErrorEvents; this catches them, so that the mapper reports one error of its own that says
// why (an observer on the mapper sees it all).
#ifndef vtkTextureSliceHelperErrors_h
#define vtkTextureSliceHelperErrors_h

#include "vtkCallbackCommand.h"
#include "vtkNew.h"

#include <string>

class vtkObject;

namespace lamina
{
class HelperErrors
{
public:
  HelperErrors();
  HelperErrors(const HelperErrors&) = delete;
  HelperErrors& operator=(const HelperErrors&) = delete;

  /// Catch the ErrorEvents of `helper`.
  void Watch(vtkObject* helper);

  /// The last error caught (its sentence, without VTK's file, line and class prefix), cleared.
  std::string Take();

private:
  vtkNew<vtkCallbackCommand> Callback;
  std::string Message;
};

// A piece of the mapper that reports its own problems on `owner` (the mapper) and catches its
// helpers' errors through `errors`; the mapper holds it, nothing copies it.
class MapperPart
{
public:
  MapperPart(vtkObject* owner, HelperErrors& errors)
    : Owner(owner)
    , Errors(errors)
  {
  }
  MapperPart(const MapperPart&) = delete;
  MapperPart& operator=(const MapperPart&) = delete;

protected:
  vtkObject* Owner;
  HelperErrors& Errors;
};
}

#endif
