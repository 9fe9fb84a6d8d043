#include "heed/scoring/policy.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "heed/scoring/json.h"

namespace heed::scoring {

double UpperMedian(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

std::optional<double> MetricAt(const nlohmann::json& metrics, const std::string& dotted_path) {
  const nlohmann::json* node = &metrics;
  std::stringstream path(dotted_path);
  for (std::string key; std::getline(path, key, '.');) {
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
  }
  if (node->is_boolean()) return node->get<bool>() ? 1.0 : 0.0;
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

namespace {

nlohmann::json MedianAt(const std::vector<const nlohmann::json*>& nodes) {
  const nlohmann::json& first = *nodes.front();
  if (first.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : first.items()) {
      std::vector<const nlohmann::json*> children;
      for (const nlohmann::json* n : nodes) {
        if (n->is_object() && n->contains(key)) children.push_back(&(*n)[key]);
      }
      out[key] = children.size() == nodes.size() ? MedianAt(children) : value;
    }
    return out;
  }
  if (first.is_array()) {
    for (const nlohmann::json* n : nodes) {
      if (!n->is_array() || n->size() != first.size()) return first;
    }
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < first.size(); ++i) {
      std::vector<const nlohmann::json*> children;
      for (const nlohmann::json* n : nodes) children.push_back(&(*n)[i]);
      out.push_back(MedianAt(children));
    }
    return out;
  }
  if (first.is_number()) {
    std::vector<double> values;
    for (const nlohmann::json* n : nodes) {
      if (!n->is_number()) return first;
      values.push_back(n->get<double>());
    }
    return UpperMedian(values);
  }
  return first;
}

}  // namespace

nlohmann::json MedianOfRuns(const std::vector<nlohmann::json>& runs) {
  if (runs.empty()) throw std::invalid_argument("MedianOfRuns: no runs");
  std::vector<const nlohmann::json*> nodes;
  for (const nlohmann::json& r : runs) nodes.push_back(&r);
  return MedianAt(nodes);
}

std::vector<Expectation> CheckExpectations(const std::vector<ExpectationSpec>& expectations,
                                           nlohmann::json* metrics, int* failed) {
  *failed = 0;
  std::vector<Expectation> checked;
  nlohmann::json list = nlohmann::json::array();
  for (const ExpectationSpec& e : expectations) {
    const std::optional<double> value = MetricAt(*metrics, e.metric);
    Expectation x = MakeExpectation(
        e.known_failure.empty() ? e.where : e.where + " (known failure: " + e.known_failure + ")",
        e.metric, e.comparison, e.threshold, value);
    if (!x.pass && e.known_failure.empty()) ++*failed;
    checked.push_back(x);
    nlohmann::json j = x;
    j["known_failure"] = e.known_failure;
    list.push_back(j);
  }
  (*metrics)["expectations"] = list;
  (*metrics)["pass"] = *failed == 0;
  return checked;
}

}  // namespace heed::scoring
