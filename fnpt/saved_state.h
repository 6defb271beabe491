// What a checkpoint holds of the FNPT tank and its breaking monitor, by name (NumericalWaveTank::
// checkpoint, BreakingMonitor::save): arrays of doubles, scalars (integers stored as doubles,
// exact) and texts. Plain header (no deal.II).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hyflume::fnpt {

struct SavedState
{
  std::vector<std::pair<std::string, std::vector<double>>> arrays;
  std::vector<std::pair<std::string, double>> scalars;
  std::vector<std::pair<std::string, std::string>> texts;

  /// The entry of that name; throws std::invalid_argument naming it if the state has none.
  const std::vector<double> &array(const std::string &name) const { return find(arrays, name, "array"); }
  double scalar(const std::string &name) const { return find(scalars, name, "value"); }
  const std::string &text(const std::string &name) const { return find(texts, name, "text"); }

private:
  template <class T>
  static const T &find(const std::vector<std::pair<std::string, T>> &list, const std::string &name, const char *what)
  {
    for (const auto &[n, v] : list)
      if (n == name) return v;
    throw std::invalid_argument(std::string("the checkpoint has no ") + what + " '" + name + "'");
  }
};

} // namespace hyflume::fnpt
