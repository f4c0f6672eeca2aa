// Reading a bench folder and the helpers of the table builders.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "aggregate.h"
#include "pgff/common/error.h"
#include "pgff/experiments/wilcoxon.h"

namespace pgff::experiments {

namespace fs = std::filesystem;

std::map<std::string, RepeatCheck> CheckRepeats(const SuiteSpec& suite,
                                                const std::map<std::string, RunRecord>& records) {
  std::map<std::string, RepeatCheck> checks;
  for (const RunSpec& spec : PlanRuns(suite)) {
    if (!spec.repeat_check) continue;
    RepeatCheck& c = checks[spec.method];
    c.sequence = spec.sequence;
    RunSpec first = spec;
    first.run = 0;
    const auto a = records.find(first.Key()), b = records.find(spec.Key());
    const bool done = a != records.end() && b != records.end() &&
                      a->second.status == RunRecord::Status::kOk &&
                      b->second.status == RunRecord::Status::kOk;
    if (!done) {
      c.result = RepeatCheck::Result::kPending;
    } else {
      const bool same =
          a->second.trajectory_digest != 0 && a->second.trajectory_digest == b->second.trajectory_digest;
      c.result = same ? RepeatCheck::Result::kIdentical : RepeatCheck::Result::kDifferent;
    }
  }
  return checks;
}

BenchData LoadBench(const fs::path& dir) {
  std::ifstream in(dir / "suite.json");
  if (!in) throw InputError(fmt::format("{}: no suite.json (not a `pgff bench` folder)", dir.string()));
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw InputError(fmt::format("{}: suite.json is not valid JSON", dir.string()));
  BenchData data;
  data.suite = SuiteFromJson(j);
  for (const RunSpec& spec : PlanRuns(data.suite)) {
    data.records[spec.Key()] = LoadRunRecord(dir / "runs" / spec.Key());
  }
  data.repeats = CheckRepeats(data.suite, data.records);
  return data;
}

const RunRecord* RecordOf(const BenchData& data, const std::string& sequence, const std::string& method,
                          int run) {
  const MethodSpec* m = FindMethod(data.suite, method);
  if (m == nullptr || run < 0 || run >= data.suite.runs) return nullptr;
  RunSpec spec{sequence, method, run, run + 1, false};
  if (m->deterministic) {
    const auto check = data.repeats.find(method);
    const bool differs =
        check != data.repeats.end() && check->second.result == RepeatCheck::Result::kDifferent;
    if (!differs) spec.run = 0;
  }
  const auto it = data.records.find(spec.Key());
  return it == data.records.end() ? nullptr : &it->second;
}

std::vector<Table> BuildTables(const BenchData& data) {
  std::vector<Table> tables;
  for (Table (*build)(const BenchData&) :
       {internal::BuildTable3, internal::BuildTable5, internal::BuildTable5b, internal::BuildTable6,
        internal::BuildTable7, internal::BuildTable8, internal::BuildTable9}) {
    Table t = build(data);
    if (!t.rows.empty()) tables.push_back(std::move(t));
  }
  return tables;
}

void WriteTables(const fs::path& dir, const std::vector<Table>& tables,
                 const std::vector<std::string>& header_lines) {
  fs::create_directories(dir / "tables");
  std::string md;
  for (const std::string& line : header_lines) md += line + "\n";
  md += "\n";
  for (const Table& t : tables) {
    md += t.ToMarkdown();
    std::ofstream(dir / "tables" / (t.id + ".csv")) << t.ToCsv();
    std::ofstream(dir / "tables" / (t.id + ".json"))
        << t.ToJson().dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  }
  std::ofstream out(dir / "tables.md");
  out << md;
  if (!out) throw RuntimeError(fmt::format("{}: cannot write tables.md", dir.string()));
}

namespace internal {

Cells Collect(const BenchData& data, const std::string& method,
              const std::vector<const SequenceSpec*>& sequences, Metric metric) {
  Cells c;
  c.by_run.resize(static_cast<std::size_t>(std::max(data.suite.runs, 0)));
  for (const SequenceSpec* s : sequences) {
    for (int r = 0; r < data.suite.runs; ++r) {
      ++c.expected;
      const RunRecord* rec = RecordOf(data, s->name, method, r);
      if (rec == nullptr || rec->status == RunRecord::Status::kMissing) {
        ++c.missing;
      } else if (rec->status == RunRecord::Status::kFailed) {
        const std::string where = fmt::format("{}/{}/run{}", s->name, method, r);
        const std::string problem = fmt::format("{}: {}", where, rec->failure);
        // A deterministic method's one failure stands for all its runs: list it once.
        if (std::find(c.problems.begin(), c.problems.end(), problem) == c.problems.end())
          c.problems.push_back(problem);
      } else if (std::isfinite(rec->*metric)) {
        c.values.push_back(rec->*metric);
        c.by_run[static_cast<std::size_t>(r)].push_back(rec->*metric);
      }
    }
  }
  return c;
}

Paired Pair(const BenchData& data, const std::string& method, const std::string& reference,
            const std::vector<const SequenceSpec*>& sequences, Metric metric) {
  Paired p;
  for (const SequenceSpec* s : sequences) {
    for (int r = 0; r < data.suite.runs; ++r) {
      const RunRecord* a = RecordOf(data, s->name, method, r);
      const RunRecord* b = RecordOf(data, s->name, reference, r);
      if (a == nullptr || b == nullptr || a->status != RunRecord::Status::kOk ||
          b->status != RunRecord::Status::kOk)
        continue;
      if (!std::isfinite(a->*metric) || !std::isfinite(b->*metric)) continue;
      p.x.push_back(a->*metric);
      p.y.push_back(b->*metric);
    }
  }
  return p;
}

nlohmann::json Num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

double Mean(const std::vector<double>& v) {
  return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double Median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string NoValueText(const Cells& cells) {
  if (!cells.problems.empty()) {
    const std::string& p = cells.problems.front();
    return "failed: " + p.substr(p.find(": ") + 2);
  }
  return cells.missing > 0 ? "not run" : "no value";
}

nlohmann::json RunMeansCell(const Cells& cells) {
  std::vector<double> means;
  for (const std::vector<double>& run : cells.by_run) {
    if (!run.empty()) means.push_back(Mean(run));
  }
  if (means.empty()) return NoValueText(cells);
  return MeanStd(means);
}

nlohmann::json ValuesCell(const Cells& cells) {
  if (cells.values.empty()) return NoValueText(cells);
  return MeanStd(cells.values);
}

nlohmann::json PValue(const Paired& paired) {
  if (paired.x.empty()) return nullptr;
  return WilcoxonSignedRank(paired.x, paired.y).p_value;
}

nlohmann::json RunsCell(const Cells& cells) {
  if (cells.values.size() == cells.expected) return cells.expected;
  return fmt::format("{}/{}", cells.values.size(), cells.expected);
}

std::vector<const SequenceSpec*> SequencesOfTypes(const SuiteSpec& suite,
                                                  const std::vector<std::string>& types) {
  std::vector<const SequenceSpec*> out;
  for (const SequenceSpec& s : suite.sequences) {
    if (std::find(types.begin(), types.end(), s.type) != types.end()) out.push_back(&s);
  }
  return out;
}

std::vector<const MethodSpec*> MethodsOfPurpose(const SuiteSpec& suite, const std::string& purpose) {
  std::vector<const MethodSpec*> out;
  for (const MethodSpec& m : suite.methods) {
    if (m.purpose == purpose) out.push_back(&m);
  }
  return out;
}

std::vector<std::string> StatisticsNotes(const BenchData& data) {
  return {
      fmt::format("p: two-sided Wilcoxon signed-rank test of the method's values against {}'s, paired by "
                  "(sequence, run); exact null distribution for n <= {} non-zero differences without ties, "
                  "else the normal approximation with the tie correction; zero differences are discarded "
                  "(Wilcoxon's method). With n pairs the smallest possible exact p is 2/2^n. A deterministic "
                  "method's one run is paired with each of the "
                  "other's runs; when both are deterministic the n pairs are copies of one comparison and p "
                  "says nothing.",
                  data.suite.reference_method, kExactMaxN)};
}

std::vector<std::string> RepeatNotes(const BenchData& data, const std::string& purpose) {
  std::vector<std::string> notes;
  for (const MethodSpec& m : data.suite.methods) {
    if (!m.deterministic || m.purpose != purpose) continue;
    const auto it = data.repeats.find(m.name);
    const RepeatCheck check = it == data.repeats.end() ? RepeatCheck{} : it->second;
    std::string verdict;
    switch (check.result) {
      case RepeatCheck::Result::kNotPlanned:
        verdict = "no repeat was planned (1 run)";
        break;
      case RepeatCheck::Result::kPending:
        verdict = fmt::format("its repeat on {} is not complete yet", check.sequence);
        break;
      case RepeatCheck::Result::kIdentical:
        verdict =
            fmt::format("a repeat with run.seed 2 on {} gave byte-identical trajectories", check.sequence);
        break;
      case RepeatCheck::Result::kDifferent:
        verdict =
            fmt::format("BUT its repeat on {} DIFFERED, so only the runs made are used", check.sequence);
        break;
    }
    notes.push_back(
        fmt::format("{} draws no random numbers: it ran once per sequence and that run stands for all "
                    "{} runs (std 0); {}.",
                    m.name, data.suite.runs, verdict));
  }
  return notes;
}

std::vector<std::string> ProblemNotes(const std::vector<std::string>& problems) {
  std::vector<std::string> notes;
  for (std::size_t k = 0; k < problems.size() && k < 10; ++k) notes.push_back("failed: " + problems[k]);
  if (problems.size() > 10) notes.push_back(fmt::format("... and {} more failed runs", problems.size() - 10));
  return notes;
}

}  // namespace internal

}  // namespace pgff::experiments
