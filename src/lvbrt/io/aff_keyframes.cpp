#include "lvbrt/io/aff_keyframes.h"

#include <cmath>

namespace lvbrt {
namespace {

// `n` keys of one channel: a count, then per key its time and what `read_value` reads.
template <class Key, class ReadValue>
std::vector<Key> read_keys(AffCursor& cur, Diagnostics& diag, const std::string& context, std::string_view channel,
                           std::size_t min_keys, std::size_t per_key, ReadValue read_value) {
  const FileLoc loc = cur.loc();
  const std::size_t n = cur.count(context, std::string(channel) + " key count", per_key);
  if (n < min_keys)
    throw InputError(loc, quote_text(context) + ": " + quote_text(channel) + " needs at least " +
                              std::to_string(min_keys) + " keys, got " + std::to_string(n));
  std::vector<Key> keys(n);
  for (std::size_t k = 0; k < n; ++k) {
    const FileLoc key_loc = cur.loc();
    keys[k].time = cur.number(context, "key time");
    read_value(keys[k]);
    if (k > 0 && !(keys[k].time > keys[k - 1].time))
      diag.warn("key-times-not-increasing", key_loc, "repeated or decreasing key times");
  }
  return keys;
}

}  // namespace

Animation read_keyframe_channels(AffCursor& cur, const std::string& name, const FileLoc& loc, Diagnostics& diag) {
  Animation anim;
  anim.name = name;
  anim.loc = loc;
  const std::string ctx = "k " + anim.name;
  const auto tcb = [&](Tcb& t) {
    t.tension = cur.number(ctx, "tension");
    t.continuity = cur.number(ctx, "continuity");
    t.bias = cur.number(ctx, "bias");
  };
  bool seen_visibility = false;
  while (true) {
    const AffToken& t = cur.next(ctx);
    const std::string_view type = t.text;
    const auto once = [&](bool seen) {
      if (seen) cur.fail_at(t, quote_text(ctx) + ": " + quote_text(type) + " given twice");
    };
    if (type == "}") break;
    if (type == "transl" || type == "scale") {
      const bool is_transl = type == "transl";
      once(is_transl ? anim.translation.has_value() : anim.scale.has_value());
      auto keys = read_keys<PositionKey>(cur, diag, ctx, type, 4, 7, [&](PositionKey& k) {
        k.value = cur.vec3(ctx, type == "transl" ? "translation" : "scale");
        tcb(k.tcb);
      });
      (is_transl ? anim.translation : anim.scale).emplace(std::move(keys));
    } else if (type == "rot") {
      once(anim.rotation.has_value());
      auto keys = read_keys<RotationKey>(cur, diag, ctx, type, 4, 8, [&](RotationKey& k) {
        const FileLoc key_loc = cur.loc();
        k.axis = cur.vec3(ctx, "rotation axis");
        k.angle_deg = cur.number(ctx, "rotation angle");
        tcb(k.tcb);
        const double len = length(k.axis);
        if (len == 0 && k.angle_deg != 0)
          throw InputError(key_loc, quote_text(ctx) + ": zero rotation axis with a non-zero angle");
        if (len != 0 && std::abs(len - 1) > 1e-6)
          diag.warn("non-unit-axis", key_loc, "rotation axes not of unit length: normalized");
      });
      anim.rotation.emplace(std::move(keys));
    } else if (type == "visibility") {
      once(seen_visibility);
      seen_visibility = true;
      anim.visibility = read_keys<VisibilityKey>(cur, diag, ctx, type, 1, 2, [&](VisibilityKey& k) {
        const AffToken& f = cur.peek();
        const long flag = cur.integer(ctx, "visibility flag");
        if (flag != 0 && flag != 1)
          cur.fail_at(f, quote_text(ctx) + ": visibility flag must be 0 or 1, found " + std::to_string(flag));
        k.visible = flag == 1;
      });
    } else {
      cur.fail_at(t, quote_text(ctx) + ": unknown key type " + quote_text(type) +
                         " (expected transl, rot, scale or visibility)");
    }
  }
  return anim;
}

}  // namespace lvbrt
