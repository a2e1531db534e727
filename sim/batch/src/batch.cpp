#include "saflip/sim/batch/batch.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "saflip/config/yaml_reader.hpp"
#include "saflip/sim/report/svg.hpp"
#include "saflip/sim/run/sim_runner.hpp"

namespace saflip::sim::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool good_name(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
}

// `over` merged into `base`: maps key by key, anything else replaced.
YAML::Node merged(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) {
    return YAML::Clone(over);
  }
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key] ? merged(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

bool read_text(const std::string& path, std::string& out, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = path + ": cannot open";
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

bool write_text(const fs::path& path, const std::string& text, std::string& error) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) {
    error = path.string() + ": cannot write";
    return false;
  }
  return true;
}

bool parse_spec(const YAML::Node& root, const std::string& path, Spec& out, std::string& error) {
  const auto fail = [&](const std::string& key, const std::string& what) {
    error = path + ": '" + key + "': " + what;
    return false;
  };
  if (!root.IsMap()) {
    return fail("(document)", "expected a map with version, name, seeds, scenarios");
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "version" && key != "name" && key != "seeds" && key != "scenarios") {
      return fail(key, "unknown key (expected version, name, seeds, scenarios)");
    }
  }
  if (!root["version"] || root["version"].as<std::string>() != "1") {
    return fail("version", "expected 1");
  }
  out.name = root["name"] ? root["name"].as<std::string>() : "";
  if (!good_name(out.name)) {
    return fail("name", "expected letters, digits, '-' or '_' (1 to 64)");
  }
  if (root["seeds"]) {
    int seeds = 0;
    if (!YAML::convert<int>::decode(root["seeds"], seeds) || seeds < 1 || seeds > 10'000) {
      return fail("seeds", "expected an integer in [1, 10000]");
    }
    out.seeds = seeds;
  }
  const YAML::Node list = root["scenarios"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    return fail("scenarios", "expected a non-empty list");
  }
  const fs::path dir = fs::path(path).parent_path();
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string at = "scenarios[" + std::to_string(i) + "]";
    if (!n.IsMap()) {
      return fail(at, "expected a map with name, description, mission, set");
    }
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (key != "name" && key != "description" && key != "mission" && key != "set") {
        return fail(at + "." + key, "unknown key (expected name, description, mission, set)");
      }
    }
    Scenario s;
    s.name = n["name"] ? n["name"].as<std::string>() : "";
    if (!good_name(s.name) || !names.insert(s.name).second) {
      return fail(at + ".name", "expected a unique name of letters, digits, '-' or '_'");
    }
    s.description = n["description"] ? n["description"].as<std::string>() : "";
    if (!n["mission"] || !n["mission"].IsScalar()) {
      return fail(at + ".mission", "expected the path of a mission file");
    }
    const fs::path mission_path = dir / n["mission"].as<std::string>();
    std::string text;
    if (!read_text(mission_path.string(), text, error)) {
      error = path + ": '" + at + ".mission': " + error;
      return false;
    }
    YAML::Node doc = YAML::Load(text);
    if (n["set"]) {
      if (!n["set"].IsMap()) {
        return fail(at + ".set", "expected a map of mission keys");
      }
      doc = merged(doc, n["set"]);
    }
    doc["name"] = s.name;
    YAML::Emitter emit;
    emit << doc;
    s.yaml = emit.c_str();
    s.base_dir = mission_path.parent_path().string();
    s.source = path + ": " + at + " (" + mission_path.string() + ")";
    SimMission check;
    if (!parse_sim_mission(s.yaml, s.source, s.base_dir, check, error)) {
      return false;
    }
    out.scenarios.push_back(std::move(s));
  }
  return true;
}

double num(const json& j) {
  return j.is_number() ? j.get<double>() : std::nan("");
}

std::string csv_cell(const json& v) {
  if (v.is_null()) {
    return "";
  }
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") != std::string::npos) {
      std::string q = "\"";
      for (const char c : s) {
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
      }
      return q + "\"";
    }
    return s;
  }
  return v.dump();
}

// Flattens a row for the CSV: nested metric objects become "a.b" columns.
void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, json>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, key, out);
    } else if (it->is_array()) {
      std::string joined;
      for (const json& e : *it) {
        joined += (joined.empty() ? "" : "; ") + (e.is_string() ? e.get<std::string>() : e.dump());
      }
      out.emplace_back(key, joined);
    } else {
      out.emplace_back(key, *it);
    }
  }
}

