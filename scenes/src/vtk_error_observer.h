#pragma once
// VtkErrorObserver: catches the errors and warnings a VTK object reports, so that they become
// InputError (readers) or exceptions (writers) instead of text on the console.
// Internal to softcut::scenes.

#include <vtkCommand.h>
#include <vtkObject.h>

#include <string>

namespace softcut::scenes::detail {

class VtkErrorObserver : public vtkCommand {
 public:
  static VtkErrorObserver* New() { return new VtkErrorObserver; }

  // Observes errors and warnings of `object` (warnings are kept quiet, not reported).
  void watch(vtkObject* object) {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }

  void Execute(vtkObject*, unsigned long event, void* call_data) override {
    if (event != vtkCommand::ErrorEvent || !first_error_.empty()) return;
    first_error_ = call_data != nullptr ? static_cast<const char*>(call_data) : "unknown VTK error";
    while (!first_error_.empty() && (first_error_.back() == '\n' || first_error_.back() == ' '))
      first_error_.pop_back();
  }

  bool has_error() const { return !first_error_.empty(); }
  const std::string& first_error() const { return first_error_; }

 private:
  std::string first_error_;
};

}  // namespace softcut::scenes::detail
