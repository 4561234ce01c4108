#pragma once
// VtkErrorObserver: catches the errors and warnings a VTK object reports, so that they become
// InputError (readers) or exceptions (writers) instead of text on the console. VtkOutputCapture:
// silences (and keeps the first error of) what other VTK objects would print meanwhile.
// Internal to softcut::scenes.

#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <string>

namespace softcut::scenes::detail {

// VTK's error text is "ERROR: In <source file>, line <n>\n<class> (<address>): <message>\n\n";
// only <message> means anything to the user of a mesh file.
inline std::string vtk_message_text(const char* raw) {
  std::string text = raw != nullptr ? raw : "unknown VTK error";
  if (text.rfind("ERROR: In ", 0) == 0 || text.rfind("Warning: In ", 0) == 0 ||
      text.rfind("Generic Warning: In ", 0) == 0) {
    const auto line_break = text.find('\n');
    if (line_break != std::string::npos) text.erase(0, line_break + 1);
  }
  if (const auto address = text.find(" (0x"); address != std::string::npos) {
    const auto colon = text.find("): ", address);
    if (colon != std::string::npos && text.find('\n') > colon) text.erase(0, colon + 3);
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '\r'))
    text.pop_back();
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text.empty() ? "unknown VTK error" : text;
}

inline bool is_error_warning(const std::string& text) {
  return text.find("Error") != std::string::npos || text.find("error") != std::string::npos;
}

class VtkErrorObserver : public vtkCommand {
 public:
  static VtkErrorObserver* New() { return new VtkErrorObserver; }

  // Observes errors and warnings of `object` (warnings are kept quiet, not reported).
  void watch(vtkObject* object) {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }

  // An error, or a warning that says it is one: VTK's legacy reader reports data that ends
  // before its declared size as a warning ("Error reading ascii data...").
  void Execute(vtkObject*, unsigned long event, void* call_data) override {
    if (!first_error_.empty()) return;
    const std::string text = vtk_message_text(static_cast<const char*>(call_data));
    if (event == vtkCommand::ErrorEvent || is_error_warning(text)) first_error_ = text;
  }

  bool has_error() const { return !first_error_.empty(); }
  const std::string& first_error() const { return first_error_; }

 private:
  std::string first_error_;
};

// VtkOutputCapture: while alive, every message a VTK object without an observer would print to
// the console (the XML parser's, a data array's, vtkGenericWarningMacro's) is collected here
// instead. VTK 9 also sends the messages of its macros to vtkLogger, which prints to stderr, so
// vtkLogger's stderr output is turned off meanwhile and then set back to the verbosity cutoff
// found (the stderr verbosity itself cannot be queried; nothing in softcut sets any other log
// output, so the two agree). VTK's output window and logger are process-wide, so captures may
// nest but must not overlap from different threads (readers and writers are not called
// concurrently).
class VtkOutputCapture {
 public:
  VtkOutputCapture()
      : previous_(vtkOutputWindow::GetInstance()),
        previous_verbosity_(vtkLogger::GetCurrentVerbosityCutoff()) {
    vtkOutputWindow::SetInstance(window_);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~VtkOutputCapture() {
    vtkLogger::SetStderrVerbosity(previous_verbosity_);
    vtkOutputWindow::SetInstance(previous_);
  }
  VtkOutputCapture(const VtkOutputCapture&) = delete;
  VtkOutputCapture& operator=(const VtkOutputCapture&) = delete;

  // The first error message shown while capturing, or "" (other text is dropped).
  const std::string& first_error() const { return window_->first_error; }

 private:
  class Window : public vtkOutputWindow {
   public:
    static Window* New() {
      auto* window = new Window;
      window->InitializeObjectBase();
      return window;
    }
    void DisplayText(const char*) override {}
    void DisplayErrorText(const char* text) override {
      if (!first_error.empty()) return;
      first_error = vtk_message_text(text);
    }
    void DisplayWarningText(const char* text) override { keep_if_error(text); }
    void DisplayGenericWarningText(const char* text) override { keep_if_error(text); }
    void keep_if_error(const char* text) {
      if (!first_error.empty()) return;
      const std::string message = vtk_message_text(text);
      if (is_error_warning(message)) first_error = message;
    }
    void DisplayDebugText(const char*) override {}
    std::string first_error;
  };

  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkLogger::Verbosity previous_verbosity_;
  vtkNew<Window> window_;
};

}  // namespace softcut::scenes::detail