// How far a run is from passing, for "worst runs": failed bars first, then the worst margins.
double badness(const json& row) {
  const json& m = row["metrics"];
  double b = 10.0 * static_cast<double>(row["failures"].size());
  if (m.is_object()) {
    const double vde = num(m["viewing_distance_error_m"]["p95"]);
    const double cov = num(m["coverage"]);
    b += std::isfinite(vde) ? vde / 1.5 : 1.0;
    b += std::isfinite(cov) ? (1.0 - cov) * 10.0 : 1.0;
  }
  return b;
}

std::string summary_html(const std::string& name, const json& rows) {
  struct Tally {
    int runs = 0;
    int pass = 0;
    std::string description;
    std::map<std::string, int> why;
  };
  std::map<std::string, Tally> by;
  for (const json& r : rows) {
    Tally& t = by[r["scenario"].get<std::string>()];
    ++t.runs;
    t.pass += r["pass"].get<bool>() ? 1 : 0;
    t.description = r.value("description", "");
    for (const json& f : r["failures"]) {
      const std::string s = f.get<std::string>();
      ++t.why[s.substr(0, s.find(" ("))];
    }
  }
  int total = 0;
  int passed = 0;
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset=\"utf-8\"><title>saflip batch " << svg::escape(name)
    << "</title><style>body{font-family:sans-serif}td,th{padding:2px 8px;border-bottom:1px solid #ddd}"
       ".fail{color:#b00}</style></head><body><h1>saflip sim batch: "
    << svg::escape(name) << "</h1><h2>Pass rate per scenario</h2><table><tr><th>scenario</th><th>what</th><th>runs</th>"
    << "<th>pass</th><th>rate</th><th>failed bars (runs)</th></tr>";
  for (const auto& [scenario, t] : by) {
    total += t.runs;
    passed += t.pass;
    std::string why;
    for (const auto& [w, n] : t.why) {
      why += (why.empty() ? "" : "; ") + w + " (" + std::to_string(n) + ")";
    }
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.0f %%", 100.0 * t.pass / std::max(t.runs, 1));
    h << "<tr><td>" << svg::escape(scenario) << "</td><td>" << svg::escape(t.description) << "</td><td>" << t.runs
      << "</td><td>" << t.pass << "</td><td>" << rate << "</td><td class=\"fail\">" << svg::escape(why) << "</td></tr>";
  }
  char all[64];
  std::snprintf(all, sizeof all, "%d of %d runs pass (%.1f %%)", passed, total, 100.0 * passed / std::max(total, 1));
  h << "</table><p><b>" << all << "</b></p><h2>Worst runs</h2><table><tr><th>run</th><th>failures</th></tr>";
  std::vector<const json*> order;
  for (const json& r : rows) {
    order.push_back(&r);
  }
  std::stable_sort(order.begin(), order.end(), [](const json* a, const json* b) { return badness(*a) > badness(*b); });
  for (std::size_t i = 0; i < order.size() && i < 20; ++i) {
    const json& r = *order[i];
    std::string why;
    for (const json& f : r["failures"]) {
      why += (why.empty() ? "" : "; ") + f.get<std::string>();
    }
    const std::string run = r["scenario"].get<std::string>() + " seed " + std::to_string(r["seed"].get<int>());
    const std::string report = r.value("report", "");
    h << "<tr><td>"
      << (report.empty() ? svg::escape(run) : "<a href=\"" + svg::escape(report) + "\">" + svg::escape(run) + "</a>")
      << "</td><td class=\"fail\">" << svg::escape(why.empty() ? "passes" : why) << "</td></tr>";
  }
  h << "</table><p>Every row with every metric: <a href=\"batch.csv\">batch.csv</a>, "
       "<a href=\"batch.json\">batch.json</a>.</p></body></html>\n";
  return h.str();
}

}  // namespace

bool load_spec(const std::string& path, Spec& out, std::string& error) {
  out = Spec{};
  return config::detail::catching_yaml_errors(path, error, [&] {
    std::string text;
    if (!read_text(path, text, error)) {
      return false;
    }
    return parse_spec(YAML::Load(text), path, out, error);
  });
}

bool parse_shard(const std::string& text, Shard& out) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) {
    return false;
  }
  const std::string a = text.substr(0, slash);
  const std::string b = text.substr(slash + 1);
  const auto digits = [](const std::string& s) {
    return s.size() <= 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(a) || !digits(b)) {
    return false;
  }
  const int i = std::stoi(a);
  const int n = std::stoi(b);
  if (n < 1 || i < 1 || i > n) {
    return false;
  }
  out = Shard{i - 1, n};
  return true;
}

