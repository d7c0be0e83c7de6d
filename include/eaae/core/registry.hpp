#pragma once
// One registry for what a mission takes by name (selection policies, global and local
// planners): the built-in entries, each one line in its module's registry file, and entries
// registered at run time (a Python policy). After OMPL's planner and policy factories: adding
// one is its class plus one registration line. Thread-safe.
#include <fmt/format.h>

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "eaae/core/error.hpp"

namespace eaae {

template <typename Product, typename... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Product>(Args...)>;
  struct Entry {
    std::string name;
    std::string description;  ///< a line for the help text
    Factory make;
  };

  /// `kind` names the products in messages ("policy", "global planner").
  Registry(std::string kind, std::vector<Entry> builtin)
      : kind_(std::move(kind)), builtin_(std::move(builtin)) {}

  /// A factory of the class `T` made from the arguments (the built-in entries' `make`).
  template <typename T>
  static Factory Of() {
    return [](Args... args) { return std::make_unique<T>(std::forward<Args>(args)...); };
  }

  /// The built-in names, then those registered at run time, in order.
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const Entry& e : builtin_) names.push_back(e.name);
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const Entry& e : registered_) names.push_back(e.name);
    return names;
  }
  /// "name (description), ..." of the built-in entries.
  std::string Help() const {
    std::string s;
    for (const Entry& e : builtin_) {
      s += fmt::format("{}{} ({})", s.empty() ? "" : ", ", e.name, e.description);
    }
    return s;
  }
  /// Registers `make` under `name` (again: replaced). ParameterError for an empty name or a
  /// built-in one.
  void Register(const std::string& name, const std::string& description, Factory make) {
    if (name.empty()) throw ParameterError(fmt::format("a {} needs a name", kind_));
    for (const Entry& e : builtin_) {
      if (name == e.name) {
        throw ParameterError(fmt::format("{} '{}' is built in; give another name", kind_, name));
      }
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    for (Entry& e : registered_) {
      if (e.name == name) {
        e = Entry{name, description, std::move(make)};
        return;
      }
    }
    registered_.push_back(Entry{name, description, std::move(make)});
  }
  /// Drops every entry registered at run time.
  void ClearRegistered() {
    std::vector<Entry> gone;  // destroyed outside the lock (a Python callable takes the GIL)
    const std::lock_guard<std::mutex> lock(mutex_);
    gone.swap(registered_);
  }
  /// The product of that name; ParameterError naming it and the registered names.
  std::unique_ptr<Product> Make(const std::string& name, Args... args) const {
    for (const Entry& e : builtin_) {
      if (name == e.name) return e.make(std::forward<Args>(args)...);
    }
    Factory make;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (const Entry& e : registered_) {
        if (e.name == name) make = e.make;
      }
    }
    if (make) return make(std::forward<Args>(args)...);
    throw ParameterError(
        fmt::format("unknown {} '{}' ({})", kind_, name.substr(0, 40), fmt::join(Names(), ", ")));
  }

 private:
  std::string kind_;
  std::vector<Entry> builtin_;
  mutable std::mutex mutex_;
  std::vector<Entry> registered_;
};

}  // namespace eaae
