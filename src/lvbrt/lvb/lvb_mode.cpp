#include "lvbrt/lvb/lvb_mode.h"

#include "lvbrt/base/error.h"

namespace lvbrt {

LvbMode parse_lvb_mode(const std::string& name) {
  if (name == "off") return LvbMode::kOff;
  if (name == "paper") return LvbMode::kPaper;
  if (name == "exact") return LvbMode::kExact;
  throw InputError("unknown LVB mode '" + name + "' (expected off, paper or exact)");
}

const char* to_string(LvbMode mode) {
  switch (mode) {
    case LvbMode::kOff: return "off";
    case LvbMode::kPaper: return "paper";
    case LvbMode::kExact: return "exact";
  }
  return "?";
}

}  // namespace lvbrt