bool make_run_mission(const Scenario& s, int seed, SimMission& out, std::string& error) {
  if (!parse_sim_mission(s.yaml, s.source, s.base_dir, out, error)) {
    return false;
  }
  const auto k = static_cast<std::uint64_t>(seed);
  out.name = s.name + "-s" + std::to_string(seed);
  out.vehicle.wind.seed = 1000 * k + 1;   // wind and gusts
  out.vehicle.noise.seed = 1000 * k + 2;  // pose-estimate noise
  out.sim.seed = 1000 * k + 3;            // LiDAR noise, coverage samples
  if (out.world.kind == WorldKind::kPitWall) {
    out.world.pit_wall.seed = 1000 * k + 4;  // roughness
    if (out.world.recession) {
      std::mt19937_64 rng(1000 * k + 5);
      std::uniform_real_distribution<double> shift(-0.25, 0.25);
      out.world.recession->centre_s_m += shift(rng) * out.world.recession->half_width_m;
    }
  }
  return true;
}

std::vector<std::string> bar_failures(const MissionMetrics& m, const SimMission& mission) {
  std::vector<std::string> f;
  const auto add = [&f](const std::string& what, double value) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s (%.3f)", what.c_str(), value);
    f.emplace_back(buf);
  };
  const core::PlannerParams& p = mission.mission.params;
  if (m.final_state != "DONE") {
    f.push_back("not DONE (" + m.final_state + ")");
  }
  if (m.landmarks_reached != m.landmarks_total) {
    add("landmarks not all reached in order", m.landmarks_reached);
  }
  if (!m.returned_home) {
    f.emplace_back("not home");
  }
  if (!(m.viewing_distance_error_m.mean <= 0.5)) {
    add("viewing distance error mean > 0.5 m", m.viewing_distance_error_m.mean);
  }
  if (!(m.viewing_distance_error_m.p95 <= 1.5)) {
    add("viewing distance error p95 > 1.5 m", m.viewing_distance_error_m.p95);
  }
  if (!(std::abs(m.forward_overlap.median - p.view.gamma_h) <= 0.05)) {
    add("forward overlap median off gamma_H by > 0.05", m.forward_overlap.median);
  }
  if (!(m.forward_overlap.p5 >= 0.65)) {
    add("forward overlap p5 < 0.65", m.forward_overlap.p5);
  }
  if (m.side_overlap.count > 0) {
    if (!(std::abs(m.side_overlap.median - p.view.gamma_v) <= 0.05)) {
      add("side overlap median off gamma_V by > 0.05", m.side_overlap.median);
    }
    if (!(m.side_overlap.p5 >= 0.65)) {
      add("side overlap p5 < 0.65", m.side_overlap.p5);
    }
  }
  if (!(m.coverage >= 0.9)) {
    add("coverage < 0.9", m.coverage);
  }
  if (!(m.min_clearance_m >= p.safety.clearance_min_m)) {
    add("clearance below clearance_min", m.min_clearance_m);
  }
  return f;
}

bool write_tables(const std::string& dir, const std::string& name, const json& rows, std::string& error) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    error = dir + ": cannot create (" + ec.message() + ")";
    return false;
  }
  json doc = {{"name", name}, {"rows", rows}};
  if (!write_text(fs::path(dir) / "batch.json", doc.dump(1) + "\n", error)) {
    return false;
  }
  // CSV: the run's identity and verdict first, then the union of every row's flattened keys.
  std::vector<std::string> columns{"scenario", "description", "seed", "pass", "failures"};
  std::vector<std::vector<std::pair<std::string, json>>> flat;
  for (const json& r : rows) {
    flat.emplace_back();
    flatten(r, "", flat.back());
    for (const auto& kv : flat.back()) {
      if (std::find(columns.begin(), columns.end(), kv.first) == columns.end()) {
        columns.push_back(kv.first);
      }
    }
  }
  std::ostringstream csv;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    csv << (c > 0 ? "," : "") << columns[c];
  }
  csv << "\n";
  for (const auto& row : flat) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const auto it = std::find_if(row.begin(), row.end(), [&](const auto& kv) { return kv.first == columns[c]; });
      csv << (c > 0 ? "," : "") << (it == row.end() ? "" : csv_cell(it->second));
    }
    csv << "\n";
  }
  return write_text(fs::path(dir) / "batch.csv", csv.str(), error) &&
         write_text(fs::path(dir) / "summary.html", summary_html(name, rows), error);
}

