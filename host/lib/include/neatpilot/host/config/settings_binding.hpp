// Settings declared beside the struct field they fill: key, member, range, unit and help in one
// row, the default the struct's own (S{}), so that the settings table cannot disagree with what
// the code starts from. The *From functions fill their structs from the same rows; the table
// (settings_table.cpp) is assembled from every file's rows and the few settings read one by one.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/sim/frames.hpp"

namespace host {

template <class S>
struct FieldSetting {
  /// A number in [lo, hi].
  constexpr FieldSetting(std::string_view k, double S::*m, double lo, double hi, std::string_view u,
                         std::string_view h)
      : key(k), real(m), min(lo), max(hi), unit(u), help(h) {}
  constexpr FieldSetting(std::string_view k, int S::*m, double lo, double hi, std::string_view u,
                         std::string_view h)
      : key(k), integer(m), min(lo), max(hi), unit(u), help(h) {}
  constexpr FieldSetting(std::string_view k, bool S::*m, std::string_view h)
      : key(k), flag(m), help(h) {}
  /// One component (0: x, 1: y, 2: z) of a vector, a number in [lo, hi].
  constexpr FieldSetting(std::string_view k, sim::Vec3 S::*m, int component, double lo, double hi,
                         std::string_view u, std::string_view h)
      : key(k), vector(m), axis(component), min(lo), max(hi), unit(u), help(h) {}

  /// The same with another default for users than the struct's: where a library below host/
  /// keeps its own on purpose (sim's ImuSpec{} is an ideal sensor).
  constexpr FieldSetting withDefault(std::string_view text) const {
    auto copy = *this;
    copy.users_default = text;
    return copy;
  }

  std::string_view key;
  double S::*real = nullptr;  // one of the four is set
  int S::*integer = nullptr;
  bool S::*flag = nullptr;
  sim::Vec3 S::*vector = nullptr;
  int axis = 0;
  double min = 0;
  double max = 0;
  std::string_view unit;
  std::string_view help;
  std::string_view users_default;  // empty: the struct's
};

/// Sets each declared field of `out` from `c`.
template <class S>
void bindFields(const Config& c, std::span<const FieldSetting<S>> fields, S& out) {
  for (const auto& f : fields) {
    if (f.real) out.*f.real = c.getDouble(f.key);
    if (f.integer) out.*f.integer = c.getInt(f.key);
    if (f.flag) out.*f.flag = c.getBool(f.key);
    if (f.vector) (out.*f.vector)[f.axis] = c.getDouble(f.key);
  }
}

/// The table's rows for `fields`, each default taken from S{}.
template <class S>
void appendFieldSettings(std::span<const FieldSetting<S>> fields, std::vector<SettingSpec>& out) {
  static const S defaults{};  // static: gcc 12 misreads a local one as uninitialised
  for (const auto& f : fields) {
    SettingSpec s;
    s.key = f.key;
    s.min = f.min;
    s.max = f.max;
    s.unit = f.unit;
    s.help = f.help;
    if (f.real) {
      s.type = SettingType::Double;
      s.field_default = shortestText(defaults.*f.real);
    } else if (f.vector) {
      s.type = SettingType::Double;
      s.field_default = shortestText((defaults.*f.vector)[f.axis]);
    } else if (f.integer) {
      s.type = SettingType::Int;
      s.field_default = std::to_string(defaults.*f.integer);
    } else {
      s.type = SettingType::Bool;
      s.field_default = defaults.*f.flag ? "true" : "false";
    }
    s.default_value = f.users_default.empty() ? s.field_default : std::string(f.users_default);
    out.push_back(std::move(s));
  }
}

}  // namespace host
