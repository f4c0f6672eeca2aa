// Helpers shared by the table builders (private to the experiments module).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/experiments/tables.h"

namespace pgff::experiments::internal {

using Metric = double RunRecord::*;

/// A metric over (sequence, run) cells of one method.
struct Cells {
  std::vector<double> values;               ///< finite values of the ok runs
  std::vector<std::vector<double>> by_run;  ///< by_run[r]: values of run r over the sequences
  std::vector<std::string> problems;        ///< "corridor-s2/pgff/run3: reason" for failed runs
  std::size_t expected = 0, missing = 0;    ///< planned cells; cells not run yet
};

Cells Collect(const BenchData& data, const std::string& method,
              const std::vector<const SequenceSpec*>& sequences, Metric metric);

/// Paired (sequence, run) values of two methods where both are finite.
struct Paired {
  std::vector<double> x, y;
};
Paired Pair(const BenchData& data, const std::string& method, const std::string& reference,
            const std::vector<const SequenceSpec*>& sequences, Metric metric);

nlohmann::json Num(double v);               ///< null when not finite
double Mean(const std::vector<double>& v);  ///< NaN when empty
double Median(std::vector<double> v);       ///< NaN when empty
/// Mean ± std over runs of the per-run means over the sequences; "failed: reason" when there is no value.
nlohmann::json RunMeansCell(const Cells& cells);
/// Mean ± std over all values; "failed: reason" / "not run" when there is none.
nlohmann::json ValuesCell(const Cells& cells);
/// Wilcoxon two-sided p of x against y; null when there are no pairs.
nlohmann::json PValue(const Paired& paired);
/// "failed: reason" of the first problem, or "not run".
std::string NoValueText(const Cells& cells);
/// "ok/expected" when some cells have no value, else the count.
nlohmann::json RunsCell(const Cells& cells);

std::vector<const SequenceSpec*> SequencesOfTypes(const SuiteSpec& suite,
                                                  const std::vector<std::string>& types);
std::vector<const MethodSpec*> MethodsOfPurpose(const SuiteSpec& suite, const std::string& purpose);
/// The notes every table with p-values carries, and the repeat-check notes.
std::vector<std::string> StatisticsNotes(const BenchData& data);
std::vector<std::string> RepeatNotes(const BenchData& data, const std::string& purpose);
/// "corridor-s2/pgff/run3: reason" lines (at most 10, then a count).
std::vector<std::string> ProblemNotes(const std::vector<std::string>& problems);

Table BuildTable3(const BenchData& data);
Table BuildTable5(const BenchData& data);
Table BuildTable5b(const BenchData& data);
Table BuildTable6(const BenchData& data);
Table BuildTable7(const BenchData& data);
Table BuildTable8(const BenchData& data);
Table BuildTable9(const BenchData& data);

}  // namespace pgff::experiments::internal
