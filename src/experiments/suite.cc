#include "pgff/experiments/suite.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "pgff/common/error.h"

namespace pgff::experiments {

namespace fs = std::filesystem;

namespace {

MethodSpec Odometry(const std::string& name, const std::string& label, const std::string& method,
                    const std::string& ablation) {
  MethodSpec m;
  m.name = name;
  m.label = label;
  m.method = method;
  m.ablation = ablation;
  m.deterministic = method == "uniform" || method == "gnc";
  return m;
}

MethodSpec Loops(const std::string& loop, const std::string& odometry_method) {
  MethodSpec m;
  m.name = "loop-" + loop;
  m.label = fmt::format("{} commitment ({} odometry)", loop, odometry_method);
  m.purpose = "loops";
  m.method = odometry_method;
  m.loop = loop;
  // Loop closure draws no random numbers either (since 4a99637 its registration is also bit-reproducible:
  // uniform odometry with deferred loops gave identical trajectories for seeds 1 and 2).
  m.deterministic = odometry_method == "uniform" || odometry_method == "gnc";
  return m;
}

std::vector<std::string> SplitNames(const std::vector<std::string>& items) {
  std::vector<std::string> out;  // CLI11 already splits on spaces; also accept "a,b"
  for (const std::string& item : items) {
    std::size_t begin = 0;
    while (begin <= item.size()) {
      const std::size_t end = std::min(item.find(',', begin), item.size());
      if (end > begin) out.push_back(item.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  return out;
}

}  // namespace

std::string RunSpec::Key() const {
  return fmt::format("{}/{}/run{}", sequence, method, run);
}

std::vector<MethodSpec> MethodCatalogue(const std::string& loop_odometry_method) {
  return {Odometry("uniform", "uniform weights (FAST-LIO2-equivalent)", "uniform", "none"),
          Odometry("gnc", "uniform + GNC (FAST-LIO2+GNC)", "gnc", "none"),
          Odometry("pgff", "PGFF", "pgff", "none"),
          Odometry("pgff-gnc", "PGFF+GNC", "pgff-gnc", "none"),
          Odometry("pgff-no-surprise", "PGFF w/o geometric surprise", "pgff", "no-surprise"),
          Odometry("pgff-no-particles", "PGFF w/o particle weighting", "pgff", "no-particles"),
          Odometry("pgff-no-coupling", "PGFF w/o bidirectional coupling", "pgff", "no-coupling"),
          Loops("immediate", loop_odometry_method),
          Loops("deferred", loop_odometry_method)};
}

void SelectInSuite(SuiteSpec& suite, const std::vector<std::string>& methods_in,
                   const std::vector<std::string>& sequences_in, int runs) {
  const std::vector<std::string> methods = SplitNames(methods_in), sequences = SplitNames(sequences_in);
  if (!methods.empty()) {
    const std::vector<MethodSpec> catalogue = MethodCatalogue(suite.loop_odometry_method);
    std::vector<MethodSpec> chosen;
    std::vector<std::string> allowed;
    for (const MethodSpec& m : catalogue) allowed.push_back(m.name);
    for (const std::string& name : methods) {
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
        throw InputError(
            fmt::format("--methods: unknown method '{}' (allowed: {})", name, fmt::join(allowed, ", ")));
    }
    for (const MethodSpec& m : catalogue) {  // catalogue order, each once
      if (std::find(methods.begin(), methods.end(), m.name) != methods.end()) chosen.push_back(m);
    }
    suite.methods = chosen;
  }
  if (!sequences.empty()) {
    std::vector<std::string> allowed;
    for (const SequenceSpec& s : suite.sequences) allowed.push_back(s.name);
    for (const SequenceSpec& s : suite.sequences) {
      if (std::find(allowed.begin(), allowed.end(), s.type) == allowed.end()) allowed.push_back(s.type);
    }
    for (const std::string& name : sequences) {
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
        throw InputError(fmt::format("--sequences: '{}' is not a sequence or type of suite {} (allowed: {})",
                                     name, suite.name, fmt::join(allowed, ", ")));
    }
    std::vector<SequenceSpec> chosen;
    for (const SequenceSpec& s : suite.sequences) {
      const bool wanted = std::find(sequences.begin(), sequences.end(), s.name) != sequences.end() ||
                          std::find(sequences.begin(), sequences.end(), s.type) != sequences.end();
      if (wanted) chosen.push_back(s);
    }
    suite.sequences = chosen;
  }
  if (runs > 0) suite.runs = runs;
}

std::vector<const MethodSpec*> MethodsFor(const SuiteSpec& suite, const SequenceSpec& sequence) {
  std::vector<const MethodSpec*> out;
  for (const MethodSpec& m : suite.methods) {
    if (m.purpose == sequence.purpose) out.push_back(&m);
  }
  return out;
}

std::vector<RunSpec> PlanRuns(const SuiteSpec& suite) {
  std::vector<RunSpec> plan;
  std::vector<std::string> repeat_checked;  // deterministic methods whose repeat is planned
  for (const SequenceSpec& s : suite.sequences) {
    for (const MethodSpec* m : MethodsFor(suite, s)) {
      int runs = m->deterministic ? 1 : suite.runs;
      bool check = false;
      if (m->deterministic && suite.runs > 1 &&
          std::find(repeat_checked.begin(), repeat_checked.end(), m->name) == repeat_checked.end()) {
        repeat_checked.push_back(m->name);
        runs = 2;
        check = true;
      }
      for (int r = 0; r < runs; ++r) plan.push_back({s.name, m->name, r, r + 1, check && r == 1});
    }
  }
  return plan;
}

const MethodSpec* FindMethod(const SuiteSpec& suite, const std::string& name) {
  for (const MethodSpec& m : suite.methods)
    if (m.name == name) return &m;
  return nullptr;
}

const SequenceSpec* FindSequence(const SuiteSpec& suite, const std::string& name) {
  for (const SequenceSpec& s : suite.sequences)
    if (s.name == name) return &s;
  return nullptr;
}

nlohmann::json ToJson(const SequenceSpec& s) {
  nlohmann::json j = {{"name", s.name},
          {"type", s.type},
          {"purpose", s.purpose},
          {"world", s.world},
          {"trajectory", s.trajectory},
          {"trajectory_first_pose", s.trajectory_first_pose},
          {"vehicle_scale", s.vehicle_scale},
          {"seed", s.seed},
          {"duration_s", s.duration_s},
          {"sensor", s.sensor},
          {"imu", s.imu}};
  // Issue 20: written only when set, so the `ideal` suite's sequences keep today's parameters (and files).
  if (s.route_length_m != 0.0) j["route_length_m"] = s.route_length_m;
  if (s.realism != "ideal") j["realism"] = s.realism;
  if (s.lidar_elevation_bias_deg != 0.0) j["lidar_elevation_bias_deg"] = s.lidar_elevation_bias_deg;
  return j;
}

nlohmann::json ToJson(const MethodSpec& m) {
  return {{"name", m.name},
          {"label", m.label},
          {"purpose", m.purpose},
          {"method", m.method},
          {"ablation", m.ablation},
          {"loop", m.loop},
          {"deterministic", m.deterministic}};
}

nlohmann::json ToJson(const SuiteSpec& s) {
  nlohmann::json j = {{"name", s.name},
                      {"runs", s.runs},
                      {"reference_method", s.reference_method},
                      {"loop_odometry_method", s.loop_odometry_method},
                      {"report_sequence", s.report_sequence},
                      {"notes", s.notes},
                      {"sequences", nlohmann::json::array()},
                      {"methods", nlohmann::json::array()}};
  for (const SequenceSpec& q : s.sequences) j["sequences"].push_back(ToJson(q));
  for (const MethodSpec& m : s.methods) j["methods"].push_back(ToJson(m));
  return j;
}

nlohmann::json ToJson(const RunSpec& r) {
  return {{"sequence", r.sequence},
          {"method", r.method},
          {"run", r.run},
          {"seed", r.seed},
          {"repeat_check", r.repeat_check}};
}

SuiteSpec SuiteFromJson(const nlohmann::json& j) {
  try {
    SuiteSpec s;
    s.name = j.at("name").get<std::string>();
    s.runs = j.at("runs").get<int>();
    s.reference_method = j.at("reference_method").get<std::string>();
    s.loop_odometry_method = j.at("loop_odometry_method").get<std::string>();
    s.report_sequence = j.at("report_sequence").get<std::string>();
    s.notes = j.at("notes").get<std::vector<std::string>>();
    for (const auto& q : j.at("sequences")) {
      SequenceSpec x;
      x.name = q.at("name").get<std::string>();
      x.type = q.at("type").get<std::string>();
      x.purpose = q.at("purpose").get<std::string>();
      x.world = q.at("world").get<std::string>();
      x.trajectory = q.at("trajectory").get<std::string>();
      x.trajectory_first_pose = q.at("trajectory_first_pose").get<int>();
      x.vehicle_scale = q.at("vehicle_scale").get<bool>();
      x.seed = q.at("seed").get<std::uint64_t>();
      x.duration_s = q.at("duration_s").get<double>();
      x.sensor = q.at("sensor").get<std::string>();
      x.imu = q.at("imu").get<std::string>();
      x.route_length_m = q.value("route_length_m", 0.0);
      x.realism = q.value("realism", std::string("ideal"));
      x.lidar_elevation_bias_deg = q.value("lidar_elevation_bias_deg", 0.0);
      s.sequences.push_back(x);
    }
    for (const auto& q : j.at("methods")) {
      MethodSpec m;
      m.name = q.at("name").get<std::string>();
      m.label = q.at("label").get<std::string>();
      m.purpose = q.at("purpose").get<std::string>();
      m.method = q.at("method").get<std::string>();
      m.ablation = q.at("ablation").get<std::string>();
      m.loop = q.at("loop").get<std::string>();
      m.deterministic = q.at("deterministic").get<bool>();
      s.methods.push_back(m);
    }
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("suite.json: {}", e.what()));
  }
}

}  // namespace pgff::experiments
