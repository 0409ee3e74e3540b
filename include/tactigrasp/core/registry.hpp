#pragma once
// Registry<T>: entries looked up by name (planners, quality measures). It is an explicit
// object: a library call takes the registry it looks names up in, the built-in one by
// default, and a caller extends a copy with entries of its own. No global table.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tactigrasp/core/error.hpp"

namespace tg {

template <typename T>
class Registry {
 public:
  /// `what` names an entry in messages: "algorithm", "quality measure".
  explicit Registry(std::string what) : what_(std::move(what)) {}

  /// Adds `item` as `name`; throws tg::Error if the name is empty or already taken.
  void add(const std::string& name, T item) {
    if (name.empty()) throw Error(what_ + " registry: an entry needs a name");
    if (!items_.emplace(name, std::move(item)).second)
      throw Error(what_ + " registry: '" + name + "' is already registered");
  }

  bool contains(const std::string& name) const { return items_.count(name) > 0; }

  /// The entry `name`; otherwise throws tg::Error
  /// "FIELD: unknown WHAT 'name' (registered: a, b, ...)".
  const T& get(const std::string& name, const std::string& field) const {
    const auto it = items_.find(name);
    if (it == items_.end()) {
      std::string known;
      for (const auto& [n, item] : items_) known += (known.empty() ? "" : ", ") + n;
      throw Error(field + ": unknown " + what_ + " '" + name + "' (registered: " + known + ")");
    }
    return it->second;
  }

  /// The registered names, sorted.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [n, item] : items_) out.push_back(n);
    return out;
  }

 private:
  std::string what_;
  std::map<std::string, T> items_;
};

}  // namespace tg
