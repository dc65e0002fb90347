#include "vtkTextureSliceHelperErrors.h"

#include "vtkCommand.h"
#include "vtkObject.h"

namespace lamina
{
HelperErrors::HelperErrors()
{
  this->Callback->SetClientData(this);
  this->Callback->SetCallback(
    [](vtkObject*, unsigned long, void* self, void* message)
    {
      static_cast<HelperErrors*>(self)->Message =
        message ? static_cast<const char*>(message) : "unknown error";
    });
}

void HelperErrors::Watch(vtkObject* helper)
{
  helper->AddObserver(vtkCommand::ErrorEvent, this->Callback);
}

std::string HelperErrors::Take()
{
  std::string message;
  message.swap(this->Message);
  // VTK's messages carry "ERROR: In file, line N\nclass (0x...): "; keep the sentence.
  const size_t colon = message.rfind("): ");
  if (colon != std::string::npos)
  {
    message = message.substr(colon + 3);
  }
  while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
  {
    message.pop_back();
  }
  return message;
}
}
