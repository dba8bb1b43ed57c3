// animopt compare: the world-space error between two documents, from any tool.
// Other tools reorder and rename nodes, so nodes are matched by unique name, then
// by skin joint order, then by their place in the hierarchy.
#include <nlohmann/json.hpp>

#include <cinttypes>
#include <cstdio>
#include <algorithm>
#include <map>

#include "animopt/compare.h"
#include "animopt/world.h"

namespace animopt {
namespace {

using Json = nlohmann::ordered_json;


std::map<std::string, int> uniqueNames(const gltf::Document& doc) {
  std::map<std::string, int> index;
  std::map<std::string, int> count;
  for (size_t n = 0; n < doc.nodes().size(); ++n) {
    const std::string& name = doc.nodes()[n].name;
    if (name.empty()) continue;
    index[name] = int(n);
    ++count[name];
  }
  for (const auto& [name, c] : count)
    if (c > 1) index.erase(name);
  return index;
}

std::vector<int> matchNodes(const gltf::Document& first, const gltf::Document& second) {
  const size_t n1 = first.nodes().size(), n2 = second.nodes().size();
  std::vector<int> map(n1, -1);
  std::vector<uint8_t> taken(n2, 0);
  auto bind = [&](size_t a, int b) {
    if (b < 0 || size_t(b) >= n2 || map[a] >= 0 || taken[size_t(b)]) return;
    map[a] = b;
    taken[size_t(b)] = 1;
  };
  const std::map<std::string, int> names1 = uniqueNames(first), names2 = uniqueNames(second);
  for (const auto& [name, a] : names1) {
    auto it = names2.find(name);
    if (it != names2.end()) bind(size_t(a), it->second);
  }
  for (size_t s = 0; s < first.skins().size() && s < second.skins().size(); ++s) {
    const auto& j1 = first.skins()[s].joints;
    const auto& j2 = second.skins()[s].joints;
    if (j1.size() != j2.size()) continue;
    for (size_t j = 0; j < j1.size(); ++j) bind(size_t(j1[j]), j2[j]);
  }
  // Hierarchy: roots in order, then children by position under matched parents.
  std::vector<int> roots1, roots2;
  for (size_t n = 0; n < n1; ++n)
    if (first.nodes()[n].parent < 0) roots1.push_back(int(n));
  for (size_t n = 0; n < n2; ++n)
    if (second.nodes()[n].parent < 0) roots2.push_back(int(n));
  std::vector<int> queue;
  for (size_t r = 0; r < roots1.size(); ++r) {
    if (r < roots2.size()) bind(size_t(roots1[r]), roots2[r]);
    queue.push_back(roots1[r]);
  }
  for (size_t i = 0; i < queue.size(); ++i) {
    const int a = queue[i];
    const auto& c1 = first.nodes()[size_t(a)].children;
    for (size_t c = 0; c < c1.size(); ++c) {
      if (map[size_t(a)] >= 0) {
        const auto& c2 = second.nodes()[size_t(map[size_t(a)])].children;
        if (c < c2.size()) bind(size_t(c1[c]), c2[c]);
      }
      queue.push_back(c1[c]);
    }
  }
  return map;
}

std::string nodeLabel(const gltf::Document& doc, int node) {
  if (node < 0) return "-";
  const std::string& name = doc.nodes()[size_t(node)].name;
  return name.empty() ? "node " + std::to_string(node) : "node " + std::to_string(node) + " '" + name + "'";
}


}  // namespace

CompareReport compareDocuments(const gltf::Document& first, const gltf::Document& second,
                               const CompareOptions& options) {
  CompareReport report;
  report.first = first.path();
  report.second = second.path();
  report.reference_size = first.referenceSize();
  report.max_error = toModelUnits(options.max_error, first.referenceSize());
  report.shell_distance = toModelUnits(options.shell_distance, first.referenceSize());
  for (const gltf::Node& node : first.nodes()) report.node_names.push_back(node.name);
  const Skeleton s1 = gltf::skeletonOf(first), s2 = gltf::skeletonOf(second);
  const std::vector<int> map = matchNodes(first, second);
  WorldErrorOptions world_options;
  world_options.threads = 0;  // one per core: the result is the same
  world_options.shell_distance = report.shell_distance;

  std::map<std::string, size_t> second_by_name;
  for (size_t a = 0; a < second.animations().size(); ++a)
    if (!second.animations()[a].name.empty()) second_by_name.emplace(second.animations()[a].name, a);
  std::vector<uint8_t> unmatched_reported(first.nodes().size(), 0);
  for (size_t a = 0; a < first.animations().size(); ++a) {
    CompareAnimation row;
    row.index = uint32_t(a);
    row.name = first.animations()[a].name;
    size_t b = a;
    if (auto it = second_by_name.find(row.name); !row.name.empty() && it != second_by_name.end()) b = it->second;
    const std::vector<ChannelRef> c1 = gltf::channelsOf(first, a);
    const std::vector<ChannelRef> c2 = b < second.animations().size() ? gltf::channelsOf(second, b) : std::vector<ChannelRef>();
    for (const ChannelRef& c : c1) {
      const int m = map[size_t(c.node)];
      bool found = false;
      for (const ChannelRef& d : c2) found = found || (d.node == m && d.path == c.path);
      if (!found) row.missing_channels.push_back(nodeLabel(first, c.node) + " " + pathName(c.path));
      if (m < 0 && !unmatched_reported[size_t(c.node)]) {
        unmatched_reported[size_t(c.node)] = 1;
        report.unmatched_nodes.push_back(nodeLabel(first, c.node));
      }
    }
    const WorldError error = measureWorldError(s1, c1, s2, c2, map, world_options);
    row.world.present = true;
    row.world.max_error = error.max_error;
    row.world.rms_error = error.rms_error;
    row.world.p99_error = error.p99_error;
    row.world.node = error.worst.node;
    if (error.worst.node >= 0) row.world.node_name = first.nodes()[size_t(error.worst.node)].name;
    row.world.axis = error.worst.axis;
    row.world.time = error.worst.time;
    row.node_max_error = error.node_max_error;
    if (error.max_error > report.max_error) report.within = false;
    report.animations.push_back(std::move(row));
  }
  if (!report.unmatched_nodes.empty()) report.within = false;
  return report;
}

std::string compareText(const CompareReport& r) {
  std::string out;
  char line[1024];
  std::snprintf(line, sizeof line, "%s vs %s: reference size %.6g, bound %.6g (shell %.6g): %s\n", r.first.c_str(),
                r.second.c_str(), r.reference_size, r.max_error, r.shell_distance, r.within ? "within" : "ABOVE");
  out += line;
  for (const CompareAnimation& a : r.animations) {
    const std::string label = a.name.empty() ? "animation " + std::to_string(a.index)
                                             : "animation " + std::to_string(a.index) + " '" + a.name + "'";
    std::snprintf(line, sizeof line, "  %s: max %.6g (%.4g%%), rms %.6g, p99 %.6g; worst at %s%s%s, %s, t=%.4f s\n",
                  label.c_str(), a.world.max_error, 100.0 * a.world.max_error / r.reference_size, a.world.rms_error,
                  a.world.p99_error, a.world.node >= 0 ? ("node " + std::to_string(a.world.node)).c_str() : "-",
                  a.world.node_name.empty() ? "" : " ", a.world.node_name.empty() ? "" : ("'" + a.world.node_name + "'").c_str(),
                  errorSiteName(a.world.axis), a.world.time);
    out += line;
    for (const std::string& missing : a.missing_channels) out += "    missing in the second: " + missing + "\n";
  }
  for (const std::string& node : r.unmatched_nodes) out += "  unmatched: " + node + " has no counterpart\n";
  return out;
}

std::string compareJson(const CompareReport& r) {
  Json j;
  j["schema"] = "animopt-compare";
  j["version"] = 1;
  j["first"] = r.first;
  j["second"] = r.second;
  j["reference_size"] = r.reference_size;
  j["max_error"] = r.max_error;
  j["shell_distance"] = r.shell_distance;
  j["within"] = r.within;
  Json animations = Json::array();
  for (const CompareAnimation& a : r.animations) {
    // The nodes that moved apart, largest error first (ties by index).
    std::vector<size_t> moved;
    for (size_t n = 0; n < a.node_max_error.size(); ++n)
      if (a.node_max_error[n] > 0) moved.push_back(n);
    std::stable_sort(moved.begin(), moved.end(),
                     [&](size_t x, size_t y) { return a.node_max_error[x] > a.node_max_error[y]; });
    Json nodes = Json::array();
    for (size_t n : moved)
      nodes.push_back({{"node", n}, {"node_name", n < r.node_names.size() ? r.node_names[n] : std::string()},
                       {"max_error", a.node_max_error[n]}});
    animations.push_back({{"index", a.index}, {"name", a.name}, {"max_error", a.world.max_error},
                          {"rms_error", a.world.rms_error}, {"p99_error", a.world.p99_error},
                          {"worst", {{"node", a.world.node}, {"node_name", a.world.node_name},
                                     {"point", errorSiteName(a.world.axis)}, {"time", a.world.time}}},
                          {"missing_channels", a.missing_channels}, {"nodes", std::move(nodes)}});
  }
  j["animations"] = std::move(animations);
  j["unmatched_nodes"] = r.unmatched_nodes;
  return j.dump(2) + "\n";
}

}  // namespace animopt
