#include "lvbrt/base/diagnostics.h"

#include <algorithm>
#include <ostream>

namespace lvbrt {

void Diagnostics::warn(std::string_view kind, const FileLoc& where, std::string message) {
  auto it = std::find_if(warnings_.begin(), warnings_.end(),
                         [&](const Warning& w) { return w.kind == kind; });
  if (it != warnings_.end()) {
    ++it->count;
    return;
  }
  warnings_.push_back(Warning{std::string(kind), where, std::move(message), 1});
}

std::size_t Diagnostics::count(std::string_view kind) const {
  for (const Warning& w : warnings_)
    if (w.kind == kind) return w.count;
  return 0;
}

void Diagnostics::print(std::ostream& out) const {
  for (const Warning& w : warnings_) {
    if (!w.first.file.empty()) out << w.first.str() << ": ";
    out << "warning: " << w.message;
    if (w.count > 1) out << " (" << w.count << " times)";
    out << '\n';
  }
}

}  // namespace lvbrt