bool run_batch(const Spec& spec, const Options& options, json& rows, std::string& error) {
  const int seeds = options.seeds > 0 ? options.seeds : spec.seeds;
  struct Job {
    const Scenario* scenario;
    int seed;
  };
  std::vector<Job> jobs;
  int index = 0;
  for (const Scenario& s : spec.scenarios) {
    for (int k = 1; k <= seeds; ++k, ++index) {
      if (index % options.shard.count == options.shard.index) {
        jobs.push_back(Job{&s, k});
      }
    }
  }
  const fs::path dir = fs::path(options.out_root) / spec.name;
  std::vector<json> out(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex print;
  const auto work = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      const Job& job = jobs[i];
      json row = {{"scenario", job.scenario->name},
                  {"description", job.scenario->description},
                  {"seed", job.seed},
                  {"pass", false}};
      SimMission m;
      std::string err;
      RunResult r;
      RunOptions ro;
      ro.out_root = (dir / "runs").string();
      bool ok = make_run_mission(*job.scenario, job.seed, m, err) && run_mission(m, ro, r, err);
      if (ok) {
        const std::vector<std::string> failures = bar_failures(r.metrics, m);
        row["pass"] = failures.empty();
        row["failures"] = failures;
        row["metrics"] = to_json(r.metrics);
        row["clearance_min_m"] = m.mission.params.safety.clearance_min_m;
        if (r.metrics.min_clearance_at_m.allFinite()) {
          const Eigen::Vector3d& at = r.metrics.min_clearance_at_m;
          row["min_clearance_at_m"] = {at.x(), at.y(), at.z()};
        }
        row["gamma_h"] = m.mission.params.view.gamma_h;
        row["gamma_v"] = m.mission.params.view.gamma_v;
        row["wall_s"] = r.wall_s;
        row["report"] = (fs::path("runs") / m.name / "report.html").string();
      } else {
        row["failures"] = json::array({"run failed (" + err + ")"});
      }
      if (!options.quiet) {
        const std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "  %-28s seed %3d  %s\n", job.scenario->name.c_str(), job.seed,
                     row["pass"].get<bool>() ? "pass" : row["failures"].dump().c_str());
      }
      out[i] = std::move(row);
    }
  };
  const int n = std::clamp(options.jobs, 1, 64);
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) {
    pool.emplace_back(work);
  }
  work();
  for (std::thread& t : pool) {
    t.join();
  }
  rows = json::array();
  for (json& r : out) {
    rows.push_back(std::move(r));
  }
  return write_tables(dir.string(), spec.name, rows, error);
}

bool merge_tables(const std::vector<std::string>& inputs, const std::string& out_dir, std::string& error) {
  json rows = json::array();
  std::string name;
  std::set<std::pair<std::string, int>> seen;
  for (const std::string& path : inputs) {
    std::string text;
    if (!read_text(path, text, error)) {
      return false;
    }
    const json doc = json::parse(text, nullptr, false);
    if (doc.is_discarded() || !doc.is_object() || !doc.contains("rows") || !doc["rows"].is_array() ||
        !doc.contains("name") || !doc["name"].is_string()) {
      error = path + ": expected a batch.json (an object with name and rows)";
      return false;
    }
    name = name.empty() ? doc["name"].get<std::string>() : name;
    for (const json& r : doc["rows"]) {
      if (!r.is_object() || !r.contains("scenario") || !r["scenario"].is_string() || !r.contains("seed") ||
          !r["seed"].is_number_integer() || !r.contains("pass") || !r["pass"].is_boolean() || !r.contains("failures") ||
          !r["failures"].is_array()) {
        error = path + ": a row without scenario, seed, pass and failures";
        return false;
      }
      if (!seen.insert({r["scenario"].get<std::string>(), r["seed"].get<int>()}).second) {
        error = path + ": run " + r["scenario"].get<std::string>() + " seed " + std::to_string(r["seed"].get<int>()) +
                " is in more than one input";
        return false;
      }
      json row = r;
      if (row.contains("report") && row["report"].is_string()) {
        // Keep the link valid from the merged folder.
        row["report"] = fs::relative(fs::path(path).parent_path() / row["report"].get<std::string>(), out_dir).string();
      }
      rows.push_back(std::move(row));
    }
  }
  std::vector<json> sorted(rows.begin(), rows.end());
  std::sort(sorted.begin(), sorted.end(), [](const json& a, const json& b) {
    return std::make_pair(a["scenario"].get<std::string>(), a["seed"].get<int>()) <
           std::make_pair(b["scenario"].get<std::string>(), b["seed"].get<int>());
  });
  return write_tables(out_dir, name.empty() ? "merged" : name, json(sorted), error);
}

}  // namespace saflip::sim::batch
