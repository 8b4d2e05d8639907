#pragma once
// A small file picker drawn with ImGui (no dialog library is packaged for ImGui): a path field
// and the folder's entries, filtered by extension.
#include <string>
#include <vector>

namespace strata::editor {

class FileBrowser {
 public:
  // Opens the modal on the next draw; `start` is a file or folder. With `folders`, the folder
  // shown can itself be chosen (a DICOM series).
  void open(const std::string& title, const std::string& start, std::vector<std::string> extensions,
            bool forSaving = false, bool folders = false);
  // Call every frame. True on the frame the user confirmed a path, which lands in `chosen`.
  bool draw(std::string& chosen);

 private:
  void list(const std::string& dir);
  std::string title_, folder_, name_;
  std::vector<std::string> extensions_, entries_;
  bool forSaving_ = false, folders_ = false, pending_ = false;
};

}  // namespace strata::editor
