#include "heed/scoring/policy.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "heed/scoring/json.h"
#include "heed/scoring/report.h"

namespace heed::scoring {

double UpperMedian(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

std::optional<double> Median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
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

std::string MetricCell(const nlohmann::json& metrics, const std::string& dotted_path,
                       int decimals) {
  const std::optional<double> v = MetricAt(metrics, dotted_path);
  return v ? FormatFixed(*v, decimals) : "-";
}

namespace {

nlohmann::json MedianAt(const std::vector<const nlohmann::json*>& nodes) {
  const nlohmann::json& first = *nodes.front();
  // Numbers: the median of the runs that have one; a null (a metric a run could not produce)
  // is left out, so one missing seed does not hand the aggregate to another seed.
  const bool numeric = std::all_of(nodes.begin(), nodes.end(), [](const nlohmann::json* n) {
    return n->is_number() || n->is_null();
  });
  if (numeric) {
    std::vector<double> values;
    for (const nlohmann::json* n : nodes) {
      if (n->is_number()) values.push_back(n->get<double>());
    }
    const std::optional<double> m = Median(values);
    return m ? nlohmann::json(*m) : nlohmann::json();
  }
  if (first.is_object()) {
    // Every key any run has (a run may lack a section another has).
    std::vector<std::string> keys;
    for (const nlohmann::json* n : nodes) {
      if (!n->is_object()) continue;
      for (const auto& item : n->items()) {
        if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) {
          keys.push_back(item.key());
        }
      }
    }
    nlohmann::json out = nlohmann::json::object();
    for (const std::string& key : keys) {
      std::vector<const nlohmann::json*> children;
      for (const nlohmann::json* n : nodes) {
        if (n->is_object() && n->contains(key)) children.push_back(&(*n)[key]);
      }
      out[key] = MedianAt(children);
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
  return first;
}

void CollectPaths(const nlohmann::json& node, const std::string& prefix,
                  std::vector<std::string>* out) {
  for (const auto& [key, value] : node.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      CollectPaths(value, path, out);
    } else if (value.is_number() || value.is_null()) {
      out->push_back(path);
    }
  }
}

}  // namespace

nlohmann::json MedianOfRuns(const std::vector<nlohmann::json>& runs) {
  if (runs.empty()) throw std::invalid_argument("MedianOfRuns: no runs");
  std::vector<const nlohmann::json*> nodes;
  for (const nlohmann::json& r : runs) nodes.push_back(&r);
  return MedianAt(nodes);
}

OverRuns Summarise(const std::vector<std::optional<double>>& values) {
  OverRuns o;
  o.runs = static_cast<int>(values.size());
  std::vector<double> present;
  for (const std::optional<double>& v : values) {
    if (v) present.push_back(*v);
  }
  o.present = static_cast<int>(present.size());
  o.median = Median(present);
  if (!present.empty()) {
    o.min = *std::min_element(present.begin(), present.end());
    o.max = *std::max_element(present.begin(), present.end());
  }
  return o;
}

void to_json(nlohmann::json& j, const OverRuns& v) {
  const auto opt = [](const std::optional<double>& x) {
    return x ? nlohmann::json(*x) : nlohmann::json();
  };
  j = {{"min", opt(v.min)},
       {"median", opt(v.median)},
       {"max", opt(v.max)},
       {"present", v.present},
       {"runs", v.runs}};
}

std::vector<std::string> NumericPaths(const nlohmann::json& metrics) {
  std::vector<std::string> paths;
  if (metrics.is_object()) CollectPaths(metrics, "", &paths);
  return paths;
}

nlohmann::json SpreadOfRuns(const std::vector<nlohmann::json>& runs) {
  nlohmann::json out = nlohmann::json::object();
  if (runs.empty()) return out;
  for (const std::string& path : NumericPaths(runs.front())) {
    std::vector<std::optional<double>> values;
    for (const nlohmann::json& r : runs) values.push_back(MetricAt(r, path));
    out[path] = Summarise(values);
  }
  return out;
}

std::string ExpectationSpec::Scope() const {
  std::string s;
  const auto add = [&s](const std::string& part) { s += (s.empty() ? "" : ", ") + part; };
  if (person) add("person " + std::to_string(*person));
  if (interval) add("interval " + std::to_string(*interval));
  if (during_s) {
    add(FormatFixed(during_s->first, 2) + "-" + FormatFixed(during_s->second, 2) + " s");
  }
  return s;
}

std::vector<Expectation> CheckExpectations(const std::vector<ExpectationSpec>& expectations,
                                           const std::vector<Measured>& measured,
                                           nlohmann::json* metrics, int* failed) {
  if (measured.size() != expectations.size()) {
    throw std::invalid_argument("CheckExpectations: " + std::to_string(expectations.size()) +
                                " expectations but " + std::to_string(measured.size()) +
                                " measured values");
  }
  *failed = 0;
  std::vector<Expectation> checked;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < expectations.size(); ++i) {
    const ExpectationSpec& e = expectations[i];
    const Measured& m = measured[i];
    // A report-only check may have no threshold: then it is only measured and shown.
    Expectation x;
    if (e.report_only && e.comparison.empty()) {
      x.name = e.where;
      x.metric = e.metric;
      x.value = m.median;
    } else {
      x = MakeExpectation(e.where, e.metric, e.comparison, e.threshold, m.median);
    }
    x.scope = e.Scope();
    x.known_failure = e.known_failure;
    x.report_only = e.report_only;
    if (m.runs > 1) {
      x.present = m.present;
      x.runs = m.runs;
    }
    if (x.Fails()) ++*failed;
    checked.push_back(x);
    nlohmann::json j = x;
    if (m.runs > 1) j["over_seeds"] = m;
    list.push_back(j);
  }
  (*metrics)["expectations"] = list;
  (*metrics)["pass"] = *failed == 0;
  return checked;
}

std::vector<Expectation> CheckExpectations(const std::vector<ExpectationSpec>& expectations,
                                           nlohmann::json* metrics, int* failed) {
  std::vector<Measured> measured;
  for (const ExpectationSpec& e : expectations) {
    measured.push_back(Summarise({MetricAt(*metrics, e.metric)}));
  }
  return CheckExpectations(expectations, measured, metrics, failed);
}

}  // namespace heed::scoring
