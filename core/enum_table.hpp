#pragma once
// One table per enum of the settings: its values and their names in the config, used by the
// parser (the choices it accepts and its message), by the name shown in logs and stats, and by the
// tests (every value round-trips). A table is written once, beside its enum.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.hpp"

namespace cl {

template <class E, std::size_t N>
class EnumTable {
 public:
  struct Entry {
    E value;
    std::string_view name;
  };

  // `what` names the setting in messages ("AO method", "compositing strategy").
  constexpr EnumTable(std::string_view what, std::array<Entry, N> entries)
      : what_(what), entries_(entries) {}

  [[nodiscard]] constexpr const std::array<Entry, N>& entries() const { return entries_; }
  [[nodiscard]] constexpr std::string_view what() const { return what_; }

  // The value's name; a value outside the table is a programmer error.
  [[nodiscard]] std::string name(E value) const {
    for (const Entry& e : entries_)
      if (e.value == value) return std::string(e.name);
    throw InternalError("no name for a value of the " + std::string(what_) + " enum");
  }

  [[nodiscard]] constexpr std::optional<E> find(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return e.value;
    return std::nullopt;
  }

  // The value named `name`; an unknown name is bad input (a user's typo), with the choices.
  [[nodiscard]] E parse(std::string_view name) const {
    if (const std::optional<E> v = find(name)) return *v;
    throw InputError("unknown " + std::string(what_) + " '" + std::string(name) +
                     "': expected one of " + quotedList());
  }

  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) out.emplace_back(e.name);
    return out;
  }

  // "'a', 'b', 'c'"
  [[nodiscard]] std::string quotedList() const {
    std::string list;
    for (const Entry& e : entries_)
      list += (list.empty() ? "'" : ", '") + std::string(e.name) + "'";
    return list;
  }

 private:
  std::string_view what_;
  std::array<Entry, N> entries_;
};

}  // namespace cl
