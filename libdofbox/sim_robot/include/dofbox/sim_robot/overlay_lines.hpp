#pragma once
// The keyed lines of a picture's overlay (issue 11): "command: forwards", "payload:
// 0.5 kg", "pose: from encoder readings" in the video (robot_video.hpp) and the live view
// (robot_view_window.hpp). A line keeps the place where its key was first given; giving
// the key again replaces its text. Not thread-safe: each owner guards its own.
#include <string>
#include <utility>
#include <vector>

namespace dofbox {

class OverlayLines {
 public:
  /// Line `key` shows `text` from now on (empty text: shown as "-").
  void set(const std::string& key, const std::string& text);
  /// Appends each line to the overlay's two columns, "\nkey" to `left` and "\ntext" to
  /// `right`, in the order the keys were first given.
  void append_to(std::string& left, std::string& right) const;
  std::size_t size() const { return lines_.size(); }

 private:
  std::vector<std::pair<std::string, std::string>> lines_;
};

}  // namespace dofbox
