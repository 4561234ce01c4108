#pragma once
// A thread-safe table of factories by name, the mechanism behind make_linear_solver and
// make_integrator ("a new solver is one class and one registry line"). Internal to softcut::fem.

#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace softcut::fem::detail {

template <class Factory>
class NamedFactoryRegistry {
 public:
  // `kind` names what the factories make, for messages ("solver", "integrator").
  NamedFactoryRegistry(std::string kind, std::map<std::string, Factory, std::less<>> built_in)
      : kind_(std::move(kind)), factories_(std::move(built_in)) {}

  // The factory for `name`; std::invalid_argument naming the known ones, prefixed by `caller`.
  Factory find(std::string_view name, std::string_view caller) const {
    {
      const std::lock_guard lock(mutex_);
      if (const auto found = factories_.find(name); found != factories_.end()) return found->second;
    }
    std::string known;
    for (const std::string& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument(std::string(caller) + ": unknown " + kind_ + " '" + std::string(name) +
                                "' (known: " + known + ")");
  }

  // Adds or replaces a factory; std::invalid_argument for an empty one.
  void add(const std::string& name, Factory factory, std::string_view caller) {
    if (!factory) throw std::invalid_argument(std::string(caller) + ": empty factory for " + name);
    const std::lock_guard lock(mutex_);
    factories_[name] = std::move(factory);
  }

  std::vector<std::string> names() const {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> list;
    for (const auto& entry : factories_) list.push_back(entry.first);
    return list;
  }

 private:
  std::string kind_;
  mutable std::mutex mutex_;
  std::map<std::string, Factory, std::less<>> factories_;
};

}  // namespace softcut::fem::detail
