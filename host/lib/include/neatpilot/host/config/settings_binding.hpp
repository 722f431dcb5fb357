// Plain fields read from the settings table by member pointer, one line a key: the *From
// functions apply these tables instead of copying values key by key, and a test checks that every
// table key is read somewhere and that each bound field's own default is the table's.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "neatpilot/host/config/config.hpp"

namespace host {

template <class S>
struct FieldBinding {
  constexpr FieldBinding(std::string_view k, double S::*m) : key(k), real(m) {}
  constexpr FieldBinding(std::string_view k, int S::*m) : key(k), integer(m) {}
  constexpr FieldBinding(std::string_view k, bool S::*m) : key(k), flag(m) {}
  std::string_view key;
  double S::*real = nullptr;  // one of the three is set
  int S::*integer = nullptr;
  bool S::*flag = nullptr;
};

/// Sets each bound field of `out` from `c`.
template <class S>
void bindFields(const Config& c, std::span<const FieldBinding<S>> bindings, S& out) {
  for (const auto& b : bindings) {
    if (b.real) out.*b.real = c.getDouble(b.key);
    if (b.integer) out.*b.integer = c.getInt(b.key);
    if (b.flag) out.*b.flag = c.getBool(b.key);
  }
}

/// A bound key with the default its struct gives the field (a bool as 0 or 1).
struct BoundDefault {
  std::string_view key;
  double struct_default;
};

template <class S>
void appendBoundDefaults(std::span<const FieldBinding<S>> bindings,
                         std::vector<BoundDefault>& out) {
  static const S defaults{};  // static: gcc 12 misreads a local one as uninitialised
  for (const auto& b : bindings) {
    const double v = b.real      ? defaults.*b.real
                     : b.integer ? static_cast<double>(defaults.*b.integer)
                                 : (defaults.*b.flag ? 1.0 : 0.0);
    out.push_back({b.key, v});
  }
}

/// Every field binding neatpilot reads settings with, with the structs' defaults.
std::vector<BoundDefault> allBoundDefaults();

}  // namespace host
