#include "dofbox/sim_robot/overlay_lines.hpp"

namespace dofbox {

void OverlayLines::set(const std::string& key, const std::string& text) {
  for (auto& [k, t] : lines_) {
    if (k == key) {
      t = text;
      return;
    }
  }
  lines_.emplace_back(key, text);
}

void OverlayLines::append_to(std::string& left, std::string& right) const {
  for (const auto& [key, text] : lines_) {
    left += "\n" + key;
    right += "\n" + (text.empty() ? std::string("-") : text);
  }
}

}  // namespace dofbox
